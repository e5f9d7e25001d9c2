/* API misuse of both FMI layers: every call below must return an error status with a log message
 * (or, for instantiation, NULL with a message), and nothing may crash or touch invalid memory.
 * Built and run by tests/test_fmu.py with AddressSanitizer/UBSan, and under valgrind if present.
 * Exit status: the number of failed expectations. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi3Functions.h"
#include "variables.h"

static int n_messages, failures;
static char last[1024];

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    n_messages++;
    snprintf(last, sizeof last, "%s", message);
}

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                    fmi2String message, ...) {
    va_list ap;
    va_start(ap, message);
    vsnprintf(last, sizeof last, message, ap);
    va_end(ap);
    n_messages++;
}

static unsigned vr_of(const char *name) {
    unsigned i;
    for (i = 0; i < MODEL_NVARS; i++)
        if (strcmp(MODEL_VARS[i].name, name) == 0) return i;
    fprintf(stderr, "no variable %s\n", name);
    exit(100);
}

#define EXPECT(status_ok, call, want_error)                                                        \
    do {                                                                                           \
        int before_ = n_messages;                                                                  \
        int s_ = (int)(call);                                                                      \
        int bad_ = (want_error) ? (s_ < 3 || n_messages == before_) : (s_ != (status_ok));         \
        printf("%s %-75s -> status %d%s%s\n", bad_ ? "FAIL" : "ok  ", #call, s_,                   \
               n_messages > before_ ? ": " : "", n_messages > before_ ? last : "");                \
        failures += bad_;                                                                          \
    } while (0)
#define ERR3(call) EXPECT(fmi3OK, call, 1)
#define OK3(call) EXPECT(fmi3OK, call, 0)
#define ERR2(call) EXPECT(fmi2OK, call, 1)
#define OK2(call) EXPECT(fmi2OK, call, 0)

static void fmi3_cases(void) {
    fmi3ValueReference vr_T = vr_of("T"), vr_m = vr_of("m"), vr_kd = vr_of("k_d"), vr_th = vr_of("th"),
                       vr_h = vr_of("h"), bad = 999999, vr_th_out[1];
    fmi3Float64 v[4] = {0}, nan_value = NAN, x[4], m = 30.0, kd = 150.0, big_h = 0.5;
    fmi3Int32 iv[1];
    fmi3FMUState state = NULL;
    fmi3Instance cs, me, wrong;
    vr_th_out[0] = vr_th;

    wrong = fmi3InstantiateCoSimulation("wrong", "{not the token}", NULL, fmi3False, fmi3False, fmi3False,
                                        fmi3False, NULL, 0, NULL, logger3, NULL);
    printf("%s instantiation with a wrong token returns NULL: %s\n", wrong ? "FAIL" : "ok  ", last);
    failures += wrong != NULL;

    cs = fmi3InstantiateCoSimulation("cs", MODEL_TOKEN3, NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0,
                                     NULL, logger3, NULL);
    if (!cs) { printf("FAIL could not instantiate\n"); failures++; return; }
    ERR3(fmi3DoStep(cs, 0.0, 1e-3, fmi3True, NULL, NULL, NULL, NULL));             /* before initialisation */
    ERR3(fmi3GetFloat64(cs, &bad, 1, v, 1));                                        /* unknown value reference */
    ERR3(fmi3SetFloat64(cs, &vr_T, 1, &nan_value, 1));                              /* NaN input */
    ERR3(fmi3SetFloat64(cs, &vr_th, 1, v, 1));                                      /* a state is not settable */
    ERR3(fmi3GetFloat64(cs, NULL, 1, v, 1));                                        /* NULL array */
    ERR3(fmi3GetFloat64(cs, vr_th_out, 1, v, 2));                                   /* wrong number of values */
    ERR3(fmi3GetInt32(cs, &vr_T, 1, iv, 1));                                        /* no Int32 variables */
    ERR3(fmi3GetFMUState(cs, NULL));                                                /* NULL state pointer */
    ERR3(fmi3GetContinuousStates(cs, x, 4));                                        /* ME function in CS */
    ERR3(fmi3ExitInitializationMode(cs));                                           /* not in init mode */
    OK3(fmi3EnterInitializationMode(cs, fmi3True, 1e-8, 0.0, fmi3False, 0.0));
    ERR3(fmi3EnterInitializationMode(cs, fmi3True, 1e-8, 0.0, fmi3False, 0.0));     /* twice */
    OK3(fmi3ExitInitializationMode(cs));
    ERR3(fmi3SetFloat64(cs, &vr_m, 1, &m, 1));                                      /* fixed parameter after init */
    OK3(fmi3SetFloat64(cs, &vr_kd, 1, &kd, 1));                                     /* tunable: allowed */
    ERR3(fmi3DoStep(cs, 0.0, 0.0, fmi3True, NULL, NULL, NULL, NULL));               /* zero step */
    ERR3(fmi3DoStep(cs, 0.0, -1e-3, fmi3True, NULL, NULL, NULL, NULL));             /* negative step */
    ERR3(fmi3DoStep(cs, 0.0, NAN, fmi3True, NULL, NULL, NULL, NULL));               /* NaN step */
    ERR3(fmi3DoStep(cs, 5.0, 1e-3, fmi3True, NULL, NULL, NULL, NULL));              /* wrong current time */
    OK3(fmi3DoStep(cs, 0.0, 1e-3, fmi3True, NULL, NULL, NULL, NULL));
    OK3(fmi3GetFloat64(cs, vr_th_out, 1, v, 1));
    {
        unsigned char junk[16] = {0};
        fmi3FMUState other = NULL;
        size_t size = 0;
        fmi3ValueReference known = vr_m;
        fmi3Float64 seed = 1.0, sens = 0.0;
        OK3(fmi3GetFMUState(cs, &state));
        OK3(fmi3SerializedFMUStateSize(cs, state, &size));
        ERR3(fmi3SerializeFMUState(cs, state, junk, sizeof junk));                 /* buffer of the wrong size */
        ERR3(fmi3DeserializeFMUState(cs, junk, sizeof junk, &other));              /* not a serialized state */
        ERR3(fmi3GetDirectionalDerivative(cs, vr_th_out, 1, &known, 1, &seed, 1, &sens, 1)); /* a parameter */
        ERR3(fmi3GetDirectionalDerivative(cs, vr_th_out, 1, &vr_T, 1, &seed, 2, &sens, 1));  /* seed size */
        OK3(fmi3GetDirectionalDerivative(cs, vr_th_out, 1, &vr_T, 1, &seed, 1, &sens, 1));
        OK3(fmi3SetFMUState(cs, state));
        OK3(fmi3FreeFMUState(cs, &state));
    }
    OK3(fmi3Terminate(cs));
    ERR3(fmi3DoStep(cs, 1e-3, 1e-3, fmi3True, NULL, NULL, NULL, NULL));             /* after terminate */
    OK3(fmi3Reset(cs));
    OK3(fmi3SetFloat64(cs, &vr_h, 1, &big_h, 1));                                   /* h > r: caught at init */
    OK3(fmi3EnterInitializationMode(cs, fmi3False, 0.0, 0.0, fmi3False, 0.0));
    ERR3(fmi3ExitInitializationMode(cs));
    fmi3FreeInstance(cs);

    me = fmi3InstantiateModelExchange("me", MODEL_TOKEN3, NULL, fmi3False, fmi3False, NULL, logger3);
    if (!me) { printf("FAIL could not instantiate ME\n"); failures++; return; }
    ERR3(fmi3DoStep(me, 0.0, 1e-3, fmi3True, NULL, NULL, NULL, NULL));             /* CS function in ME */
    ERR3(fmi3SetContinuousStates(me, x, 4));                                        /* before init */
    OK3(fmi3EnterInitializationMode(me, fmi3False, 0.0, 0.0, fmi3False, 0.0));
    OK3(fmi3ExitInitializationMode(me));
    ERR3(fmi3SetContinuousStates(me, x, 4));                                        /* in event mode */
    OK3(fmi3EnterContinuousTimeMode(me));
    ERR3(fmi3GetContinuousStateDerivatives(me, v, 3));                              /* wrong size */
    OK3(fmi3GetContinuousStates(me, x, 4));
    x[0] = NAN;
    ERR3(fmi3SetContinuousStates(me, x, 4));                                        /* NaN state */
    ERR3(fmi3SetTime(me, INFINITY));                                                /* infinite time */
    ERR3(fmi3GetEventIndicators(me, v, 2));                                         /* wrong count */
    fmi3FreeInstance(me);

    {   /* a NULL instance has no logger to report to: the status alone must say it */
        fmi3Status s = fmi3DoStep(NULL, 0.0, 1e-3, fmi3True, NULL, NULL, NULL, NULL);
        printf("%s fmi3DoStep(NULL, ...) -> status %d\n", s == fmi3Error ? "ok  " : "FAIL", (int)s);
        failures += s != fmi3Error;
    }
}

