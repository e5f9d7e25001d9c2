/* The FMI plumbing shared by fmi3.c and fmi2.c: one instance, its state machine, value-reference
 * access, initialisation, Model Exchange and Co-Simulation operations.  Version-specific files
 * only translate types and signatures.  Status values are those of fmi2Status/fmi3Status
 * (OK 0, Warning 1, Discard 2, Error 3, Fatal 4). */
#ifndef INSTANCE_H
#define INSTANCE_H

#include "model.h"
#include "solver.h"

enum { ST_OK = 0, ST_WARNING = 1, ST_DISCARD = 2, ST_ERROR = 3, ST_FATAL = 4 };

typedef enum { M_INSTANTIATED, M_INIT, M_EVENT, M_CONT, M_STEP, M_TERMINATED, M_ERROR } Mode;

struct Instance;
typedef void (*LogFn)(struct Instance *inst, int status, const char *category, const char *message);

typedef struct Instance {
    char *name;
    int co_simulation;          /* 1: Co-Simulation, 0: Model Exchange */
    int fmi_version;            /* 2 or 3 */
    int logging_on;
    Mode mode;
    Model model;
    double time;
    double tolerance;           /* relative tolerance of the embedded solver */
    Solver solver;
    LogFn log;
    void *env;                  /* the importer's environment / callbacks */
    void *callbacks;            /* FMI 2: the callback struct */
} Instance;

FMU_INTERNAL Instance *instance_new(const char *name, int co_simulation, int fmi_version, int logging_on, LogFn log, void *env);
FMU_INTERNAL void instance_free(Instance *inst);
FMU_INTERNAL void instance_reset(Instance *inst);
FMU_INTERNAL int instance_error(Instance *inst, const char *function, const char *fmt, ...);
FMU_INTERNAL void instance_debug(Instance *inst, const char *fmt, ...);

/* mode checks: returns ST_OK or logs and returns ST_ERROR */
FMU_INTERNAL int instance_require(Instance *inst, const char *function, unsigned mode_mask);
#define MASK(m) (1u << (m))

FMU_INTERNAL int instance_get_real(Instance *inst, const char *function, unsigned vr, double *value);
FMU_INTERNAL int instance_set_real(Instance *inst, const char *function, unsigned vr, double value);
FMU_INTERNAL int instance_get_bool(Instance *inst, const char *function, unsigned vr, int *value);
FMU_INTERNAL int instance_set_bool(Instance *inst, const char *function, unsigned vr, int value);

FMU_INTERNAL int instance_enter_initialization(Instance *inst, int tolerance_defined, double tolerance, double start_time);
FMU_INTERNAL int instance_exit_initialization(Instance *inst);
FMU_INTERNAL int instance_terminate(Instance *inst);

/* Model Exchange */
FMU_INTERNAL int instance_set_time(Instance *inst, double t);
FMU_INTERNAL int instance_set_states(Instance *inst, const double *x, size_t nx);
FMU_INTERNAL int instance_get_states(Instance *inst, const char *function, double *x, size_t nx);
FMU_INTERNAL int instance_get_derivatives(Instance *inst, double *dx, size_t nx);
FMU_INTERNAL int instance_get_indicators(Instance *inst, double *z, size_t nz);
/* the mode the state calls for (and the states that jump with it: *states_changed) */
FMU_INTERNAL int instance_update_discrete(Instance *inst, int *values_changed, int *states_changed);
FMU_INTERNAL int instance_enter_event_mode(Instance *inst, const char *function);
FMU_INTERNAL int instance_enter_continuous_mode(Instance *inst);
FMU_INTERNAL int instance_completed_step(Instance *inst);

/* Co-Simulation */
FMU_INTERNAL int instance_do_step(Instance *inst, double t, double h);

/* FMU state: a copy of everything that evolves (model, time, state machine, solver step size), so
 * a restored instance continues bit for bit.  The serialized form is a fixed-size record tagged
 * with the model, the FMI version, the build (MODEL_BUILD) and the instantiation token / GUID: it is
 * taken only by the same FMU binary (on the same platform); any other is refused with a message. */
FMU_INTERNAL int instance_get_state(Instance *inst, const char *function, void **state);
FMU_INTERNAL int instance_set_state(Instance *inst, const char *function, const void *state);
FMU_INTERNAL void instance_free_state(void *state);
FMU_INTERNAL size_t instance_serialized_size(void);
FMU_INTERNAL int instance_serialize(Instance *inst, const char *function, const void *state, unsigned char *bytes, size_t size);
FMU_INTERNAL int instance_deserialize(Instance *inst, const char *function, const unsigned char *bytes, size_t size, void **state);

/* Directional (adjoint = 0) or adjoint (adjoint = 1) derivatives of state derivatives, outputs and
 * output states with respect to states and inputs, from the CasADi-generated Jacobian:
 * forward: sens[i] = sum_j J[unknown_i, known_j] seed[j] (nseed = nk, nsens = nu);
 * adjoint: sens[j] = sum_i seed[i] J[unknown_i, known_j] (nseed = nu, nsens = nk). */
FMU_INTERNAL int instance_derivatives(Instance *inst, const char *function, const unsigned *unknowns, size_t nu,
                         const unsigned *knowns, size_t nk, const double *seed, size_t nseed, double *sens,
                         size_t nsens, int adjoint);

#endif
