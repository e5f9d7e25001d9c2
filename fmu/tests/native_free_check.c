/* Exercises the native free-wheel engine (fmu/src/native_free.c) from C, for the sanitizer test
 * (tests/native/test_native_free.py): the verdicts of the main cases (slip and climb, thrown back,
 * bounce, domain exit, undecided), the error returns (arrays too small, chattering, no start state,
 * bad options) and a call after each error.  Prints one line per check and "N failed checks" at the
 * end; exit status 1 if any failed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "variables.h"
#include "native_free.h"

#define CAP 20000
static double out[CAP * NFREE_NCOL];
static int failed = 0;

static void check(int ok, const char *what) {
    printf("%s %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) failed++;
}

/* a step from 0.73 N m to T at t_on (t_on = 0: an approach from the impact) */
static NativeFreeOptions options(double T, double t_on, double V, double t_max) {
    NativeFreeOptions o;
    memset(&o, 0, sizeof o);
    o.n_seg = 1;
    o.seg[0][0] = t_on; o.seg[0][1] = t_max; o.seg[0][2] = T; o.seg[0][3] = 0.0;
    o.T0 = 0.73; o.t_start = t_on; o.t_const = t_on; o.V_approach = V;
    o.rtol = 1e-8; o.dt_out = 1e-3; o.window_first = 1e-3; o.window = 0.2; o.n_grid = 200; o.max_events = 400;
    o.n_ends = 2;
    o.end_cond[0] = G_INVALID; o.end_verdict[0] = NFREE_INVALID;
    o.end_cond[1] = G_TOP; o.end_verdict[1] = NFREE_CLIMBED;
    return o;
}

static int run(const double *p, NativeFreeOptions o, int ev_cap, int out_cap, NativeFreeResult *r, char *msg) {
    double ev_t[512];
    int ev_info[3 * 512];
    return native_free_climb(p, &o, ev_t, ev_info, ev_cap, out, out_cap, r, msg, 256);
}

int main(void) {
    double p[MODEL_NP], q[MODEL_NP];
    char msg[256];
    NativeFreeResult r;
    NativeFreeOptions o;
    int rc;
    memcpy(p, MODEL_P_DEFAULT, sizeof p);        /* the paper's cart at the 16 mm step, mu = 100 */
    p[P_mu] = 1.2;

    rc = run(p, options(3.92, 3.0, 0.0, 13.0), 512, CAP, &r, msg);
    check(rc == 0 && r.verdict == NFREE_CLIMBED && r.n_events == 3, "16 mm, 3.92 N m, mu 1.2: slips, climbs");
    check(fabs(r.t_end - 3.32258) < 1e-5 && r.n_out > 300, "top at 3.32258 s, dense output");
    rc = run(p, options(2.9, 3.0, 0.0, 13.0), 512, CAP, &r, msg);
    check(rc == 0 && r.verdict == NFREE_FAILED, "16 mm, 2.9 N m fails (thrown back)");
    memcpy(q, p, sizeof q);
    q[P_mu] = 100.0;
    rc = run(q, options(4.0, 0.0, 0.2, 10.0), 512, CAP, &r, msg);
    check(rc == 0 && r.verdict == NFREE_CLIMBED && r.n_events > 5, "approach 0.2 m/s, 4 N m: bounces, climbs");
    q[P_h] = 0.004;
    rc = run(q, options(2.0, 0.0, 2.0, 10.0), 512, CAP, &r, msg);
    check(rc == 0 && r.verdict == NFREE_INVALID, "approach 2 m/s on 4 mm: the compression reaches h (invalid)");
    rc = run(p, options(3.92, 3.0, 0.0, 3.1), 512, CAP, &r, msg);
    check(rc == 0 && r.verdict == NFREE_UNDECIDED && fabs(r.t_end - 3.1) < 1e-12, "undecided at t_max");
    rc = run(p, options(3.92, 3.0, 0.0, 13.0), 512, 10, &r, msg);
    check(rc == NFREE_ERR_CAP, "output array too small: -2");
    rc = run(p, options(3.92, 3.0, 0.0, 13.0), 1, CAP, &r, msg);
    check(rc == NFREE_ERR_CAP, "event array too small: -2");
    o = options(3.92, 3.0, 0.0, 13.0);
    o.max_events = 0;
    rc = run(p, o, 512, CAP, &r, msg);
    check(rc == NFREE_ERR_CHATTER && strstr(msg, "chattering") != NULL, "more switches than allowed: -4");
    memcpy(q, p, sizeof q);
    q[P_mu] = 0.3;
    rc = run(q, options(3.92, 3.0, 0.0, 13.0), 512, CAP, &r, msg);
    check(rc == NFREE_ERR_START && strstr(msg, "cannot rest") != NULL, "mu 0.3 cannot hold the cart: -3");
    q[P_mu] = 1.2;
    q[P_m] = -1.0;
    rc = run(q, options(3.92, 3.0, 0.0, 13.0), 512, CAP, &r, msg);
    check(rc == NFREE_ERR_START && strstr(msg, "must be > 0") != NULL, "negative mass refused: -3");
    o = options(3.92, 3.0, 0.0, 13.0);
    o.n_seg = 0;
    rc = run(p, o, 512, CAP, &r, msg);
    check(rc == NFREE_ERR_SIM && strstr(msg, "bad options") != NULL, "no torque segment: -1");
    rc = run(p, options(3.92, 3.0, 0.0, 13.0), 512, CAP, &r, msg);
    check(rc == 0 && r.verdict == NFREE_CLIMBED, "a call after the errors climbs again");
    printf("%d failed checks\n", failed);
    return failed != 0;
}
