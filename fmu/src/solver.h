/* Embedded integrator of the co-simulation interface and of the native climb engine (native.c):
 * Dormand-Prince 5(4) with adaptive steps and location of events -- the mode switches of a model
 * (model.h) and, optionally, the conditions of a caller (top reached, failure proven, ...).
 * Knows nothing about FMI. */
#ifndef SOLVER_H
#define SOLVER_H

#include "model.h"

/* Optional hooks of a caller (all NULL after solver_init: the FMUs use none of them).
 * input:   sets the model's inputs at time t before every right-hand side evaluation (inputs that
 *          vary within a step, e.g. a torque ramp); without it the inputs are held.
 * event:   a condition code of the state at time t: 0 while nothing happens, > 0 once the
 *          caller's condition holds (it is located like a mode switch and ends solver_integrate).
 * on_step: called after every accepted step with both ends, their derivatives and the step's
 *          mode (for dense output: the cubic Hermite interpolant, solver_hermite). */
typedef void (*SolverInputFn)(void *ctx, double t, Model *m);
typedef int (*SolverEventFn)(void *ctx, const Model *m, double t, const double *x);
typedef void (*SolverStepFn)(void *ctx, const Model *m, double t0, const double *x0, const double *f0,
                             double t1, const double *x1, const double *f1);

typedef struct {
    double rtol, atol;      /* error tolerances per component */
    double h;               /* step size to try next, s (carried over between calls) */
    long n_steps, n_rejected, n_events, n_rhs;
    SolverInputFn input;
    SolverEventFn event;
    SolverStepFn on_step;
    void *ctx;
} Solver;

#define SOLVER_END 0             /* solver_integrate reached t_end */
#define SOLVER_MODE_SWITCH (-1)  /* it stopped at a mode switch (the mode is changed already) */

FMU_INTERNAL void solver_init(Solver *s, double rtol);
/* Integrate m->x from t to t_end with the inputs held constant; on a mode switch the step is cut
 * at the switch (located to 1e-13 s) and the mode changed.  Returns 0, or -1 with a message. */
FMU_INTERNAL int solver_advance(Solver *s, Model *m, double t, double t_end, char *msg, int msg_len);
/* The event engine under solver_advance: integrate from *t towards t_end and stop at the first
 * event, located to 1e-13 s on the step's interpolant and then stepped to exactly.  *event is
 * SOLVER_END, SOLVER_MODE_SWITCH or the caller's code (s->event; checked at *t first, so a
 * condition that holds at the start returns at once).  *t is the time reached.  Returns 0, or -1
 * with a message. */
FMU_INTERNAL int solver_integrate(Solver *s, Model *m, double *t, double t_end, int *event, char *msg, int msg_len);
/* the cubic Hermite interpolant of a step [0, h] at fraction th */
FMU_INTERNAL void solver_hermite(const double *y0, const double *y1, const double *f0, const double *f1, double h,
                    double th, double *y);

#endif
