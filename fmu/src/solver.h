/* Embedded integrator of the co-simulation interface: Dormand-Prince 5(4) with adaptive steps and
 * location of the mode switches of a model (model.h).  Knows nothing about FMI. */
#ifndef SOLVER_H
#define SOLVER_H

#include "model.h"

typedef struct {
    double rtol, atol;      /* error tolerances per component */
    double h;               /* step size to try next, s (carried over between calls) */
    long n_steps, n_rejected, n_events, n_rhs;
} Solver;

void solver_init(Solver *s, double rtol);
/* Integrate m->x from t to t_end with the inputs held constant; on a mode switch the step is cut
 * at the switch (located to 1e-13 s) and the mode changed.  Returns 0, or -1 with a message. */
int solver_advance(Solver *s, Model *m, double t, double t_end, char *msg, int msg_len);

#endif
