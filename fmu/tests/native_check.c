/* Exercises the native climb engine (fmu/src/native.c) from C, for the sanitizer test
 * (tests/native/test_native.py): verdicts of the main cases, the error returns (bad parameters,
 * chattering, arrays too small) and a second call after each error.  Prints one line per check
 * and "N failed checks" at the end; exit status 1 if any failed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "variables.h"
#include "native.h"

#define CAP 20000
static double out[CAP * NATIVE_NCOL];
static int failed = 0;

static void check(int ok, const char *what) {
    printf("%s %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) failed++;
}

static int run(const double *p, NativeOptions o, int ev_cap, int out_cap, NativeResult *r, char *msg) {
    double ev_t[64];
    int ev_k[64];
    return native_climb(p, &o, ev_t, ev_k, ev_cap, out, out_cap, r, msg, 256);
}

int main(void) {
    double p[MODEL_NP], q[MODEL_NP];
    char msg[256];
    NativeResult r;
    NativeOptions step = {NATIVE_STEP, 0.73, 3.92, 3.0, 0.0, 13.0, 1e-8, 1e-3, 1, 200, 1, 1};
    NativeOptions o;
    int rc;
    memcpy(p, MODEL_P_DEFAULT, sizeof p);        /* the paper's cart at the 16 mm step */

    rc = run(p, step, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict == NATIVE_CLIMBED && r.n_events == 2, "16 mm, 3.92 N m climbs");
    check(fabs(r.t_end - 3.66636) < 1e-4 && r.n_out > 600, "top at 3.666 s, dense output");
    o = step; o.T1 = 3.5;
    rc = run(p, o, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict == NATIVE_FAILED, "16 mm, 3.5 N m fails (proven)");
    o = step; o.T1 = 3.5; o.stop_at_failure = 0; o.t_max = 5.0;
    rc = run(p, o, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict == NATIVE_FAILED && fabs(r.t_end - 5.0) < 1e-12, "failure noted, run on to t_max");
    o = step; o.kind = NATIVE_RAMP; o.T1 = 4.6; o.rate = 0.5; o.t_max = 20.0;
    rc = run(p, o, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict == NATIVE_CLIMBED, "ramp 0.5 N m/s to 4.6 N m climbs");
    o = step; o.t_max = 3.2;
    rc = run(p, o, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict == NATIVE_UNDECIDED, "undecided at t_max");
    rc = run(p, step, 64, 10, &r, msg);
    check(rc == -2, "output array too small: -2");
    rc = run(p, step, 1, CAP, &r, msg);
    check(rc == -2, "event array too small: -2");
    o = step; o.max_events = 0;
    rc = run(p, o, 64, CAP, &r, msg);
    check(rc == -1 && strstr(msg, "chattering") != NULL, "more contact events than allowed: -1 with a message");
    memcpy(q, p, sizeof q);
    q[P_m] = -1.0;
    rc = run(q, step, 64, CAP, &r, msg);
    check(rc == -1 && msg[0] != 0, "negative mass: -1 with a message");
    memcpy(q, p, sizeof q);
    q[P_k_c] = 50.0 * q[P_m] * q[P_g] / q[P_b];       /* K = 50 */
    q[P_h] = 0.05 * q[P_r];
    o = step; o.T1 = 2.0;
    rc = run(q, o, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict == NATIVE_INVALID && r.invalid_reason == NATIVE_INV_C_H,
          "soft tyre at a low step: invalid, c >= h");
    o.domain = 0; o.t_max = r.t_end + 0.01;
    rc = run(q, o, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict != NATIVE_INVALID, "the same without the domain rules runs on");
    rc = run(p, step, 64, CAP, &r, msg);
    check(rc == 0 && r.verdict == NATIVE_CLIMBED, "a call after the errors climbs again");
    {
        double th[2048], V[2048], Vmax[2048];
        int nb = native_barrier(p, 3.92, r.th0, th, V, Vmax, 2048, msg, 256);
        int mono = nb > 0;
        for (int i = 1; i < nb; i++) mono = mono && th[i] >= th[i - 1] && Vmax[i] >= Vmax[i - 1];
        check(nb >= 256 && mono, "barrier: sorted angles, non-decreasing running maximum");
        check(native_barrier(p, 3.92, r.th0, th, V, Vmax, 10, msg, 256) == -1, "barrier arrays too small: -1");
    }
    printf("%d failed checks\n", failed);
    return failed != 0;
}
