/* A small FMI 3.0 Co-Simulation FMU of our own, for what the importer and the engine
 * must do with FMI 3.0 that our Rust FMUs never ask of them:
 *   y      Float64 output, the integral of the input u (y(0) = y0);
 *   mode   Enumeration output (an Int64 in FMI 3.0): the number of steps taken, mod 3;
 *   blob   Binary output and `samples` a Float32 array of 3: types the engine refuses;
 *   stop_at  Float64 parameter: the first step that reaches it sets terminateSimulation,
 *            with lastSuccessfulTime at its end.
 * It exports only the functions it implements (FMI 3.0 asks for all 75): the importer
 * lists the missing ones and runs it while none of them is called.
 * The types are declared here as fmi3PlatformTypes.h and fmi3FunctionTypes.h define them,
 * so the test needs no headers. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef bool fmi3Boolean;
typedef const char *fmi3String;
typedef int fmi3Status; /* fmi3OK 0, fmi3Warning 1, fmi3Discard 2, fmi3Error 3 */
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

enum { VR_TIME = 0, VR_Y = 1, VR_U = 2, VR_MODE = 3, VR_BLOB = 4, VR_SAMPLES = 5, VR_STOP_AT = 6, VR_Y0 = 7 };

typedef struct {
    double time, y, u, stop_at, y0;
    int64_t steps;
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
} Probe;

static const char *TOKEN = "{probe3-0000-0000-0000-000000000003}";

static fmi3Status refuse(Probe *p, const char *message) {
    if (p->log) {
        p->log(p->environment, 3, "logStatusError", message);
    }
    return 3;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
                                         fmi3Boolean visible, fmi3Boolean logging, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed, const fmi3ValueReference required[],
                                         size_t nRequired, fmi3InstanceEnvironment environment,
                                         fmi3LogMessageCallback log, void *intermediateUpdate) {
    (void)name, (void)resources, (void)visible, (void)logging, (void)earlyReturnAllowed, (void)required,
        (void)nRequired, (void)intermediateUpdate;
    if (token == NULL || strcmp(token, TOKEN) != 0 || eventModeUsed) {
        if (log) {
            log(environment, 3, "logStatusError", "wrong instantiationToken or eventModeUsed");
        }
        return NULL;
    }
    Probe *p = calloc(1, sizeof(Probe));
    if (p == NULL) {
        return NULL;
    }
    p->stop_at = 1e300;
    p->environment = environment;
    p->log = log;
    return p;
}

void fmi3FreeInstance(fmi3Instance instance) { free(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    Probe *p = instance;
    p->time = startTime;
    p->y = p->y0;
    return 0;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    (void)instance;
    return 0;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    (void)instance;
    return 0;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    Probe *p = instance;
    fmi3InstanceEnvironment environment = p->environment;
    fmi3LogMessageCallback log = p->log;
    memset(p, 0, sizeof *p);
    p->stop_at = 1e300;
    p->environment = environment;
    p->log = log;
    return 0;
}

/* The Float64 variable behind a value reference (NULL if none, or if it is not to be set). */
static double *float64(Probe *p, fmi3ValueReference vr, bool set) {
    switch (vr) {
    case VR_TIME: return set ? NULL : &p->time;
    case VR_Y: return set ? NULL : &p->y;
    case VR_U: return &p->u;
    case VR_STOP_AT: return &p->stop_at;
    case VR_Y0: return &p->y0;
    default: return NULL;
    }
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    Probe *p = instance;
    if (nValues != nvr) return refuse(p, "nValues differs from nValueReferences");
    for (size_t i = 0; i < nvr; i++) {
        double *x = float64(p, vr[i], false);
        if (x == NULL) return refuse(p, "not a Float64 value reference");
        values[i] = *x;
    }
    return 0;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    Probe *p = instance;
    if (nValues != nvr) return refuse(p, "nValues differs from nValueReferences");
    for (size_t i = 0; i < nvr; i++) {
        double *x = float64(p, vr[i], true);
        if (x == NULL) return refuse(p, "not a settable Float64 value reference");
        *x = values[i];
    }
    return 0;
}

fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, int64_t values[],
                        size_t nValues) {
    Probe *p = instance;
    if (nValues != nvr) return refuse(p, "nValues differs from nValueReferences");
    /* The one Int64 variable is the Enumeration `mode`. */
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_MODE) return refuse(p, "not an Int64 value reference");
        values[i] = p->steps % 3;
    }
    return 0;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSetFMUStatePrior,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePrior;
    Probe *p = instance;
    p->y += p->u * h;
    p->time = t + h;
    p->steps += 1;
    *eventHandlingNeeded = false;
    *earlyReturn = false;
    *terminateSimulation = p->time >= p->stop_at;
    *lastSuccessfulTime = p->time;
    return 0;
}
