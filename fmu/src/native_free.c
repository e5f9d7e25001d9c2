/* The native engine of the free-wheel cart (native_free.h): start, torque input, mode switches,
 * the ends of a run and freesim's failure rules, in one call.
 *
 * Nothing of the model is written here.  The start is the model layer's model_initialize
 * (models/freecart/freecart.c: the stick equilibrium under the preload, or the approach), the
 * equations and the switching rules are the generated freecart_ode / freecart_rules (free.rules())
 * applied by the model layer's model_mode and model_switched inside solver.c's solver_integrate (the
 * FMUs' event engine: Dormand-Prince, every switch located to 1e-13 s).  This file adds:
 *   - the torque profile (the solver's input hook), given as segments T = a0 + a1 t;
 *   - the ends of a run (the rows of free.ENDS of free.rules' g, generated as native_free_ends: a
 *     run ends where one is > 0), as the solver's event hook;
 *   - freesim's failure rules where freesim applies them: at the ends of its integration windows
 *     (window_first after the start and after every switch, growing tenfold up to window, cut at
 *     the ends of the torque segments), once the torque is constant: thrown back (monitor thrown > 0
 *     at the window end) or at rest (monitor speed < FREE_V_REST on every one of the window's n_grid + 1
 *     samples, taken on the steps' interpolant, and monitor rest_stable > 0 at the window end);
 *   - dense output on a grid and at the events. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model.h"
#include "solver.h"
#include "native_free.h"
#include "freecart_casadi.h"
#include "native_free_casadi.h"

#if MODEL_NX + 4 != NFREE_NCOL
#error "NFREE_NCOL must be t, the states, the mode, the torque and E_tyre"
#endif

typedef struct {
    const NativeFreeOptions *o;
    double a0, a1;            /* torque of the present segment: a0 + a1 t */
    /* dense output */
    double *out;
    int out_cap, n_out, overflow;
    double t_grid0, t_next;
    long k_grid;
    /* the present window: start, length, next sample, whether every sample so far is at rest */
    double w_t0, w_span;
    int w_j, w_rest;
} Ctx;

static double torque(const Ctx *C, double t) { return C->a0 + C->a1 * t; }

/* free.rules() (generated: freecart_rules) at state x in the given mode under torque T */
static int rules_at(const Model *m, const double *x, int mode, double T, double *g, double *mon) {
    double md = mode, next[FREE_NSWITCH], c_next[FREE_NSWITCH];
    const double *arg[4] = {x, m->p, &md, &T};
    double *res[4] = {g, next, c_next, mon};
    return freecart_rules(arg, res, NULL, NULL, 0) != 0 ? -1 : 0;
}

static double monitor(const Model *m, const double *x, double T, int which) {
    double g[FREE_NCOND], mon[3];
    if (rules_at(m, x, m->mode, T, g, mon) != 0) return NAN;
    return mon[which];
}

/* ---------------------------------------------------------------------------------------------
 * Hooks of the solver
 * ------------------------------------------------------------------------------------------- */
static void input_hook(void *vctx, double t, Model *m) {
    m->u[0] = torque(vctx, t);
}

/* an end of the run: 1 + its position in free.ENDS where its switching function is > 0 (generated:
 * native_free_ends, those rows of freecart_rules' g) */
static int end_hook(void *vctx, const Model *m, double t, const double *x) {
    const Ctx *C = vctx;
    double g[NFREE_MAX_ENDS], md = m->mode, T = torque(C, t);
    const double *arg[4] = {x, m->p, &md, &T};
    double *res[1] = {g};
    int i;
    if (native_free_ends(arg, res, NULL, NULL, 0) != 0) return 0;
    for (i = 0; i < C->o->n_ends; i++)
        if (g[i] > 0) return i + 1;
    return 0;
}

