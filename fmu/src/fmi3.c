/* FMI 3.0 interface (Model Exchange and Co-Simulation): translation onto instance.c.
 * Functions for features the FMU does not declare (other variable types, clocks, Scheduled
 * Execution, output derivatives) return fmi3Error with a log message. */
#include <stdio.h>
#include <string.h>

#include "fmi3Functions.h"
#include "instance.h"

#define INST ((Instance *)instance)
#define CHECK_INSTANCE(fn) do { if (!instance) return fmi3Error; } while (0)

static void log_fmi3(Instance *inst, int status, const char *category, const char *message) {
    fmi3LogMessageCallback cb = (fmi3LogMessageCallback)inst->callbacks;
    if (cb) cb(inst->env, (fmi3Status)status, category, message);
}

#define done(inst, status) ((fmi3Status)(status))

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    CHECK_INSTANCE();
    INST->logging_on = loggingOn;
    return fmi3OK;
}

static fmi3Instance instantiate(fmi3String name, fmi3String token, int cs, fmi3Boolean loggingOn,
                                fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage) {
    Instance *inst;
    if (!token || strcmp(token, MODEL_TOKEN3) != 0) {
        if (logMessage) logMessage(env, fmi3Error, "logStatusError",
                                   "Instantiate: the instantiation token does not match this FMU's binary");
        return NULL;
    }
    inst = instance_new(name, cs, 3, loggingOn, log_fmi3, env);
    if (!inst) {
        if (logMessage) logMessage(env, fmi3Fatal, "logStatusFatal", "Instantiate: out of memory");
        return NULL;
    }
    inst->callbacks = (void *)logMessage;
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    return instantiate(instanceName, instantiationToken, 0, loggingOn, instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    if (eventModeUsed) {
        if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                                   "InstantiateCoSimulation: this FMU has no event mode for co-simulation "
                                   "(hasEventMode=\"false\"): it handles the contact switches itself");
        return NULL;
    }
    return instantiate(instanceName, instantiationToken, 1, loggingOn, instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               "InstantiateScheduledExecution: not supported by this FMU");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) { instance_free(INST); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    CHECK_INSTANCE();
    return done(INST, instance_enter_initialization(INST, toleranceDefined, tolerance, startTime));
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    CHECK_INSTANCE();
    return done(INST, instance_exit_initialization(INST));
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    CHECK_INSTANCE();
    return done(INST, instance_enter_event_mode(INST, "EnterEventMode"));
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    CHECK_INSTANCE();
    return done(INST, instance_terminate(INST));
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    CHECK_INSTANCE();
    instance_reset(INST);
    return fmi3OK;
}

/* --- getters and setters ----------------------------------------------------------------- */
static int check_arrays(Instance *inst, const char *fn, const void *vr, size_t nvr, const void *values, size_t nv) {
    if (nvr > 0 && (!vr || !values)) return instance_error(inst, fn, "NULL array for %zu value references", nvr);
    if (nv != nvr) return instance_error(inst, fn, "%zu values for %zu value references (all variables are scalars)", nv, nvr);
    return ST_OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "GetFloat64", vr, nvr, values, nValues) != ST_OK) return fmi3Error;
    for (i = 0; i < nvr; i++)
        if (instance_get_real(INST, "GetFloat64", vr[i], &values[i]) != ST_OK) return fmi3Error;
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "SetFloat64", vr, nvr, values, nValues) != ST_OK) return fmi3Error;
    for (i = 0; i < nvr; i++)
        if (instance_set_real(INST, "SetFloat64", vr[i], values[i]) != ST_OK) return fmi3Error;
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Boolean values[],
                          size_t nValues) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "GetBoolean", vr, nvr, values, nValues) != ST_OK) return fmi3Error;
    for (i = 0; i < nvr; i++) {
        int v = 0;
        if (instance_get_bool(INST, "GetBoolean", vr[i], &v) != ST_OK) return fmi3Error;
        values[i] = v ? fmi3True : fmi3False;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues) {
    size_t i;
    CHECK_INSTANCE();
    if (check_arrays(INST, "SetBoolean", vr, nvr, values, nValues) != ST_OK) return fmi3Error;
    for (i = 0; i < nvr; i++)
        if (instance_set_bool(INST, "SetBoolean", vr[i], values[i]) != ST_OK) return fmi3Error;
    return fmi3OK;
}

