/* Shared FMI layer: see instance.h. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "instance.h"
#include "model_jac.h"

static const char *MODE_NAMES[] = {"Instantiated", "Initialization Mode", "Event Mode", "Continuous-Time Mode",
                                   "Step Mode", "Terminated", "Error"};

static void set_defaults(Instance *inst) {
    model_defaults(&inst->model);
    inst->time = 0.0;
    inst->tolerance = 1e-8;
    inst->mode = M_INSTANTIATED;
}

Instance *instance_new(const char *name, int co_simulation, int fmi_version, int logging_on, LogFn log, void *env) {
    Instance *inst = calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    inst->name = malloc(strlen(name ? name : "") + 1);
    if (!inst->name) { free(inst); return NULL; }
    strcpy(inst->name, name ? name : "");
    inst->co_simulation = co_simulation;
    inst->fmi_version = fmi_version;
    inst->logging_on = logging_on;
    inst->log = log;
    inst->env = env;
    set_defaults(inst);
    return inst;
}

void instance_free(Instance *inst) {
    if (!inst) return;
    free(inst->name);
    free(inst);
}

void instance_reset(Instance *inst) { set_defaults(inst); }

int instance_error(Instance *inst, const char *function, const char *fmt, ...) {
    char buf[512], msg[640];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    snprintf(msg, sizeof msg, "%s: %s", function, buf);
    if (inst->log) inst->log(inst, ST_ERROR, "logStatusError", msg);
    return ST_ERROR;
}

void instance_debug(Instance *inst, const char *fmt, ...) {
    char buf[512];
    va_list ap;
    if (!inst->logging_on || !inst->log) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    inst->log(inst, ST_OK, "logEvents", buf);
}

int instance_require(Instance *inst, const char *function, unsigned mask) {
    if (mask & MASK(inst->mode)) return ST_OK;
    return instance_error(inst, function, "not allowed in %s", MODE_NAMES[inst->mode]);
}

static const VarInfo *lookup(Instance *inst, const char *function, unsigned vr) {
    if (vr >= MODEL_NVARS || (MODEL_VARS[vr].kind == V_TIME && inst->fmi_version == 2)) {
        instance_error(inst, function, "unknown value reference %u", vr);
        return NULL;
    }
    return &MODEL_VARS[vr];
}

/* initial state in Initialization Mode, from the present parameters and inputs */
static int initial_state(Instance *inst, const char *function) {
    char msg[256];
    if (model_check_parameters(&inst->model, msg, sizeof msg) != 0)
        return instance_error(inst, function, "invalid parameters: %s", msg);
    if (model_initialize(&inst->model, msg, sizeof msg) != 0) return instance_error(inst, function, "%s", msg);
    return ST_OK;
}

static unsigned ALL_ACTIVE = MASK(M_INSTANTIATED) | MASK(M_INIT) | MASK(M_EVENT) | MASK(M_CONT) | MASK(M_STEP) |
                             MASK(M_TERMINATED);

int instance_get_real(Instance *inst, const char *function, unsigned vr, double *value) {
    const VarInfo *v = lookup(inst, function, vr);
    if (!v) return ST_ERROR;
    if (instance_require(inst, function, ALL_ACTIVE) != ST_OK) return ST_ERROR;
    if (v->kind == V_FLAG || v->kind == V_MODE || v->kind == V_PFLAG)
        return instance_error(inst, function, "%s is a Boolean", v->name);
    if (inst->mode == M_INIT && (v->kind == V_STATE || v->kind == V_DERIV || v->kind == V_OUTPUT))
        if (initial_state(inst, function) != ST_OK) return ST_ERROR;
    switch (v->kind) {
    case V_TIME: *value = inst->time; return ST_OK;
    case V_PARAM: *value = inst->model.p[v->index]; return ST_OK;
    case V_AUX: *value = inst->model.aux[v->index]; return ST_OK;
    case V_INPUT: *value = inst->model.u[v->index]; return ST_OK;
    case V_STATE: *value = inst->model.x[v->index]; return ST_OK;
    case V_DERIV: {
        double dx[MODEL_NX];
        if (model_derivatives(&inst->model, inst->model.x, dx) != 0)
            return instance_error(inst, function, "the derivatives are not finite at t = %g s", inst->time);
        *value = dx[v->index];
        return ST_OK;
    }
    case V_OUTPUT: {
        double y[MODEL_NY];
        if (model_outputs(&inst->model, y) != 0)
            return instance_error(inst, function, "the outputs could not be evaluated at t = %g s", inst->time);
        *value = y[v->index];
        return ST_OK;
    }
    default: return instance_error(inst, function, "%s cannot be read as a real", v->name);
    }
}

