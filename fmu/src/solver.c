/* Dormand-Prince 5(4) with event location: see solver.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "solver.h"

#define N MODEL_NX
#define MAX_STEPS 2000000L
#define MAX_EVENTS_PER_CALL 1000

static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561, A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247, A64 = 49.0 / 176,
                    A65 = -5103.0 / 18656;
static const double B1 = 35.0 / 384, B3 = 500.0 / 1113, B4 = 125.0 / 192, B5 = -2187.0 / 6784, B6 = 11.0 / 84;
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920, E5 = -17253.0 / 339200,
                    E6 = 22.0 / 525, E7 = -1.0 / 40;

void solver_init(Solver *s, double rtol) {
    memset(s, 0, sizeof *s);
    s->rtol = rtol;
    s->atol = rtol * 1e-2;
    s->h = 1e-4;
}

/* the right-hand side at time t (the caller's input hook sets time-varying inputs first) */
static int rhs(Solver *s, Model *m, double t, const double *x, double *dx) {
    if (s->input) s->input(s->ctx, t, m);
    s->n_rhs++;
    return model_derivatives(m, x, dx);
}

/* the error norm: the root of the sum of squares over every state divided by MODEL_NX_NORM(m), the
 * number of states that count (a model's variables.h may leave out of the mean the states that an
 * option keeps at 0, e.g. the free-wheel cart's currents without an inductive drive and its drive
 * energies without a motor, so that the integration is the one of the model without them) */
#ifndef MODEL_NX_NORM
#define MODEL_NX_NORM(m) N
#endif

/* one Dormand-Prince step of size h from (t, y) (k1 = f(t, y) given); writes y1, k7 = f(t + h, y1)
 * and the error norm; returns -1 if the right-hand side failed */
static int dp_step(Solver *s, Model *m, double t, const double *y, const double *k1, double h,
                   double *y1, double *k7, double *err) {
    double k2[N], k3[N], k4[N], k5[N], k6[N], yt[N], e = 0;
    int i;
#define RHS(TT, X, K) do { if (rhs(s, m, TT, X, K) != 0) return -1; } while (0)
    for (i = 0; i < N; i++) yt[i] = y[i] + h * A21 * k1[i];
    RHS(t + C2 * h, yt, k2);
    for (i = 0; i < N; i++) yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    RHS(t + C3 * h, yt, k3);
    for (i = 0; i < N; i++) yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    RHS(t + C4 * h, yt, k4);
    for (i = 0; i < N; i++) yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    RHS(t + C5 * h, yt, k5);
    for (i = 0; i < N; i++)
        yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    RHS(t + h, yt, k6);
    for (i = 0; i < N; i++) y1[i] = y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
    RHS(t + h, y1, k7);
#undef RHS
    for (i = 0; i < N; i++) {
        double sc = s->atol + s->rtol * fmax(fabs(y[i]), fabs(y1[i]));
        double ei = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]) / sc;
        e += ei * ei;
    }
    *err = sqrt(e / MODEL_NX_NORM(m));
    return isfinite(*err) ? 0 : -1;
}