/* variable types this FMU has none of: any value reference is unknown to them */
#define NO_VARIABLES_GET(NAME, TYPE)                                                                  \
    fmi3Status fmi3Get##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,        \
                             TYPE values[], size_t nValues) {                                         \
        CHECK_INSTANCE();                                                                             \
        if (nvr == 0) return fmi3OK;                                                                  \
        instance_error(INST, "Get" #NAME, "the FMU has no " #NAME " variables (value reference %u)", \
                       vr ? vr[0] : 0u);                                                              \
        return fmi3Error;                                                                             \
    }
#define NO_VARIABLES_SET(NAME, TYPE)                                                                  \
    fmi3Status fmi3Set##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,        \
                             const TYPE values[], size_t nValues) {                                   \
        CHECK_INSTANCE();                                                                             \
        if (nvr == 0) return fmi3OK;                                                                  \
        instance_error(INST, "Set" #NAME, "the FMU has no " #NAME " variables (value reference %u)", \
                       vr ? vr[0] : 0u);                                                              \
        return fmi3Error;                                                                             \
    }
NO_VARIABLES_GET(Float32, fmi3Float32)
NO_VARIABLES_GET(Int8, fmi3Int8)
NO_VARIABLES_GET(UInt8, fmi3UInt8)
NO_VARIABLES_GET(Int16, fmi3Int16)
NO_VARIABLES_GET(UInt16, fmi3UInt16)
NO_VARIABLES_GET(Int32, fmi3Int32)
NO_VARIABLES_GET(UInt32, fmi3UInt32)
NO_VARIABLES_GET(Int64, fmi3Int64)
NO_VARIABLES_GET(UInt64, fmi3UInt64)
NO_VARIABLES_GET(String, fmi3String)
NO_VARIABLES_SET(Float32, fmi3Float32)
NO_VARIABLES_SET(Int8, fmi3Int8)
NO_VARIABLES_SET(UInt8, fmi3UInt8)
NO_VARIABLES_SET(Int16, fmi3Int16)
NO_VARIABLES_SET(UInt16, fmi3UInt16)
NO_VARIABLES_SET(Int32, fmi3Int32)
NO_VARIABLES_SET(UInt32, fmi3UInt32)
NO_VARIABLES_SET(Int64, fmi3Int64)
NO_VARIABLES_SET(UInt64, fmi3UInt64)
NO_VARIABLES_SET(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    CHECK_INSTANCE();
    if (nvr == 0) return fmi3OK;
    instance_error(INST, "GetBinary", "the FMU has no Binary variables");
    return fmi3Error;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    CHECK_INSTANCE();
    if (nvr == 0) return fmi3OK;
    instance_error(INST, "SetBinary", "the FMU has no Binary variables");
    return fmi3Error;
}

#define UNSUPPORTED(FN, ARGS)                                                 \
    fmi3Status fmi3##FN ARGS {                                                \
        CHECK_INSTANCE();                                                     \
        instance_error(INST, #FN, "not supported by this FMU");              \
        return fmi3Error;                                                     \
    }

UNSUPPORTED(GetClock, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]))
UNSUPPORTED(SetClock, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]))
UNSUPPORTED(GetNumberOfVariableDependencies, (fmi3Instance instance, fmi3ValueReference vr, size_t *n))
UNSUPPORTED(GetVariableDependencies, (fmi3Instance instance, fmi3ValueReference dependent, size_t e1[],
                                      fmi3ValueReference independents[], size_t e2[], fmi3DependencyKind kinds[],
                                      size_t n))
UNSUPPORTED(EnterConfigurationMode, (fmi3Instance instance))
UNSUPPORTED(ExitConfigurationMode, (fmi3Instance instance))
UNSUPPORTED(GetIntervalDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                 fmi3Float64 intervals[], fmi3IntervalQualifier q[]))
UNSUPPORTED(GetIntervalFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier q[]))
UNSUPPORTED(GetShiftDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 s[]))
UNSUPPORTED(GetShiftFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               fmi3UInt64 counters[], fmi3UInt64 resolutions[]))
UNSUPPORTED(SetIntervalDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                 const fmi3Float64 intervals[]))
UNSUPPORTED(SetIntervalFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]))
UNSUPPORTED(SetShiftDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                              const fmi3Float64 shifts[]))
UNSUPPORTED(SetShiftFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]))
UNSUPPORTED(EvaluateDiscreteStates, (fmi3Instance instance))
UNSUPPORTED(GetOutputDerivatives, (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues))
UNSUPPORTED(ActivateModelPartition, (fmi3Instance instance, fmi3ValueReference clockReference,
                                     fmi3Float64 activationTime))