int instance_set_real(Instance *inst, const char *function, unsigned vr, double value) {
    const VarInfo *v = lookup(inst, function, vr);
    unsigned before_init = MASK(M_INSTANTIATED) | MASK(M_INIT);
    if (!v) return ST_ERROR;
    if (!isfinite(value)) return instance_error(inst, function, "%s = %g is not a finite number", v->name, value);
    switch (v->kind) {
    case V_PARAM: {
        unsigned allowed = before_init;
        if (v->tunable) allowed |= inst->co_simulation ? MASK(M_STEP) : MASK(M_EVENT);
        if (instance_require(inst, function, allowed) != ST_OK) return ST_ERROR;
        if (v->tunable && value < 0) return instance_error(inst, function, "%s must be >= 0, got %g", v->name, value);
        inst->model.p[v->index] = value;
        return ST_OK;
    }
    case V_AUX:
        if (instance_require(inst, function, before_init) != ST_OK) return ST_ERROR;
        inst->model.aux[v->index] = value;
        return ST_OK;
    case V_INPUT:
        if (instance_require(inst, function, before_init | MASK(M_EVENT) | MASK(M_CONT) | MASK(M_STEP)) != ST_OK)
            return ST_ERROR;
        inst->model.u[v->index] = value;
        return ST_OK;
    case V_STATE:
        /* FMI 3.0.2: in Continuous-Time Mode a continuous state may also be set with fmi3SetFloat64 */
        if (inst->fmi_version == 3 && !inst->co_simulation && inst->mode == M_CONT) {
            inst->model.x[v->index] = value;
            return ST_OK;
        }
        return instance_error(inst, function, "%s is a continuous state: settable only with SetContinuousStates%s",
                              v->name, inst->fmi_version == 3 ? " or, in Continuous-Time Mode, SetFloat64" : "");
    default:
        return instance_error(inst, function, "%s is not a parameter or input and cannot be set", v->name);
    }
}

int instance_get_bool(Instance *inst, const char *function, unsigned vr, int *value) {
    const VarInfo *v = lookup(inst, function, vr);
    if (!v) return ST_ERROR;
    if (instance_require(inst, function, ALL_ACTIVE) != ST_OK) return ST_ERROR;
    if (v->kind == V_FLAG) { *value = inst->model.flags[v->index]; return ST_OK; }
    if (v->kind == V_PFLAG) { *value = inst->model.p[v->index] != 0.0; return ST_OK; }
    if (v->kind == V_MODE) {
        if (inst->mode == M_INIT && initial_state(inst, function) != ST_OK) return ST_ERROR;
        *value = (inst->model.mode >> v->index) & 1;     /* a Boolean mode output is one bit of the mode */
        return ST_OK;
    }
    return instance_error(inst, function, "%s is not a Boolean", v->name);
}

int instance_set_bool(Instance *inst, const char *function, unsigned vr, int value) {
    const VarInfo *v = lookup(inst, function, vr);
    if (!v) return ST_ERROR;
    if (v->kind != V_FLAG && v->kind != V_PFLAG)
        return instance_error(inst, function, "%s is not a Boolean parameter", v->name);
    if (instance_require(inst, function, MASK(M_INSTANTIATED) | MASK(M_INIT)) != ST_OK) return ST_ERROR;
    if (v->kind == V_PFLAG) inst->model.p[v->index] = value != 0 ? 1.0 : 0.0;
    else inst->model.flags[v->index] = value != 0;
    return ST_OK;
}

int instance_enter_initialization(Instance *inst, int tolerance_defined, double tolerance, double start_time) {
    const char *fn = "EnterInitializationMode";
    if (instance_require(inst, fn, MASK(M_INSTANTIATED)) != ST_OK) return ST_ERROR;
    if (!isfinite(start_time)) return instance_error(inst, fn, "the start time must be finite");
    if (tolerance_defined) {
        if (!(tolerance > 0 && tolerance < 1)) return instance_error(inst, fn, "tolerance %g must be in (0, 1)", tolerance);
        inst->tolerance = tolerance;
    }
    inst->time = start_time;
    inst->mode = M_INIT;
    return ST_OK;
}