static void fmi2_cases(void) {
    fmi2CallbackFunctions cb = {logger2, calloc, free, NULL, NULL};
    fmi2ValueReference vr_T = vr_of("T"), vr_m = vr_of("m"), time_vr = 0, bad = 424242;
    fmi2Real v[2], nan_value = NAN, m = 30.0;
    fmi2Component c, wrong;

    wrong = fmi2Instantiate("wrong", fmi2CoSimulation, "{not the guid}", NULL, &cb, fmi2False, fmi2False);
    printf("%s fmi2 instantiation with a wrong GUID returns NULL: %s\n", wrong ? "FAIL" : "ok  ", last);
    failures += wrong != NULL;
    c = fmi2Instantiate("cs2", fmi2CoSimulation, MODEL_GUID2, NULL, &cb, fmi2False, fmi2False);
    if (!c) { printf("FAIL could not instantiate FMI 2\n"); failures++; return; }
    ERR2(fmi2DoStep(c, 0.0, 1e-3, fmi2True));                                        /* before init */
    ERR2(fmi2GetReal(c, &time_vr, 1, v));                                           /* no time variable in FMI 2 */
    ERR2(fmi2GetReal(c, &bad, 1, v));                                               /* unknown value reference */
    ERR2(fmi2SetReal(c, &vr_T, 1, &nan_value));                                     /* NaN input */
    OK2(fmi2SetupExperiment(c, fmi2True, 1e-8, 0.0, fmi2False, 0.0));
    OK2(fmi2EnterInitializationMode(c));
    OK2(fmi2ExitInitializationMode(c));
    ERR2(fmi2SetReal(c, &vr_m, 1, &m));                                             /* fixed after init */
    ERR2(fmi2DoStep(c, 0.0, -1e-3, fmi2True));                                       /* negative step */
    ERR2(fmi2DoStep(c, 0.0, 0.0, fmi2True));                                         /* zero step */
    OK2(fmi2DoStep(c, 0.0, 1e-3, fmi2True));
    ERR2(fmi2GetContinuousStates(c, v, 2));                                         /* ME function in CS */
    OK2(fmi2Terminate(c));
    fmi2FreeInstance(c);
}

int main(void) {
    fmi3_cases();
    fmi2_cases();
    printf("%d failed expectations\n", failures);
    return failures;
}