static void emit(Ctx *C, const Model *m, double t, const double *x, int mode, double T) {
    double *row, md = mode;
    const double *arg[4] = {x, m->p, &md, &T};
    double *res[1];
    if (C->n_out >= C->out_cap) { C->overflow = 1; return; }
    row = C->out + (size_t)C->n_out * NFREE_NCOL;
    row[0] = t;
    memcpy(row + 1, x, MODEL_NX * sizeof(double));
    row[MODEL_NX + 1] = mode;
    row[MODEL_NX + 2] = T;
    res[0] = row + MODEL_NX + 3;
    if (native_free_tyre(arg, res, NULL, NULL, 0) != 0) row[MODEL_NX + 3] = NAN;
    C->n_out++;
}

/* a row at an event (unless the grid has one at that time already) */
static void emit_event(Ctx *C, const Model *m, double t, const double *x, int mode) {
    if (C->n_out > 0 && C->out[(size_t)(C->n_out - 1) * NFREE_NCOL] >= t) return;
    emit(C, m, t, x, mode, torque(C, t));
}

/* the window's sample j (j = 0: its start, j = n_grid: its end) */
static double sample_time(const Ctx *C, int j) {
    return j >= C->o->n_grid ? C->w_t0 + C->w_span : C->w_t0 + C->w_span * ((double)j / C->o->n_grid);
}

static void step_hook(void *vctx, const Model *m, double t0, const double *x0, const double *f0,
                      double t1, const double *x1, const double *f1) {
    Ctx *C = vctx;
    double y[MODEL_NX], h = t1 - t0;
    if (!(h > 0)) return;
    while (C->t_next <= t1 + 1e-15) {
        if (C->t_next > t0) {
            solver_hermite(x0, x1, f0, f1, h, (C->t_next - t0) / h, y);
            emit(C, m, C->t_next, y, m->mode, torque(C, C->t_next));
        }
        C->k_grid++;
        C->t_next = C->t_grid0 + C->k_grid * C->o->dt_out;
    }
    /* the window's samples in (t0, t1], while every one so far is at rest */
    while (C->w_rest && C->w_j <= C->o->n_grid) {
        double ts = sample_time(C, C->w_j), th;
        if (ts > t1 + 1e-15) break;
        th = fmin(1.0, fmax(0.0, (ts - t0) / h));
        solver_hermite(x0, x1, f0, f1, h, th, y);
        if (!(monitor(m, y, torque(C, ts), MON_SPEED) < FREE_V_REST)) C->w_rest = 0;
        C->w_j++;
    }
}

/* open a window at t (the state m->x) of length span */
static void window_open(Ctx *C, const Model *m, double t, double span) {
    C->w_t0 = t;
    C->w_span = span;
    C->w_j = 1;
    C->w_rest = t + span >= C->o->t_const - 1e-12 && monitor(m, m->x, torque(C, t), MON_SPEED) < FREE_V_REST;
}

