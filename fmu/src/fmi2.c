/* FMI 2.0 interface (Co-Simulation and Model Exchange): translation onto instance.c.
 * Functions for features the FMU does not declare (Integer/String variables, input derivatives,
 * asynchronous steps) return fmi2Error with a log message. */
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "instance.h"

#define INST ((Instance *)c)
#define CHECK_INSTANCE() do { if (!c) return fmi2Error; } while (0)

typedef struct {
    fmi2CallbackFunctions cb;
    int tolerance_defined;
    double tolerance, start_time;
} Fmi2Extra;

static Fmi2Extra *extra(Instance *inst) { return (Fmi2Extra *)inst->env; }

static void log_fmi2(Instance *inst, int status, const char *category, const char *message) {
    Fmi2Extra *x = extra(inst);
    if (x && x->cb.logger) x->cb.logger(x->cb.componentEnvironment, inst->name, (fmi2Status)status, category, "%s", message);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    CHECK_INSTANCE();
    INST->logging_on = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    Instance *inst;
    Fmi2Extra *x;
    if (!functions || !functions->allocateMemory || !functions->freeMemory) return NULL;
    if (!fmuGUID || strcmp(fmuGUID, MODEL_GUID2) != 0) {
        if (functions->logger) functions->logger(functions->componentEnvironment, instanceName, fmi2Error,
                                                 "logStatusError", "%s",
                                                 "fmi2Instantiate: the GUID does not match this FMU's binary");
        return NULL;
    }
    x = (Fmi2Extra *)functions->allocateMemory(1, sizeof(Fmi2Extra));
    if (!x) return NULL;
    x->cb = *functions;
    inst = instance_new(instanceName, fmuType == fmi2CoSimulation, 2, loggingOn, log_fmi2, x);
    if (!inst) {
        functions->freeMemory(x);
        return NULL;
    }
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Fmi2Extra *x;
    if (!c) return;
    x = extra(INST);
    instance_free(INST);
    if (x) x->cb.freeMemory(x);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    CHECK_INSTANCE();
    if (instance_require(INST, "fmi2SetupExperiment", MASK(M_INSTANTIATED)) != ST_OK) return fmi2Error;
    extra(INST)->tolerance_defined = toleranceDefined;
    extra(INST)->tolerance = tolerance;
    extra(INST)->start_time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Fmi2Extra *x;
    CHECK_INSTANCE();
    x = extra(INST);
    return (fmi2Status)instance_enter_initialization(INST, x->tolerance_defined, x->tolerance, x->start_time);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_exit_initialization(INST);
}

fmi2Status fmi2Terminate(fmi2Component c) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_terminate(INST);
}

fmi2Status fmi2Reset(fmi2Component c) {
    CHECK_INSTANCE();
    instance_reset(INST);
    extra(INST)->tolerance_defined = 0;
    extra(INST)->start_time = 0.0;
    return fmi2OK;
}

static int check_arrays(Instance *inst, const char *fn, const void *vr, size_t nvr, const void *values) {
    if (nvr > 0 && (!vr || !values)) return instance_error(inst, fn, "NULL array for %zu value references", nvr);
    return ST_OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "fmi2GetReal", vr, nvr, value) != ST_OK) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (instance_get_real(INST, "fmi2GetReal", vr[i], &value[i]) != ST_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "fmi2SetReal", vr, nvr, value) != ST_OK) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (instance_set_real(INST, "fmi2SetReal", vr[i], value[i]) != ST_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "fmi2GetBoolean", vr, nvr, value) != ST_OK) return fmi2Error;
    for (i = 0; i < nvr; i++) {
        int v = 0;
        if (instance_get_bool(INST, "fmi2GetBoolean", vr[i], &v) != ST_OK) return fmi2Error;
        value[i] = v ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "fmi2SetBoolean", vr, nvr, value) != ST_OK) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (instance_set_bool(INST, "fmi2SetBoolean", vr[i], value[i]) != ST_OK) return fmi2Error;
    return fmi2OK;
}