int instance_exit_initialization(Instance *inst) {
    const char *fn = "ExitInitializationMode";
    if (instance_require(inst, fn, MASK(M_INIT)) != ST_OK) return ST_ERROR;
    if (initial_state(inst, fn) != ST_OK) { inst->mode = M_ERROR; return ST_ERROR; }
    solver_init(&inst->solver, inst->tolerance);
    instance_debug(inst, "initialised at t = %g s (mode %d)", inst->time, inst->model.mode);
    inst->mode = inst->co_simulation ? M_STEP : M_EVENT;
    return ST_OK;
}

int instance_terminate(Instance *inst) {
    if (instance_require(inst, "Terminate", MASK(M_EVENT) | MASK(M_CONT) | MASK(M_STEP) | MASK(M_INIT)) != ST_OK)
        return ST_ERROR;
    inst->mode = M_TERMINATED;
    return ST_OK;
}

/* --- Model Exchange ----------------------------------------------------------------------- */
static int require_me(Instance *inst, const char *fn, unsigned mask) {
    if (inst->co_simulation) return instance_error(inst, fn, "only for Model Exchange");
    return instance_require(inst, fn, mask);
}

int instance_set_time(Instance *inst, double t) {
    if (require_me(inst, "SetTime", MASK(M_EVENT) | MASK(M_CONT)) != ST_OK) return ST_ERROR;
    if (!isfinite(t)) return instance_error(inst, "SetTime", "time %g is not finite", t);
    inst->time = t;
    return ST_OK;
}

int instance_set_states(Instance *inst, const double *x, size_t nx) {
    const char *fn = "SetContinuousStates";
    size_t i;
    if (require_me(inst, fn, MASK(M_CONT)) != ST_OK) return ST_ERROR;
    if (nx != MODEL_NX || !x) return instance_error(inst, fn, "expected %d states, got %zu", MODEL_NX, nx);
    for (i = 0; i < nx; i++)
        if (!isfinite(x[i])) return instance_error(inst, fn, "state %zu = %g is not finite", i, x[i]);
    memcpy(inst->model.x, x, sizeof inst->model.x);
    return ST_OK;
}

int instance_get_states(Instance *inst, const char *fn, double *x, size_t nx) {
    if (require_me(inst, fn, MASK(M_INIT) | MASK(M_EVENT) | MASK(M_CONT) | MASK(M_TERMINATED)) != ST_OK)
        return ST_ERROR;
    if (nx != MODEL_NX || !x) return instance_error(inst, fn, "expected %d states, got %zu", MODEL_NX, nx);
    if (inst->mode == M_INIT && initial_state(inst, fn) != ST_OK) return ST_ERROR;
    memcpy(x, inst->model.x, sizeof inst->model.x);
    return ST_OK;
}

int instance_get_derivatives(Instance *inst, double *dx, size_t nx) {
    const char *fn = "GetDerivatives";
    if (require_me(inst, fn, MASK(M_INIT) | MASK(M_EVENT) | MASK(M_CONT) | MASK(M_TERMINATED)) != ST_OK)
        return ST_ERROR;
    if (nx != MODEL_NX || !dx) return instance_error(inst, fn, "expected %d derivatives, got %zu", MODEL_NX, nx);
    if (inst->mode == M_INIT && initial_state(inst, fn) != ST_OK) return ST_ERROR;
    if (model_derivatives(&inst->model, inst->model.x, dx) != 0)
        return instance_error(inst, fn, "the derivatives are not finite at t = %g s", inst->time);
    return ST_OK;
}

int instance_get_indicators(Instance *inst, double *z, size_t nz) {
    const char *fn = "GetEventIndicators";
    if (require_me(inst, fn, MASK(M_INIT) | MASK(M_EVENT) | MASK(M_CONT) | MASK(M_TERMINATED)) != ST_OK)
        return ST_ERROR;
    if (nz != MODEL_NZ || (nz && !z))
        return instance_error(inst, fn, "expected %d event indicators, got %zu", MODEL_NZ, nz);
    if (inst->mode == M_INIT && initial_state(inst, fn) != ST_OK) return ST_ERROR;
    if (nz) model_indicators(&inst->model, inst->model.x, z);
    return ST_OK;
}

int instance_update_discrete(Instance *inst, int *values_changed, int *states_changed) {
    int mode, old;
    if (require_me(inst, "UpdateDiscreteStates", MASK(M_EVENT)) != ST_OK) return ST_ERROR;
    mode = model_mode(&inst->model, inst->model.x);
    old = inst->model.mode;
    *values_changed = mode != old;
    *states_changed = 0;
    if (*values_changed) instance_debug(inst, "t = %.12g s: mode %d -> %d", inst->time, old, mode);
    inst->model.mode = mode;
    if (*values_changed) *states_changed = model_switched(&inst->model, old);
    return ST_OK;
}