void solver_hermite(const double *y0, const double *y1, const double *f0, const double *f1, double h,
                    double th, double *y) {
    double h00 = (1 + 2 * th) * (1 - th) * (1 - th), h10 = th * (1 - th) * (1 - th);
    double h01 = th * th * (3 - 2 * th), h11 = th * th * (th - 1);
    int i;
    for (i = 0; i < N; i++) y[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
}

/* what happens at state x (time t): bit 1 a mode switch is due, bit 2 the caller's condition */
static int happens(const Solver *s, const Model *m, double t, const double *x, int *code, int *next_mode) {
    int next = model_mode(m, x), what = next != m->mode;
    if (next_mode) *next_mode = next;
    *code = s->event ? s->event(s->ctx, m, t, x) : 0;
    return what | (*code != 0 ? 2 : 0);
}

/* the exact state y (and its derivative f) one step of fraction frac of h from (t, m->x) reaches,
 * and what happens there; -1 if the right-hand side failed */
static int exact_happens(Solver *s, Model *m, double t, const double *k1, double h, double frac, double *y,
                         double *f, int *code, int *next_mode) {
    double err;
    if (dp_step(s, m, t, m->x, k1, frac * h, y, f, &err) != 0) return -1;
    return happens(s, m, t + frac * h, y, code, next_mode);
}

/* The interpolant's bracket [lo, hi] of the first event point (fractions of the step h from t; the
 * event seen at the step's end y1, f1) checked on exact steps: where a switching function depends
 * on stiff quantities (a tyre force), the step's cubic interpolant can misplace it by more than the
 * step's error.  If the exact state at hi does not show the event yet (or the one at lo shows it
 * already), exact states are taken later (earlier) in strides growing eightfold from the bracket's
 * width until two of them bracket the event, the event is located to 1e-13 s on the interpolant
 * between those two, and that bracket is checked the same way, until exact states confirm it.
 * at_end: what happens at the step's end (what, code, next mode).  0, or -1 if the right-hand side
 * failed. */
static int exact_bracket(Solver *s, Model *m, double t, const double *k1, double h, const double *y1,
                         const double *f1, const int *at_end, double *lo, double *hi, int *what_hi, int *code_hi,
                         int *mode_hi) {
    double ya[N], fa[N], yb[N], fb[N], yt[N];
    int round;
#define SEEN(W) do { *what_hi = (W); *code_hi = c; if ((W) & 1) *mode_hi = mode; } while (0)
    for (round = 0; round < 20; round++) {
        double a, b, d = fmax(*hi - *lo, 1e-13 / h);
        int w = 0, c, mode, it;
        if (*hi < 1.0 && (w = exact_happens(s, m, t, k1, h, *hi, ya, fa, &c, &mode)) == 0) {
            a = *hi;                     /* later than the interpolant said: the first exact state that shows it */
            for (;;) {
                b = fmin(1.0, a + d);
                if (b >= 1.0) {
                    memcpy(yb, y1, sizeof yb);
                    memcpy(fb, f1, sizeof fb);
                    *what_hi = at_end[0]; *code_hi = at_end[1]; *mode_hi = at_end[2];
                    break;
                }
                if ((w = exact_happens(s, m, t, k1, h, b, yb, fb, &c, &mode)) < 0) return -1;
                if (w) { SEEN(w); break; }
                a = b;
                memcpy(ya, yb, sizeof ya);
                memcpy(fa, fb, sizeof fa);
                d *= 8;
            }
        } else {
            if (w < 0) return -1;
            if (*hi < 1.0) SEEN(w);
            if (!(*lo > 0.0) || (w = exact_happens(s, m, t, k1, h, *lo, yb, fb, &c, &mode)) == 0) return 0;
            if (w < 0) return -1;
            SEEN(w);
            b = *lo;                     /* earlier than the interpolant said: the last exact state without it */
            for (;;) {
                a = fmax(0.0, b - d);
                if (a <= 0.0) {
                    memcpy(ya, m->x, sizeof ya);
                    memcpy(fa, k1, sizeof fa);
                    break;
                }
                if ((w = exact_happens(s, m, t, k1, h, a, ya, fa, &c, &mode)) < 0) return -1;
                if (!w) break;
                SEEN(w);
                b = a;
                memcpy(yb, ya, sizeof yb);
                memcpy(fb, fa, sizeof fb);
                d *= 8;
            }
        }
        for (it = 0, *lo = a, *hi = b; it < 60 && (*hi - *lo) * h > 1e-13; it++) {
            double mid = 0.5 * (*lo + *hi);
            solver_hermite(ya, yb, fa, fb, (b - a) * h, (mid - a) / (b - a), yt);
            w = happens(s, m, t + mid * h, yt, &c, &mode);
            if (w) {
                *hi = mid;
                SEEN(w);
            } else *lo = mid;
        }
    }
#undef SEEN
    return 0;
}

int solver_integrate(Solver *s, Model *m, double *tp, double t_end, int *event, char *msg, int n) {
    double k1[N], y1[N], k7[N], err, t = *tp;
    long steps = 0;
    int code, mode_hi = m->mode;
    *event = SOLVER_END;
    if (!(t_end >= t)) {
        snprintf(msg, n, "cannot integrate backwards (from %g s to %g s)", t, t_end);
        return -1;
    }
    if (s->event && (code = s->event(s->ctx, m, t, m->x)) != 0) {
        *event = code;
        return 0;
    }
    if (rhs(s, m, t, m->x, k1) != 0) {
        snprintf(msg, n, "the right-hand side is not finite at t = %g s", t);
        return -1;
    }
    while (t_end - t > 1e-14 * fmax(1.0, fabs(t_end))) {
        double h = fmin(s->h, t_end - t);
        int last = h >= t_end - t, what;
        if (++steps > MAX_STEPS) {
            snprintf(msg, n, "more than %ld steps between %g s and %g s", MAX_STEPS, *tp, t_end);
            *tp = t;
            return -1;
        }
        if (dp_step(s, m, t, m->x, k1, h, y1, k7, &err) != 0 || err > 1.0) {
            if (err > 1.0 && isfinite(err)) {
                s->h = h * fmax(0.2, 0.9 * pow(err, -0.2));
            } else {
                s->h = 0.25 * h;
            }
            s->n_rejected++;
            if (s->h < 1e-14 * fmax(1.0, fabs(t))) {
                snprintf(msg, n, "step size underflow at t = %.9g s (the model cannot be integrated here)", t);
                *tp = t;
                return -1;
            }
            continue;
        }
        s->n_steps++;
        what = happens(s, m, last ? t_end : t + h, y1, &code, &mode_hi);
        if (what) {
            /* an event in (t, t + h]: bisect on the interpolant for its first point, check the
             * bracket on exact steps, then take one step exactly to it */
            double lo = 0.0, hi = 1.0, yt[N], he, te;
            int it, what_hi = what, code_hi = code, w, c, mode_mid, at_end[3] = {what, code, mode_hi};
            for (it = 0; it < 60 && (hi - lo) * h > 1e-13; it++) {
                double mid = 0.5 * (lo + hi);
                solver_hermite(m->x, y1, k1, k7, h, mid, yt);
                w = happens(s, m, t + mid * h, yt, &c, &mode_mid);
                if (w) {
                    hi = mid; what_hi = w; code_hi = c;
                    if (w & 1) mode_hi = mode_mid;
                } else lo = mid;
            }
            if (exact_bracket(s, m, t, k1, h, y1, k7, at_end, &lo, &hi, &what_hi, &code_hi, &mode_hi) != 0) {
                snprintf(msg, n, "the right-hand side failed locating the event near t = %.9g s", t + hi * h);
                *tp = t;
                return -1;
            }
            he = hi * h;
            te = hi == 1.0 && last ? t_end : t + he;
            if (hi < 1.0 && dp_step(s, m, t, m->x, k1, he, y1, k7, &err) != 0) {
                snprintf(msg, n, "the right-hand side failed at the event near t = %.9g s", t + he);
                *tp = t;
                return -1;
            }
            if (s->on_step) s->on_step(s->ctx, m, t, m->x, k1, te, y1, k7);
            memcpy(m->x, y1, sizeof y1);
            t = te;
            *tp = t;
            if (what_hi & 1) {
                /* the located point is past the switch; if the exact state there does not show it
                 * yet, the mode the interpolant called for at that point is taken */
                int next = model_mode(m, m->x), old = m->mode;
                m->mode = next != m->mode ? next : mode_hi;
                model_switched(m, old);
                s->n_events++;
                *event = SOLVER_MODE_SWITCH;
                return 0;
            }
            /* the caller's condition: confirmed on the exact state (else the interpolant was off:
             * go on from this point, which lies before the event) */
            if (s->event && (c = s->event(s->ctx, m, t, m->x)) != 0) {
                *event = c;
                return 0;
            }
            (void)code_hi;
            if (rhs(s, m, t, m->x, k1) != 0) {
                snprintf(msg, n, "the right-hand side is not finite at t = %.9g s", t);
                return -1;
            }
            continue;
        }
        if (s->on_step) s->on_step(s->ctx, m, t, m->x, k1, last ? t_end : t + h, y1, k7);
        memcpy(m->x, y1, sizeof y1);
        memcpy(k1, k7, sizeof k7);
        t = last ? t_end : t + h;
        {
            double fac = err > 0 ? 0.9 * pow(err, -0.2) : 5.0;
            double h_new = h * fmin(5.0, fmax(0.2, fac));
            if (!last || h_new < s->h) s->h = h_new;   /* a step shortened to hit t_end keeps the old size */
        }
    }
    *tp = t_end;
    return 0;
}

int solver_advance(Solver *s, Model *m, double t, double t_end, char *msg, int n) {
    int events = 0, event;
    for (;;) {
        if (solver_integrate(s, m, &t, t_end, &event, msg, n) != 0) return -1;
        if (event == SOLVER_END) return 0;
        if (event != SOLVER_MODE_SWITCH) {
            snprintf(msg, n, "unexpected event %d at t = %.9g s", event, t);
            return -1;
        }
        if (++events > MAX_EVENTS_PER_CALL) {
            snprintf(msg, n, "more than %d contact switches in one step (chattering) at t = %.9g s",
                     MAX_EVENTS_PER_CALL, t);
            return -1;
        }
    }
}