#define NO_VARIABLES(FN, ARGS)                                                          \
    fmi2Status FN ARGS {                                                                \
        CHECK_INSTANCE();                                                               \
        if (nvr == 0) return fmi2OK;                                                    \
        instance_error(INST, #FN, "the FMU has no variables of this type (value reference %u)", vr ? vr[0] : 0u); \
        return fmi2Error;                                                               \
    }
NO_VARIABLES(fmi2GetInteger, (fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]))
NO_VARIABLES(fmi2SetInteger, (fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]))
NO_VARIABLES(fmi2GetString, (fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]))
NO_VARIABLES(fmi2SetString, (fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]))

#define UNSUPPORTED(FN, ARGS)                                        \
    fmi2Status FN ARGS {                                             \
        CHECK_INSTANCE();                                            \
        instance_error(INST, #FN, "not supported by this FMU");     \
        return fmi2Error;                                            \
    }
UNSUPPORTED(fmi2SetRealInputDerivatives, (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                          const fmi2Integer order[], const fmi2Real value[]))
UNSUPPORTED(fmi2GetRealOutputDerivatives, (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                           const fmi2Integer order[], fmi2Real value[]))
UNSUPPORTED(fmi2CancelStep, (fmi2Component c))
UNSUPPORTED(fmi2GetStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Status *value))
UNSUPPORTED(fmi2GetIntegerStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Integer *value))
UNSUPPORTED(fmi2GetBooleanStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value))
UNSUPPORTED(fmi2GetStringStatus, (fmi2Component c, const fmi2StatusKind s, fmi2String *value))

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_get_state(INST, "fmi2GetFMUstate", (void **)FMUstate);
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_set_state(INST, "fmi2SetFMUstate", FMUstate);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    CHECK_INSTANCE();
    if (FMUstate) {
        instance_free_state(*FMUstate);
        *FMUstate = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    CHECK_INSTANCE();
    if (!size) return (fmi2Status)instance_error(INST, "fmi2SerializedFMUstateSize", "NULL size");
    *size = instance_serialized_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_serialize(INST, "fmi2SerializeFMUstate", FMUstate, (unsigned char *)serializedState,
                                          size);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_deserialize(INST, "fmi2DeSerializeFMUstate", (const unsigned char *)serializedState,
                                            size, (void **)FMUstate);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_derivatives(INST, "fmi2GetDirectionalDerivative", vUnknown_ref, nUnknown, vKnown_ref,
                                            nKnown, dvKnown, nKnown, dvUnknown, nUnknown, 0);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    CHECK_INSTANCE();
    if (s == fmi2LastSuccessfulTime && value) {
        *value = INST->time;
        return fmi2OK;
    }
    instance_error(INST, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime is available");
    return fmi2Error;
}

/* --- Model Exchange ---------------------------------------------------------------------- */
fmi2Status fmi2EnterEventMode(fmi2Component c) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_enter_event_mode(INST, "fmi2EnterEventMode");
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    int changed = 0, states_changed = 0;
    CHECK_INSTANCE();
    if (!info) {
        instance_error(INST, "fmi2NewDiscreteStates", "NULL event info");
        return fmi2Error;
    }
    if (instance_update_discrete(INST, &changed, &states_changed) != ST_OK) return fmi2Error;
    info->newDiscreteStatesNeeded = changed ? fmi2True : fmi2False;   /* once more: a switch may call for another */
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = states_changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_enter_continuous_mode(INST);
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    CHECK_INSTANCE();
    if (instance_completed_step(INST) != ST_OK) return fmi2Error;
    if (enterEventMode) *enterEventMode = fmi2False;
    if (terminateSimulation) *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_set_time(INST, time);
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_set_states(INST, x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_get_derivatives(INST, dx, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_get_indicators(INST, z, nz);
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_get_states(INST, "fmi2GetContinuousStates", x, nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real nominals[], size_t nx) {
    size_t i;
    CHECK_INSTANCE();
    if (nx != MODEL_NX || !nominals) {
        instance_error(INST, "fmi2GetNominalsOfContinuousStates", "expected %d states, got %zu", MODEL_NX, nx);
        return fmi2Error;
    }
    for (i = 0; i < nx; i++) nominals[i] = MODEL_X_NOMINAL[i];
    return fmi2OK;
}

/* --- Co-Simulation ----------------------------------------------------------------------- */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    CHECK_INSTANCE();
    return (fmi2Status)instance_do_step(INST, currentCommunicationPoint, communicationStepSize);
}