int instance_enter_event_mode(Instance *inst, const char *fn) {
    if (require_me(inst, fn, MASK(M_EVENT) | MASK(M_CONT)) != ST_OK) return ST_ERROR;
    inst->mode = M_EVENT;
    return ST_OK;
}

int instance_enter_continuous_mode(Instance *inst) {
    if (require_me(inst, "EnterContinuousTimeMode", MASK(M_EVENT)) != ST_OK) return ST_ERROR;
    inst->mode = M_CONT;
    return ST_OK;
}

int instance_completed_step(Instance *inst) {
    return require_me(inst, "CompletedIntegratorStep", MASK(M_CONT));
}

/* --- Co-Simulation ------------------------------------------------------------------------ */
int instance_do_step(Instance *inst, double t, double h) {
    const char *fn = "DoStep";
    char msg[256];
    if (!inst->co_simulation) return instance_error(inst, fn, "only for Co-Simulation");
    if (instance_require(inst, fn, MASK(M_STEP)) != ST_OK) return ST_ERROR;
    if (!isfinite(t) || !isfinite(h)) return instance_error(inst, fn, "time and step size must be finite");
    if (!(h > 0)) return instance_error(inst, fn, "the communication step size must be > 0, got %g s", h);
    if (fabs(t - inst->time) > 1e-9 * fmax(1.0, fabs(t)))
        return instance_error(inst, fn, "the step starts at t = %.12g s but the FMU is at %.12g s", t, inst->time);
    {
        long before = inst->solver.n_events;
        if (solver_advance(&inst->solver, &inst->model, inst->time, t + h, msg, sizeof msg) != 0) {
            inst->mode = M_ERROR;
            return instance_error(inst, fn, "%s", msg);
        }
        if (inst->solver.n_events != before)
            instance_debug(inst, "t = %.12g s: mode switch(es) in this step, mode = %d", t + h, inst->model.mode);
    }
    inst->time = t + h;
    return ST_OK;
}

/* --- FMU state ---------------------------------------------------------------------------- */
#define STATE_MAGIC "PYSIMFS2"
#ifndef MODEL_BUILD
#define MODEL_BUILD ""          /* a build outside pysim.fmi.build: tagged by model and version only */
#endif

/* A state names what wrote it: the model, the FMI version (2.0 and 3.0 binaries differ in their
 * interface and their instance data), the build (a hash of the sources, generated code and
 * variable table the binary was made from) and the instantiation token / GUID.  A state is taken
 * only by an instance of the same model, version and build. */
typedef struct {
    char magic[8];
    char model[48];             /* MODEL_ID */
    int fmi_version;            /* 2 or 3 */
    char build[40];             /* MODEL_BUILD */
    char token[40];             /* the FMI 3 instantiation token or the FMI 2 GUID */
    int co_simulation;
    Mode mode;
    Model model_data;
    double time, tolerance;
    Solver solver;
} InstanceState;

static const char *own_token(const Instance *inst) { return inst->fmi_version == 3 ? MODEL_TOKEN3 : MODEL_GUID2; }

static void state_fill(const Instance *inst, InstanceState *s) {
    memset(s, 0, sizeof *s);
    memcpy(s->magic, STATE_MAGIC, 8);
    strncpy(s->model, MODEL_ID, sizeof s->model - 1);
    s->fmi_version = inst->fmi_version;
    strncpy(s->build, MODEL_BUILD, sizeof s->build - 1);
    strncpy(s->token, own_token(inst), sizeof s->token - 1);
    s->co_simulation = inst->co_simulation;
    s->mode = inst->mode;
    s->model_data = inst->model;
    s->time = inst->time;
    s->tolerance = inst->tolerance;
    s->solver = inst->solver;
}

static unsigned STATE_MODES = MASK(M_INSTANTIATED) | MASK(M_INIT) | MASK(M_EVENT) | MASK(M_CONT) | MASK(M_STEP) |
                              MASK(M_TERMINATED);

int instance_get_state(Instance *inst, const char *fn, void **state) {
    InstanceState *s;
    if (instance_require(inst, fn, STATE_MODES) != ST_OK) return ST_ERROR;
    if (!state) return instance_error(inst, fn, "NULL state pointer");
    s = (InstanceState *)*state;            /* an earlier state is overwritten in place */
    if (!s) {
        s = malloc(sizeof *s);
        if (!s) return instance_error(inst, fn, "out of memory");
    } else if (memcmp(s->magic, STATE_MAGIC, 8) != 0) {
        return instance_error(inst, fn, "the state to overwrite was not made by this FMU");
    }
    state_fill(inst, s);
    *state = s;
    return ST_OK;
}

