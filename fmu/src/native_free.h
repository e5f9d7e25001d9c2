/* The native engine of the free-wheel cart: one whole climb per call, on the FreeWheelCart FMU's
 * model layer (models/freecart/freecart.c), its generated code (freecart_casadi.c: the equations and
 * free.rules() as freecart_rules) and the FMUs' event engine (solver.c).  Called from Python through
 * ctypes (pysim/native/free.py).  Built into its own library (the model layer is sized by the
 * free-wheel cart's variables.h), see pysim/native/build.py. */
#ifndef NATIVE_FREE_H
#define NATIVE_FREE_H

#define NFREE_MAX_SEG 4
#define NFREE_MAX_ENDS 4

/* verdicts */
#define NFREE_UNDECIDED 0
#define NFREE_CLIMBED 1
#define NFREE_FAILED 2
#define NFREE_INVALID 3

/* event kinds (a mode switch carries the mode before and after it: the caller names it) */
#define NFREE_EV_SWITCH 1         /* info: mode before, mode after */
#define NFREE_EV_END 2            /* an end of the run; info: its row of g (free.CONDITIONS), the mode */
#define NFREE_EV_AT_REST 3        /* failed: at rest below the top */
#define NFREE_EV_THROWN 4         /* failed: thrown back */

/* return codes besides 0 */
#define NFREE_ERR_SIM (-1)        /* the integration failed (message) */
#define NFREE_ERR_CAP (-2)        /* an output array is too small */
#define NFREE_ERR_START (-3)      /* no start state (model_initialize's message) */
#define NFREE_ERR_CHATTER (-4)    /* more mode switches than max_events */

typedef struct {
    int n_seg;                    /* torque segments T = a0 + a1 t (TorqueInput.segments) */
    double seg[NFREE_MAX_SEG][4]; /* t_a, t_b, a0, a1 */
    double T0;                    /* preload: the torque of the start state, N m */
    double t_start;               /* integration starts here (the cart rests before), s */
    double t_const;               /* the torque is constant from here on, s */
    double V_approach;            /* 0: standing start; > 0: approach at this speed, m/s */
    double rtol;                  /* relative tolerance of the integrator (absolute: rtol / 100) */
    double dt_out;                /* output grid, s (events are recorded besides) */
    double window_first, window;  /* freesim's window schedule: first window after a switch, longest, s */
    int n_grid;                   /* samples per window where the speed is judged (freesim.N_OUT) */
    int max_events;               /* more mode switches than this: chattering, an error */
    int n_ends;                   /* the conditions that end a run (free.ENDS, in their order, as */
    int end_cond[NFREE_MAX_ENDS];  /*   native_free_ends gives them): their rows of freecart_rules' g */
    int end_verdict[NFREE_MAX_ENDS]; /* and the verdict each one gives (NFREE_CLIMBED, NFREE_INVALID) */
} NativeFreeOptions;

typedef struct {
    int verdict;                  /* NFREE_UNDECIDED ... NFREE_INVALID */
    int n_events, n_out;          /* entries written to the event and output arrays */
    double t_end;                 /* s */
    long n_steps, n_rejected, n_rhs, n_windows;
} NativeFreeResult;

/* output rows: t, the 21 states of the model layer (pysim.fmi.freecart.STATES: the currents, then the
 * drive's energies last), the integer mode, the torque, the FMU's output E_tyre (J) */
#define NFREE_NCOL 25
/* events: ev_t[i] and ev_info[3 i .. 3 i + 2] = kind and its two numbers (NFREE_EV_*) */
int native_free_climb(const double *p, const NativeFreeOptions *opt, double *ev_t, int *ev_info, int ev_cap,
                      double *out, int out_cap, NativeFreeResult *res, char *msg, int msg_len);

#endif