/* --- FMU state --------------------------------------------------------------------------- */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    CHECK_INSTANCE();
    return done(INST, instance_get_state(INST, "GetFMUState", (void **)FMUState));
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    CHECK_INSTANCE();
    return done(INST, instance_set_state(INST, "SetFMUState", FMUState));
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    CHECK_INSTANCE();
    if (FMUState) {
        instance_free_state(*FMUState);
        *FMUState = NULL;
    }
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    CHECK_INSTANCE();
    if (!size) return done(INST, instance_error(INST, "SerializedFMUStateSize", "NULL size"));
    *size = instance_serialized_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    CHECK_INSTANCE();
    return done(INST, instance_serialize(INST, "SerializeFMUState", FMUState, serializedState, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    CHECK_INSTANCE();
    return done(INST, instance_deserialize(INST, "DeserializeFMUState", serializedState, size, (void **)FMUState));
}

/* --- derivatives -------------------------------------------------------------------------- */
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    CHECK_INSTANCE();
    return done(INST, instance_derivatives(INST, "GetDirectionalDerivative", unknowns, nUnknowns, knowns, nKnowns,
                                           seed, nSeed, sensitivity, nSensitivity, 0));
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    CHECK_INSTANCE();
    return done(INST, instance_derivatives(INST, "GetAdjointDerivative", unknowns, nUnknowns, knowns, nKnowns, seed,
                                           nSeed, sensitivity, nSensitivity, 1));
}

/* --- Model Exchange ---------------------------------------------------------------------- */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    int changed = 0, states_changed = 0;
    CHECK_INSTANCE();
    if (INST->co_simulation) {
        instance_error(INST, "UpdateDiscreteStates", "not used in Co-Simulation without event mode");
        return fmi3Error;
    }
    if (instance_update_discrete(INST, &changed, &states_changed) != ST_OK) return fmi3Error;
    if (discreteStatesNeedUpdate) *discreteStatesNeedUpdate = changed ? fmi3True : fmi3False;   /* once more: a switch may call for another */
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (nominalsOfContinuousStatesChanged) *nominalsOfContinuousStatesChanged = fmi3False;
    if (valuesOfContinuousStatesChanged) *valuesOfContinuousStatesChanged = states_changed ? fmi3True : fmi3False;
    if (nextEventTimeDefined) *nextEventTimeDefined = fmi3False;
    if (nextEventTime) *nextEventTime = 0.0;
    return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    CHECK_INSTANCE();
    return done(INST, instance_enter_continuous_mode(INST));
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    CHECK_INSTANCE();
    if (instance_completed_step(INST) != ST_OK) return fmi3Error;
    if (enterEventMode) *enterEventMode = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    CHECK_INSTANCE();
    return done(INST, instance_set_time(INST, time));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t nx) {
    CHECK_INSTANCE();
    return done(INST, instance_set_states(INST, x, nx));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[], size_t nx) {
    CHECK_INSTANCE();
    return done(INST, instance_get_derivatives(INST, dx, nx));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 z[], size_t nz) {
    CHECK_INSTANCE();
    return done(INST, instance_get_indicators(INST, z, nz));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t nx) {
    CHECK_INSTANCE();
    return done(INST, instance_get_states(INST, "GetContinuousStates", x, nx));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nx) {
    size_t i;
    CHECK_INSTANCE();
    if (INST->co_simulation) {
        instance_error(INST, "GetNominalsOfContinuousStates", "only for Model Exchange");
        return fmi3Error;
    }
    if (nx != MODEL_NX || !nominals) {
        instance_error(INST, "GetNominalsOfContinuousStates", "expected %d states, got %zu", MODEL_NX, nx);
        return fmi3Error;
    }
    for (i = 0; i < nx; i++) nominals[i] = MODEL_X_NOMINAL[i];
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *n) {
    CHECK_INSTANCE();
    if (!n) return fmi3Error;
    *n = MODEL_NZ;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *n) {
    CHECK_INSTANCE();
    if (!n) return fmi3Error;
    *n = MODEL_NX;
    return fmi3OK;
}

/* --- Co-Simulation ----------------------------------------------------------------------- */
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    CHECK_INSTANCE();
    instance_error(INST, "EnterStepMode", "only after event mode, which this FMU does not use");
    return fmi3Error;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    int status;
    CHECK_INSTANCE();
    status = instance_do_step(INST, currentCommunicationPoint, communicationStepSize);
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = INST->time;
    return (fmi3Status)status;
}