static int state_valid(Instance *inst, const char *fn, const InstanceState *s) {
    if (memcmp(s->magic, STATE_MAGIC, 8) != 0)
        return instance_error(inst, fn, "the data is not an FMU state of %s (FMI %d.0)", MODEL_ID, inst->fmi_version);
    if (strncmp(s->model, MODEL_ID, sizeof s->model) != 0)
        return instance_error(inst, fn, "the FMU state is of the model %.47s, this FMU is %s", s->model, MODEL_ID);
    if (s->fmi_version != inst->fmi_version)
        return instance_error(inst, fn, "the FMU state was written by the FMI %d.0 FMU of %s, this is its FMI %d.0 FMU",
                              s->fmi_version, MODEL_ID, inst->fmi_version);
    if (strncmp(s->build, MODEL_BUILD, sizeof s->build) != 0 || strncmp(s->token, own_token(inst), sizeof s->token) != 0)
        return instance_error(inst, fn, "the FMU state was written by another build of %s (build %.39s, this is %s)",
                              MODEL_ID, s->build, MODEL_BUILD);
    if (s->co_simulation != inst->co_simulation)
        return instance_error(inst, fn, "the FMU state is of a %s instance, this one is %s",
                              s->co_simulation ? "Co-Simulation" : "Model Exchange",
                              inst->co_simulation ? "Co-Simulation" : "Model Exchange");
    if (s->mode < M_INSTANTIATED || s->mode > M_TERMINATED)
        return instance_error(inst, fn, "the FMU state is corrupt (mode %d)", (int)s->mode);
    return ST_OK;
}

int instance_set_state(Instance *inst, const char *fn, const void *state) {
    const InstanceState *s = (const InstanceState *)state;
    if (instance_require(inst, fn, STATE_MODES) != ST_OK) return ST_ERROR;
    if (!s) return instance_error(inst, fn, "NULL state");
    if (state_valid(inst, fn, s) != ST_OK) return ST_ERROR;
    inst->mode = s->mode;
    inst->model = s->model_data;
    inst->time = s->time;
    inst->tolerance = s->tolerance;
    inst->solver = s->solver;
    return ST_OK;
}

void instance_free_state(void *state) { free(state); }

size_t instance_serialized_size(void) { return sizeof(InstanceState); }

int instance_serialize(Instance *inst, const char *fn, const void *state, unsigned char *bytes, size_t size) {
    if (!state || !bytes) return instance_error(inst, fn, "NULL state or buffer");
    if (size != sizeof(InstanceState))
        return instance_error(inst, fn, "the buffer has %zu bytes, the state needs %zu", size, sizeof(InstanceState));
    if (state_valid(inst, fn, (const InstanceState *)state) != ST_OK) return ST_ERROR;
    memcpy(bytes, state, sizeof(InstanceState));
    return ST_OK;
}

int instance_deserialize(Instance *inst, const char *fn, const unsigned char *bytes, size_t size, void **state) {
    InstanceState tmp, *s;
    if (!bytes || !state) return instance_error(inst, fn, "NULL buffer or state pointer");
    if (size != sizeof(InstanceState))
        return instance_error(inst, fn, "%zu bytes are not a serialized state of this FMU (%zu bytes)", size,
                              sizeof(InstanceState));
    memcpy(&tmp, bytes, sizeof tmp);
    if (state_valid(inst, fn, &tmp) != ST_OK) return ST_ERROR;
    s = (InstanceState *)*state;
    if (!s) {
        s = malloc(sizeof *s);
        if (!s) return instance_error(inst, fn, "out of memory");
    }
    *s = tmp;
    *state = s;
    return ST_OK;
}

/* --- directional and adjoint derivatives -------------------------------------------------- */
#define JAC_ROWS (MODEL_NX + MODEL_NY_REAL)
#define JAC_COLS (MODEL_NX + MODEL_NU_REAL)

