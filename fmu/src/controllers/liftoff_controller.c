/* LiftOffController: the online torque controller of pysim/app/cosim.py as an FMI 2.0
 * Co-Simulation FMU, to be wired to the StepClimbingCart FMU in a co-simulation engine.
 *
 * It ramps the drive torque from T0 at `rate` from t_on on and, once it sees the tyre off the
 * ground (input `contact` false), holds the torque it has reached times (1 + margin), capped at
 * T_max.  It is a sampled controller: fmi2DoStep(t, dt) reads `contact` as set for the step that
 * starts at t and sets the output `T` for the step that starts at t + dt.  In a fixed-step master
 * that exchanges values between steps (libcosim, ecos), the plant thus sees the measurement one
 * communication step later than in pysim's Python loop (which calls the controller between
 * measuring and stepping).  Its first command, at initialisation, is taken before any
 * measurement: it depends on the parameters only (the law with the tyre on the ground), never on
 * `contact`, so a master that orders the initialisation by the declared dependencies
 * (InitialUnknowns) finds no algebraic loop through the cart's `contact` output, which depends on
 * the torque.  The lift-off is seen from the first fmi2DoStep on.
 *
 * Variables (value references): 0 T0, 1 rate, 2 t_on, 3 margin, 4 T_max (parameters, fixed),
 * 5 contact (Boolean input), 6 T (output, N m), 7 holding (Boolean output). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define CONTROLLER_GUID "{6b1f4c52-3d0e-4f0a-9c55-1e7a3c9b2d14}"

enum { VR_T0, VR_RATE, VR_T_ON, VR_MARGIN, VR_T_MAX, VR_CONTACT, VR_T, VR_HOLDING, N_VR };
enum { S_INSTANTIATED, S_INIT, S_STEP, S_TERMINATED, S_ERROR };

typedef struct {
    fmi2CallbackFunctions cb;
    char name[128];
    int state;
    double T0, rate, t_on, margin, T_max;
    int contact, holding;
    double T, held, time;
} Controller;

static const double DEFAULTS[5] = {0.73, 2.0, 3.0, 0.1, 10.0};

static fmi2Status fail(Controller *c, const char *fn, const char *msg) {
    if (c && c->cb.logger) c->cb.logger(c->cb.componentEnvironment, c->name, fmi2Error, "logStatusError", "%s: %s", fn, msg);
    return fmi2Error;
}

static void defaults(Controller *c) {
    c->T0 = DEFAULTS[0];
    c->rate = DEFAULTS[1];
    c->t_on = DEFAULTS[2];
    c->margin = DEFAULTS[3];
    c->T_max = DEFAULTS[4];
    c->contact = 1;
    c->holding = 0;
    c->held = 0.0;
    c->time = 0.0;
    c->T = c->T0;
    c->state = S_INSTANTIATED;
}

/* the law of pysim.app.cosim.LiftOffController for time t and the measured contact */
static double law(Controller *c, double t, int contact) {
    if (!c->holding && t > c->t_on && !contact) {
        double ramp = fmin(c->T0 + c->rate * (t - c->t_on), c->T_max);
        c->held = fmin(ramp * (1 + c->margin), c->T_max);
        c->holding = 1;
    }
    if (c->holding) return c->held;
    if (t < c->t_on) return c->T0;
    return fmin(c->T0 + c->rate * (t - c->t_on), c->T_max);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    return c ? fmi2OK : fmi2Error;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    Controller *c;
    if (!cb || !cb->allocateMemory || !cb->freeMemory) return NULL;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, CONTROLLER_GUID) != 0) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                                   "fmi2Instantiate: Co-Simulation only, and the GUID must match this binary");
        return NULL;
    }
    c = (Controller *)cb->allocateMemory(1, sizeof(Controller));
    if (!c) return NULL;
    c->cb = *cb;
    snprintf(c->name, sizeof c->name, "%s", name ? name : "");
    defaults(c);
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    Controller *c = (Controller *)comp;
    if (c) c->cb.freeMemory(c);
}

