/* A minimal FMI 3.0 Co-Simulation master for the step-climbing cart, built twice by the tests: with
 * mingw-w64 (run under wine, loading the FMU's Windows DLL) and with gcc (loading the Linux .so).
 * The 16 mm climb of the paper: at rest under 0.73 N m until 3 s (one step), then 3.92 N m held
 * over 1 ms communication steps until the wheel is on top (th <= pi/2) or 5 s.
 *
 *   climb_driver BINARY TOKEN VR_T VR_TH VR_CONTACT
 *
 * Prints "liftoff T", "top T" (the ends of the steps in which they happen) and one line per step
 * "t th" with 17 significant digits. */
#include <stdio.h>
#include <stdlib.h>

#include "fmi3FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
static void *open_lib(const char *path) { return (void *)LoadLibraryA(path); }
static void *sym(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
#else
#include <dlfcn.h>
static void *open_lib(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *sym(void *lib, const char *name) { return dlsym(lib, name); }
#endif

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", (int)status, category, message);
}

#define LOAD(T, NAME) T NAME = (T)sym(lib, #NAME); if (!NAME) { fprintf(stderr, "missing %s\n", #NAME); return 2; }
#define CHECK(CALL) do { if ((CALL) != fmi3OK) { fprintf(stderr, "failed: %s\n", #CALL); return 3; } } while (0)

int main(int argc, char **argv) {
    void *lib;
    fmi3Instance inst;
    fmi3ValueReference vr_T, vr_th, vr_contact;
    fmi3Float64 T, th, t = 0.0, dt = 1e-3;
    fmi3Boolean contact, ev, term, early;
    fmi3Float64 last;
    int k, lifted = 0;
    if (argc != 6) { fprintf(stderr, "usage: %s BINARY TOKEN VR_T VR_TH VR_CONTACT\n", argv[0]); return 1; }
    vr_T = (fmi3ValueReference)atoi(argv[3]);
    vr_th = (fmi3ValueReference)atoi(argv[4]);
    vr_contact = (fmi3ValueReference)atoi(argv[5]);
    lib = open_lib(argv[1]);
    if (!lib) { fprintf(stderr, "cannot load %s\n", argv[1]); return 2; }
    {
        LOAD(fmi3InstantiateCoSimulationTYPE *, fmi3InstantiateCoSimulation)
        LOAD(fmi3EnterInitializationModeTYPE *, fmi3EnterInitializationMode)
        LOAD(fmi3ExitInitializationModeTYPE *, fmi3ExitInitializationMode)
        LOAD(fmi3SetFloat64TYPE *, fmi3SetFloat64)
        LOAD(fmi3GetFloat64TYPE *, fmi3GetFloat64)
        LOAD(fmi3GetBooleanTYPE *, fmi3GetBoolean)
        LOAD(fmi3DoStepTYPE *, fmi3DoStep)
        LOAD(fmi3TerminateTYPE *, fmi3Terminate)
        LOAD(fmi3FreeInstanceTYPE *, fmi3FreeInstance)
        inst = fmi3InstantiateCoSimulation("cart", argv[2], NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0,
                                           NULL, logger, NULL);
        if (!inst) { fprintf(stderr, "instantiation failed\n"); return 3; }
        CHECK(fmi3EnterInitializationMode(inst, fmi3True, 1e-8, 0.0, fmi3False, 0.0));
        T = 0.73;
        CHECK(fmi3SetFloat64(inst, &vr_T, 1, &T, 1));
        CHECK(fmi3ExitInitializationMode(inst));
        CHECK(fmi3DoStep(inst, 0.0, 3.0, fmi3True, &ev, &term, &early, &last));
        t = 3.0;
        T = 3.92;
        for (k = 0; k < 2000; k++) {
            CHECK(fmi3SetFloat64(inst, &vr_T, 1, &T, 1));
            CHECK(fmi3DoStep(inst, t, dt, fmi3True, &ev, &term, &early, &last));
            t = 3.0 + (k + 1) * dt;
            CHECK(fmi3GetFloat64(inst, &vr_th, 1, &th, 1));
            CHECK(fmi3GetBoolean(inst, &vr_contact, 1, &contact, 1));
            printf("%.17g %.17g\n", t, th);
            if (!contact && !lifted) { printf("liftoff %.6f\n", t); lifted = 1; }
            if (th <= 1.5707963267948966) { printf("top %.6f\n", t); break; }
        }
        CHECK(fmi3Terminate(inst));
        fmi3FreeInstance(inst);
    }
    return 0;
}