static int jacobian(Instance *inst, const char *fn, double *J) {
    double mode = inst->model.mode;
    const double *arg[4] = {inst->model.x, inst->model.u, inst->model.p, &mode};
    double *res[1] = {J};
    casadi_int sz_arg = 0, sz_res = 0, sz_iw = 0, sz_w = 0;
    int rc;
    double *w = NULL;
    casadi_int *iw = NULL;
    if (model_jac_work(&sz_arg, &sz_res, &sz_iw, &sz_w) != 0 || sz_arg > 4 || sz_res > 1)
        return instance_error(inst, fn, "the Jacobian code has an unexpected signature");
    if (sz_w > 0 && !(w = malloc((size_t)sz_w * sizeof *w))) return instance_error(inst, fn, "out of memory");
    if (sz_iw > 0 && !(iw = malloc((size_t)sz_iw * sizeof *iw))) { free(w); return instance_error(inst, fn, "out of memory"); }
    rc = model_jac(arg, res, iw, w, 0);
    free(w);
    free(iw);
    return rc == 0 ? ST_OK : instance_error(inst, fn, "the Jacobian could not be evaluated at t = %g s", inst->time);
}

/* row of an unknown in J (-1 - k for the output state x_k, whose row is the unit vector e_k) */
static int jac_row(Instance *inst, const char *fn, unsigned vr, int *row) {
    const VarInfo *v = lookup(inst, fn, vr);
    if (!v) return ST_ERROR;
    switch (v->kind) {
    case V_DERIV: *row = v->index; return ST_OK;
    case V_OUTPUT: *row = MODEL_NX + v->index; return ST_OK;
    case V_STATE: *row = -1 - v->index; return ST_OK;
    default: return instance_error(inst, fn, "%s is not a state derivative, output or state", v->name);
    }
}

static int jac_col(Instance *inst, const char *fn, unsigned vr, int *col) {
    const VarInfo *v = lookup(inst, fn, vr);
    if (!v) return ST_ERROR;
    switch (v->kind) {
    case V_STATE: *col = v->index; return ST_OK;
    case V_INPUT: *col = MODEL_NX + v->index; return ST_OK;
    default: return instance_error(inst, fn, "%s is not a continuous state or an input", v->name);
    }
}

static double jac_entry(const double *J, int row, int col) {
    if (row < 0) return col == -1 - row ? 1.0 : 0.0;
    return J[row + JAC_ROWS * col];
}

int instance_derivatives(Instance *inst, const char *fn, const unsigned *unknowns, size_t nu, const unsigned *knowns,
                         size_t nk, const double *seed, size_t nseed, double *sens, size_t nsens, int adjoint) {
    double J[JAC_ROWS * JAC_COLS > 0 ? JAC_ROWS * JAC_COLS : 1];
    int rows[JAC_ROWS + MODEL_NX], cols[JAC_COLS];
    size_t i, j;
    if (instance_require(inst, fn, MASK(M_INIT) | MASK(M_EVENT) | MASK(M_CONT) | MASK(M_STEP) | MASK(M_TERMINATED)) != ST_OK)
        return ST_ERROR;
    if ((nu && !unknowns) || (nk && !knowns) || (nseed && !seed) || (nsens && !sens))
        return instance_error(inst, fn, "NULL array");
    if (nseed != (adjoint ? nu : nk) || nsens != (adjoint ? nk : nu))
        return instance_error(inst, fn, "%zu seeds and %zu sensitivities for %zu unknowns and %zu knowns", nseed, nsens,
                              nu, nk);
    if (nu > sizeof rows / sizeof rows[0] || nk > sizeof cols / sizeof cols[0])
        return instance_error(inst, fn, "more unknowns or knowns than the FMU has (%zu, %zu)", nu, nk);
    for (i = 0; i < nu; i++)
        if (jac_row(inst, fn, unknowns[i], &rows[i]) != ST_OK) return ST_ERROR;
    for (j = 0; j < nk; j++)
        if (jac_col(inst, fn, knowns[j], &cols[j]) != ST_OK) return ST_ERROR;
    if (inst->mode == M_INIT && initial_state(inst, fn) != ST_OK) return ST_ERROR;
    if (jacobian(inst, fn, J) != ST_OK) return ST_ERROR;
    if (!adjoint) {
        for (i = 0; i < nu; i++) {
            double acc = 0.0;
            for (j = 0; j < nk; j++) acc += jac_entry(J, rows[i], cols[j]) * seed[j];
            sens[i] = acc;
        }
    } else {
        for (j = 0; j < nk; j++) {
            double acc = 0.0;
            for (i = 0; i < nu; i++) acc += seed[i] * jac_entry(J, rows[i], cols[j]);
            sens[j] = acc;
        }
    }
    return ST_OK;
}