#define CTRL Controller *c = (Controller *)comp; if (!c) return fmi2Error

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDef, fmi2Real stop) {
    CTRL;
    if (c->state != S_INSTANTIATED) return fail(c, "fmi2SetupExperiment", "only after instantiation");
    c->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    CTRL;
    if (c->state != S_INSTANTIATED) return fail(c, "fmi2EnterInitializationMode", "only after instantiation");
    c->state = S_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    CTRL;
    if (c->state != S_INIT) return fail(c, "fmi2ExitInitializationMode", "not in initialization mode");
    if (!(c->rate > 0 && c->margin >= 0 && c->T_max >= c->T0))
        return fail(c, "fmi2ExitInitializationMode", "rate > 0, margin >= 0 and T_max >= T0 are required");
    c->T = law(c, c->time, 1);             /* before any measurement: see the top of the file */
    c->state = S_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    CTRL;
    c->state = S_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    CTRL;
    defaults(c);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    size_t i;
    CTRL;
    for (i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_T0: v[i] = c->T0; break;
        case VR_RATE: v[i] = c->rate; break;
        case VR_T_ON: v[i] = c->t_on; break;
        case VR_MARGIN: v[i] = c->margin; break;
        case VR_T_MAX: v[i] = c->T_max; break;
        case VR_T:
            if (c->state == S_INIT) {          /* what initialisation will give, without committing it */
                Controller copy = *c;
                v[i] = law(&copy, c->time, 1);
            } else {
                v[i] = c->T;
            }
            break;
        default: return fail(c, "fmi2GetReal", "not a Real variable");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    size_t i;
    CTRL;
    if (c->state != S_INSTANTIATED && c->state != S_INIT) return fail(c, "fmi2SetReal", "parameters are fixed");
    for (i = 0; i < n; i++) {
        if (!isfinite(v[i])) return fail(c, "fmi2SetReal", "values must be finite");
        switch (vr[i]) {
        case VR_T0: c->T0 = v[i]; break;
        case VR_RATE: c->rate = v[i]; break;
        case VR_T_ON: c->t_on = v[i]; break;
        case VR_MARGIN: c->margin = v[i]; break;
        case VR_T_MAX: c->T_max = v[i]; break;
        default: return fail(c, "fmi2SetReal", "not a Real parameter");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    size_t i;
    CTRL;
    for (i = 0; i < n; i++) {
        if (vr[i] == VR_CONTACT) v[i] = c->contact;
        else if (vr[i] == VR_HOLDING) v[i] = c->holding;
        else return fail(c, "fmi2GetBoolean", "not a Boolean variable");
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    size_t i;
    CTRL;
    for (i = 0; i < n; i++) {
        if (vr[i] != VR_CONTACT) return fail(c, "fmi2SetBoolean", "only the input contact can be set");
        c->contact = v[i] != fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real dt, fmi2Boolean noSetPrior) {
    CTRL;
    if (c->state != S_STEP) return fail(c, "fmi2DoStep", "not initialised");
    if (!(dt > 0) || !isfinite(t)) return fail(c, "fmi2DoStep", "the step must be finite and > 0");
    c->T = law(c, t + dt, c->contact);       /* the torque for the step starting at t + dt */
    c->time = t + dt;
    return fmi2OK;
}

#define NOPE(FN, ARGS) fmi2Status FN ARGS { CTRL; return fail(c, #FN, "not supported by this FMU"); }
NOPE(fmi2GetInteger, (fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]))
NOPE(fmi2SetInteger, (fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]))
NOPE(fmi2GetString, (fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String v[]))
NOPE(fmi2SetString, (fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String v[]))
NOPE(fmi2GetFMUstate, (fmi2Component comp, fmi2FMUstate *s))
NOPE(fmi2SetFMUstate, (fmi2Component comp, fmi2FMUstate s))
NOPE(fmi2FreeFMUstate, (fmi2Component comp, fmi2FMUstate *s))
NOPE(fmi2SerializedFMUstateSize, (fmi2Component comp, fmi2FMUstate s, size_t *size))
NOPE(fmi2SerializeFMUstate, (fmi2Component comp, fmi2FMUstate s, fmi2Byte b[], size_t size))
NOPE(fmi2DeSerializeFMUstate, (fmi2Component comp, const fmi2Byte b[], size_t size, fmi2FMUstate *s))
NOPE(fmi2GetDirectionalDerivative, (fmi2Component comp, const fmi2ValueReference u[], size_t nu,
                                    const fmi2ValueReference k[], size_t nk, const fmi2Real dv[], fmi2Real dz[]))
NOPE(fmi2SetRealInputDerivatives, (fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                                   const fmi2Integer order[], const fmi2Real v[]))
NOPE(fmi2GetRealOutputDerivatives, (fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                                    const fmi2Integer order[], fmi2Real v[]))
NOPE(fmi2CancelStep, (fmi2Component comp))
NOPE(fmi2GetStatus, (fmi2Component comp, const fmi2StatusKind s, fmi2Status *v))
NOPE(fmi2GetIntegerStatus, (fmi2Component comp, const fmi2StatusKind s, fmi2Integer *v))
NOPE(fmi2GetBooleanStatus, (fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *v))
NOPE(fmi2GetStringStatus, (fmi2Component comp, const fmi2StatusKind s, fmi2String *v))

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *v) {
    CTRL;
    if (s != fmi2LastSuccessfulTime || !v) return fail(c, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime");
    *v = c->time;
    return fmi2OK;
}