static int add_event(double *ev_t, int *ev_info, int ev_cap, NativeFreeResult *res, double t, int kind, int a,
                     int b) {
    int i = res->n_events;
    if (i >= ev_cap) return -1;
    ev_t[i] = t;
    ev_info[3 * i] = kind;
    ev_info[3 * i + 1] = a;
    ev_info[3 * i + 2] = b;
    res->n_events++;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * The climb
 * ------------------------------------------------------------------------------------------- */
int native_free_climb(const double *p, const NativeFreeOptions *o, double *ev_t, int *ev_info, int ev_cap,
                      double *out, int out_cap, NativeFreeResult *res, char *msg, int n) {
    Model m;
    Solver s;
    Ctx C;
    double t, win;
    int k, switches = 0, done = 0;
#define EVENT(T_, KIND, A, B) do { if (add_event(ev_t, ev_info, ev_cap, res, T_, KIND, A, B)) return NFREE_ERR_CAP; } while (0)

    memset(res, 0, sizeof *res);
    memset(&C, 0, sizeof C);
    if (!(o->n_seg >= 1 && o->n_seg <= NFREE_MAX_SEG && o->n_ends >= 0 && o->n_ends <= NFREE_MAX_ENDS
          && o->n_ends == native_free_ends_sparsity_out(0)[0]
          && o->dt_out > 0 && o->rtol > 0 && o->window_first > 0 && o->window >= o->window_first && o->n_grid >= 1)) {
        snprintf(msg, n, "native_free_climb: bad options (segments, ends, dt_out, rtol, windows or grid)");
        return NFREE_ERR_SIM;
    }
    model_defaults(&m);
    memcpy(m.p, p, sizeof m.p);
    m.u[0] = o->T0;
    m.aux[0] = o->V_approach;
    if (model_check_parameters(&m, msg, n) != 0) return NFREE_ERR_START;
    if (model_initialize(&m, msg, n) != 0) return NFREE_ERR_START;

    C.o = o;
    C.out = out;
    C.out_cap = out_cap;
    C.a0 = o->T0;
    t = o->t_start;
    if (t > 0) {                       /* at rest under the preload until the torque changes */
        emit(&C, &m, 0.0, m.x, m.mode, o->T0);
        emit(&C, &m, t, m.x, m.mode, o->T0);
    }
    C.t_grid0 = t;
    C.k_grid = 1;
    C.t_next = t + o->dt_out;

    solver_init(&s, o->rtol);
    s.input = input_hook;
    s.event = end_hook;
    s.on_step = step_hook;
    s.ctx = &C;

    win = o->window_first;
    for (k = 0; k < o->n_seg && !done; k++) {
        double tb = o->seg[k][1];
        int first = 1;
        C.a0 = o->seg[k][2];
        C.a1 = o->seg[k][3];
        while (t < tb - 1e-12 && !done) {
            int event, before = m.mode;
            double span = fmin(win, tb - t);
            if (first) {
                emit(&C, &m, t, m.x, m.mode, torque(&C, t));
                first = 0;
            }
            window_open(&C, &m, t, span);
            if (solver_integrate(&s, &m, &t, t + span, &event, msg, n) != 0) {
                res->t_end = t;
                return NFREE_ERR_SIM;
            }
            if (event == SOLVER_END) {          /* a whole window: freesim's failure rules at its end */
                res->n_windows++;
                win = fmin(o->window, 10 * win);
                if (t >= o->t_const - 1e-12) {
                    double g[FREE_NCOND], mon[3];
                    if (rules_at(&m, m.x, m.mode, torque(&C, t), g, mon) != 0) {
                        snprintf(msg, n, "the rules could not be evaluated at t = %.9g s", t);
                        return NFREE_ERR_SIM;
                    }
                    if (mon[MON_THROWN] > 0) {
                        EVENT(t, NFREE_EV_THROWN, 0, 0);
                        res->verdict = NFREE_FAILED;
                        done = 1;
                    } else if (C.w_rest && C.w_j > o->n_grid && mon[MON_REST_STABLE] > 0) {
                        EVENT(t, NFREE_EV_AT_REST, 0, 0);
                        res->verdict = NFREE_FAILED;
                        done = 1;
                    }
                }
                continue;
            }
            emit_event(&C, &m, t, m.x, before);
            if (event == SOLVER_MODE_SWITCH) {
                EVENT(t, NFREE_EV_SWITCH, before, m.mode);
                if (++switches > o->max_events) {
                    snprintf(msg, n, "more than %d switching events (chattering) by t = %.6g s", o->max_events, t);
                    res->t_end = t;
                    return NFREE_ERR_CHATTER;
                }
                first = 1;
                win = o->window_first;
                continue;
            }
            EVENT(t, NFREE_EV_END, o->end_cond[event - 1], m.mode);
            res->verdict = o->end_verdict[event - 1];
            done = 1;
        }
    }
    emit_event(&C, &m, t, m.x, m.mode);     /* the end of the run (a failure at a window end, or t_max) */
#undef EVENT
    res->t_end = t;
    res->n_out = C.n_out;
    res->n_steps = s.n_steps;
    res->n_rejected = s.n_rejected;
    res->n_rhs = s.n_rhs;
    return C.overflow ? NFREE_ERR_CAP : 0;
}
