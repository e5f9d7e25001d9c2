/* The interface between a model and the shared FMI layer (instance.c, solver.c, fmi2.c, fmi3.c).
 *
 * A model is a set of ODEs x' = f(x, u, p) with an optional discrete mode (e.g. a contact) that
 * switches where an event indicator changes sign.  Each model of this folder (cart.c,
 * forklift.c) implements the functions below; its sizes and variable table come from the
 * generated variables.h.  The model layer knows nothing about FMI.
 */
#ifndef MODEL_H
#define MODEL_H

#include "variables.h"

typedef struct {
    double p[MODEL_NP];       /* parameters */
    double x[MODEL_NX];       /* continuous states */
    double u[MODEL_NU];       /* inputs */
    double aux[MODEL_NAUX];   /* further real parameters of the model layer (start values ...) */
    int flags[MODEL_NFLAGS];  /* Boolean parameters */
    int mode;                 /* discrete mode (0 if the model has none) */
} Model;

/* parameters, inputs, aux values and flags set to the start values of the variable table
 * (model_common.c) */
void model_apply_starts(Model *m);
void model_defaults(Model *m);
/* dx = f(x) in the present mode; 0, or -1 if not finite */
int model_derivatives(const Model *m, const double *x, double *dx);
/* the outputs, in the order of variables.h */
int model_outputs(const Model *m, double *y);
/* event indicators (MODEL_NZ of them) */
void model_indicators(const Model *m, const double *x, double *z);
/* the mode the state calls for */
int model_mode(const Model *m, const double *x);
/* after a switch from old_mode to m->mode: reset the states that jump there; 1 if any changed */
int model_switched(Model *m, int old_mode);
/* parameter sanity: 0 or -1 with a message */
int model_check_parameters(const Model *m, char *msg, int msg_len);
/* the initial state (and mode) from parameters and inputs: 0 or -1 with a message */
int model_initialize(Model *m, char *msg, int msg_len);

#endif
