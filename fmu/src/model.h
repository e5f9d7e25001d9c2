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

/* Linkage of everything below the FMI API (model.h, solver.h, instance.h).  An FMU is compiled as
 * one translation unit (sources/all.c, written by pysim.fmi.build), which defines FMU_INTERNAL as
 * `static` before including the parts: a function declared static here keeps internal linkage at
 * its definition (C99 6.2.2), so the binary exports only the FMI functions and two FMUs can be
 * linked into one program.  Compiled as separate files (the native engine, the misuse test) the
 * functions have external linkage as usual. */
#ifndef FMU_INTERNAL
#define FMU_INTERNAL
#endif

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
FMU_INTERNAL void model_apply_starts(Model *m);
FMU_INTERNAL void model_defaults(Model *m);
/* dx = f(x) in the present mode; 0, or -1 if not finite */
FMU_INTERNAL int model_derivatives(const Model *m, const double *x, double *dx);
/* the outputs, in the order of variables.h */
FMU_INTERNAL int model_outputs(const Model *m, double *y);
/* event indicators (MODEL_NZ of them) */
FMU_INTERNAL void model_indicators(const Model *m, const double *x, double *z);
/* the mode the state calls for */
FMU_INTERNAL int model_mode(const Model *m, const double *x);
/* after a switch from old_mode to m->mode: reset the states that jump there; 1 if any changed */
FMU_INTERNAL int model_switched(Model *m, int old_mode);
/* parameter sanity: 0 or -1 with a message */
FMU_INTERNAL int model_check_parameters(const Model *m, char *msg, int msg_len);
/* the initial state (and mode) from parameters and inputs: 0 or -1 with a message */
FMU_INTERNAL int model_initialize(Model *m, char *msg, int msg_len);

#endif
