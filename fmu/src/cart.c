/* Model layer of the FMUs: see cart.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cart.h"
#include "cart_casadi.h"

#define PI 3.14159265358979323846
#define HALF_PI (0.5 * PI)
#define MODE_BAND 1e-10          /* m: within this of d = 0 the direction of d decides the mode */

void cart_defaults(Cart *m) {
    int i;
    memcpy(m->p, CART_P_DEFAULT, sizeof m->p);
    for (i = 0; i < CART_NVARS; i++) {
        if (CART_VARS[i].kind == V_PARAM) m->p[CART_VARS[i].index] = CART_VARS[i].start;
        if (CART_VARS[i].kind == V_XSTART) m->x[CART_VARS[i].index] = CART_VARS[i].start;
        if (CART_VARS[i].kind == V_INPUT) m->T = CART_VARS[i].start;
    }
    m->x[2] = m->x[3] = 0.0;
    m->contact = 1;
}

static int all_finite(const double *v, int n) {
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

int cart_derivatives(const Cart *m, const double *x, double *dx) {
    double contact = m->contact;
    const double *arg[4] = {x, m->p, &contact, &m->T};
    double *res[1] = {dx};
    if (cart_ode(arg, res, NULL, NULL, 0) != 0) return -1;
    return all_finite(dx, CART_NX) ? 0 : -1;
}

int cart_outputs(const Cart *m, double *y, double *d_dot) {
    double raw[CART_NRAW];
    double contact = m->contact;
    const double *arg[4] = {m->x, m->p, &contact, &m->T};
    double *res[1] = {raw};
    if (cart_out(arg, res, NULL, NULL, 0) != 0) return -1;
    if (y) memcpy(y, raw, CART_NY * sizeof(double));
    if (d_dot) *d_dot = raw[Y_D_DOT];
    return 0;
}

double cart_indicator(const Cart *m, const double *x) {
    /* d = e - R sin th with e = r - h, R = r - c (the same geometry as pysim/model.py) */
    return (m->p[P_r] - m->p[P_h]) - (m->p[P_r] - x[1]) * sin(x[0]);
}

int cart_mode(const Cart *m, const double *x) {
    double d = cart_indicator(m, x);
    if (d > MODE_BAND) return 1;
    if (d < -MODE_BAND) return 0;
    /* d' = -(R cos th th' - c' sin th) */
    {
        double R = m->p[P_r] - x[1];
        double d_dot = -(R * cos(x[0]) * x[2] - x[3] * sin(x[0]));
        return d_dot > 0 || (d_dot == 0 && d > 0);
    }
}

int cart_check_parameters(const Cart *m, char *msg, int n) {
    const double *p = m->p;
    const char *bad = NULL;
    int i;
    for (i = 0; i < CART_NP; i++)
        if (!isfinite(p[i])) { bad = "every parameter must be finite"; break; }
    if (!bad && !(p[P_m] > 0 && p[P_I] > 0 && p[P_b] > 0 && p[P_r] > 0 && p[P_g] > 0))
        bad = "m, I, b, r and g must be > 0";
    else if (!bad && !(p[P_k_c] > 0 && p[P_k_v] > 0))
        bad = "the tyre stiffnesses k_c and k_v must be > 0";
    else if (!bad && !(p[P_k_d] >= 0 && p[P_k_dv] >= 0))
        bad = "the damping constants k_d and k_dv must be >= 0";
    else if (!bad && !(p[P_h] > 0 && p[P_h] < p[P_r]))
        bad = "the step height h must satisfy 0 < h < r";
    else if (!bad && !(p[P_b] > p[P_r]))
        bad = "the wheelbase b must exceed the wheel radius r";
    if (bad) {
        snprintf(msg, n, "%s", bad);
        return -1;
    }
    return 0;
}

/* Damped Newton on the static residual, first with the tyre on the ground, then without; the
 * same procedure as pysim.simulate.equilibrium. */
int cart_equilibrium(Cart *m, char *msg, int n) {
    int mode, it;
    double r = m->p[P_r], h = m->p[P_h];
    for (mode = 1; mode >= 0; mode--) {
        double q[2], contact = mode;
        int ok = 0;
        q[0] = PI - acos(sqrt(h * (2 * r - h)) / r);      /* rigid contact angle, eq. (2) */
        q[1] = 0.0;
        for (it = 0; it < 60; it++) {
            double res[2], J[4], dq[2], det, step = 1.0, cand[2];
            const double *arg[4] = {q, m->p, &contact, &m->T};
            double *out[2] = {res, J};
            if (cart_static(arg, out, NULL, NULL, 0) != 0) break;
            /* CasADi stores J column-major: J = [J0 J2; J1 J3] */
            det = J[0] * J[3] - J[2] * J[1];
            if (!isfinite(det) || det == 0.0) break;
            dq[0] = -(J[3] * res[0] - J[2] * res[1]) / det;
            dq[1] = -(-J[1] * res[0] + J[0] * res[1]) / det;
            while (step > 1e-6) {            /* keep th inside (90 deg, 180 deg), |c| < r */
                cand[0] = q[0] + step * dq[0];
                cand[1] = q[1] + step * dq[1];
                if (cand[0] > HALF_PI && cand[0] < PI && fabs(cand[1]) < r) break;
                step *= 0.5;
            }
            q[0] = cand[0];
            q[1] = cand[1];
            if (fmax(fabs(step * dq[0]), fabs(step * dq[1])) < 1e-14) { ok = 1; break; }
        }
        if (ok) {
            double x[CART_NX] = {q[0], q[1], 0.0, 0.0};
            double d = cart_indicator(m, x);
            if ((mode == 1 && d > 0) || (mode == 0 && d <= 0)) {
                memcpy(m->x, x, sizeof x);
                m->contact = mode;
                return 0;
            }
        }
    }
    snprintf(msg, n, "no static equilibrium at the base of the step under the torque T = %g N m (h = %g m)",
             m->T, h);
    return -1;
}
