/* Two source-built FMI 3.0 FMUs linked into one program: each all.c compiled with its own
 * FMI3_FUNCTION_PREFIX (A_ and B_), then linked with this file.  The link succeeds only if the two
 * FMUs share no external symbol besides their prefixed FMI functions.  Both are instantiated
 * (Co-Simulation) and stepped in turn with a torque step; one line per step:
 *   t  out_A  out_B
 * Built and run by tests/fmi/test_strict_importers.py.
 * Usage: two_fmus token_A vr_T_A vr_out_A token_B vr_T_B vr_out_B */
#include <stdio.h>
#include <stdlib.h>

#include "fmi3FunctionTypes.h"

#define DECLARE(P)                                                           \
    extern fmi3InstantiateCoSimulationTYPE P##fmi3InstantiateCoSimulation;  \
    extern fmi3EnterInitializationModeTYPE P##fmi3EnterInitializationMode;  \
    extern fmi3ExitInitializationModeTYPE P##fmi3ExitInitializationMode;    \
    extern fmi3SetFloat64TYPE P##fmi3SetFloat64;                            \
    extern fmi3GetFloat64TYPE P##fmi3GetFloat64;                            \
    extern fmi3DoStepTYPE P##fmi3DoStep;                                    \
    extern fmi3TerminateTYPE P##fmi3Terminate;                              \
    extern fmi3FreeInstanceTYPE P##fmi3FreeInstance;
DECLARE(A_)
DECLARE(B_)

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    fprintf(stderr, "[%s] %s\n", (const char *)env, message);
}

#define CHECK(call)                                                    \
    do {                                                               \
        if ((call) != fmi3OK) {                                        \
            fprintf(stderr, "failed: %s\n", #call);                    \
            return 1;                                                  \
        }                                                              \
    } while (0)

int main(int argc, char **argv) {
    fmi3Instance a, b;
    fmi3ValueReference vta, voa, vtb, vob;
    fmi3Boolean ev, term, early;
    fmi3Float64 last, T, ya, yb, t = 0.0, dt = 1e-3;
    int k;
    if (argc != 7) {
        fprintf(stderr, "usage: %s token_A vr_T_A vr_out_A token_B vr_T_B vr_out_B\n", argv[0]);
        return 2;
    }
    vta = (fmi3ValueReference)atoi(argv[2]);
    voa = (fmi3ValueReference)atoi(argv[3]);
    vtb = (fmi3ValueReference)atoi(argv[5]);
    vob = (fmi3ValueReference)atoi(argv[6]);
    a = A_fmi3InstantiateCoSimulation("a", argv[1], NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, "a",
                                      logger, NULL);
    b = B_fmi3InstantiateCoSimulation("b", argv[4], NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, "b",
                                      logger, NULL);
    if (!a || !b) {
        fprintf(stderr, "instantiation failed\n");
        return 1;
    }
    CHECK(A_fmi3EnterInitializationMode(a, fmi3True, 1e-8, 0.0, fmi3False, 0.0));
    CHECK(B_fmi3EnterInitializationMode(b, fmi3True, 1e-8, 0.0, fmi3False, 0.0));
    CHECK(A_fmi3ExitInitializationMode(a));
    CHECK(B_fmi3ExitInitializationMode(b));
    for (k = 0; k < 3300; k++) {
        T = t >= 3.0 - 1e-12 ? 3.92 : 0.73;
        CHECK(A_fmi3SetFloat64(a, &vta, 1, &T, 1));
        CHECK(B_fmi3SetFloat64(b, &vtb, 1, &T, 1));
        CHECK(A_fmi3DoStep(a, t, dt, fmi3True, &ev, &term, &early, &last));
        CHECK(B_fmi3DoStep(b, t, dt, fmi3True, &ev, &term, &early, &last));
        t = (k + 1) * dt;
        CHECK(A_fmi3GetFloat64(a, &voa, 1, &ya, 1));
        CHECK(B_fmi3GetFloat64(b, &vob, 1, &yb, 1));
        printf("%.3f %.17g %.17g\n", t, ya, yb);
    }
    A_fmi3Terminate(a);
    B_fmi3Terminate(b);
    A_fmi3FreeInstance(a);
    B_fmi3FreeInstance(b);
    return 0;
}
