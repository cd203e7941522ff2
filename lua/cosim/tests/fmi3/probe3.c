/* A small FMI 3.0 Co-Simulation FMU of our own, for what the importer and the engine
 * must do with FMI 3.0 that our Rust FMUs never ask of them:
 *   y      Float64 output, the integral of the input u (y(0) = y0);
 *   mode   Enumeration output (an Int64 in FMI 3.0): the number of steps taken, mod 3;
 *   blob   Binary output and `samples` a Float32 array of 3: types the engine refuses;
 *   stop_at  Float64 parameter: the first step that reaches it sets terminateSimulation,
 *            with lastSuccessfulTime at its end.
 * It exports only the functions it implements (FMI 3.0 asks for all 75): the importer
 * lists the missing ones and runs it while none of them is called. Compiled with
 * -DALL_EXPORTS it exports all 75, those it does not implement refusing every call.
 * It keeps the Co-Simulation state machine (FMI 3.0 §2.3, §4.2) and refuses illegal
 * arguments, unless the environment variable FAULTY_FMU names faults (comma-separated):
 *   accepts_illegal_calls   no state is checked;
 *   accepts_wrong_token     any instantiationToken is taken;
 *   ignores_n_values        nValues is not compared with the value references;
 *   accepts_unknown_references  a get of an unknown value reference returns 0.0 and OK;
 *   accepts_bad_steps       fmi3DoStep takes any step size and communication point.
 * The types are declared here as fmi3PlatformTypes.h and fmi3FunctionTypes.h define them,
 * so the test needs no headers. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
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

enum { INSTANTIATED = 1, INITIALIZATION_MODE = 2, STEP_MODE = 4, TERMINATED = 8 };

typedef struct {
    double time, y, u, stop_at, y0;
    int64_t steps;
    int state;
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
} Probe;

static const char *TOKEN = "{probe3-0000-0000-0000-000000000003}";

static int fault(const char *name) {
    const char *f = getenv("FAULTY_FMU");
    size_t n = strlen(name);
    while (f != NULL && *f) {
        const char *end = strchr(f, ',');
        size_t len = end ? (size_t)(end - f) : strlen(f);
        if (len == n && strncmp(f, name, n) == 0) return 1;
        f = end ? end + 1 : NULL;
    }
    return 0;
}

static fmi3Status refuse(Probe *p, const char *message) {
    if (p->log) {
        p->log(p->environment, 3, "logStatusError", message);
    }
    return 3;
}

/* Whether the instance is in one of `states`; if not, the call is refused (logged). */
static int allowed(Probe *p, int states, const char *function) {
    if (fault("accepts_illegal_calls") || (p->state & states)) return 1;
    refuse(p, function);
    return 0;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
                                         fmi3Boolean visible, fmi3Boolean logging, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed, const fmi3ValueReference required[],
                                         size_t nRequired, fmi3InstanceEnvironment environment,
                                         fmi3LogMessageCallback log, void *intermediateUpdate) {
    (void)name, (void)resources, (void)visible, (void)logging, (void)earlyReturnAllowed, (void)required,
        (void)nRequired, (void)intermediateUpdate;
    if (token == NULL || (strcmp(token, TOKEN) != 0 && !fault("accepts_wrong_token")) || eventModeUsed) {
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
    p->state = INSTANTIATED;
    p->environment = environment;
    p->log = log;
    return p;
}

void fmi3FreeInstance(fmi3Instance instance) { free(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    Probe *p = instance;
    if (!allowed(p, INSTANTIATED, "fmi3EnterInitializationMode")) return 3;
    p->time = startTime;
    p->y = p->y0;
    p->state = INITIALIZATION_MODE;
    return 0;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Probe *p = instance;
    if (!allowed(p, INITIALIZATION_MODE, "fmi3ExitInitializationMode")) return 3;
    p->state = STEP_MODE;
    return 0;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    Probe *p = instance;
    if (!allowed(p, STEP_MODE, "fmi3Terminate")) return 3;
    p->state = TERMINATED;
    return 0;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    Probe *p = instance;
    fmi3InstanceEnvironment environment = p->environment;
    fmi3LogMessageCallback log = p->log;
    memset(p, 0, sizeof *p);
    p->stop_at = 1e300;
    p->state = INSTANTIATED;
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
    if (nValues != nvr && !fault("ignores_n_values")) return refuse(p, "nValues differs from nValueReferences");
    for (size_t i = 0; i < nvr; i++) {
        double *x = float64(p, vr[i], false);
        if (x == NULL && fault("accepts_unknown_references")) {
            values[i] = 0.0;
            continue;
        }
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
        if (isnan(values[i])) return refuse(p, "NaN");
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
    if (!allowed(p, STEP_MODE, "fmi3DoStep")) return 3;
    double scale = fabs(t) > 1.0 ? fabs(t) : 1.0;
    if (!fault("accepts_bad_steps") && (h <= 0 || fabs(t - p->time) > 1e-9 * scale)) {
        return refuse(p, "a step size <= 0, or a communication point the FMU is not at");
    }
    p->y += p->u * h;
    p->time = t + h;
    p->steps += 1;
    *eventHandlingNeeded = false;
    *earlyReturn = false;
    *terminateSimulation = p->time >= p->stop_at;
    *lastSuccessfulTime = p->time;
    return 0;
}

#ifdef ALL_EXPORTS
const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    (void)loggingOn;
    for (size_t i = 0; i < nCategories; i++) {
        if (strcmp(categories[i], "logStatusError") != 0) return refuse(instance, "an undeclared log category");
    }
    return 0;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources,
                                          fmi3Boolean visible, fmi3Boolean logging,
                                          fmi3InstanceEnvironment environment, fmi3LogMessageCallback log) {
    (void)name, (void)token, (void)resources, (void)visible, (void)logging;
    if (log) log(environment, 3, "logStatusError", "Model Exchange is not offered");
    return NULL;
}

/* The mode changes a Co-Simulation FMU without Event Mode never allows. */
#define NEVER(name)                                                                                                   \
    fmi3Status name(fmi3Instance instance) { return allowed(instance, 0, #name) ? 0 : 3; }
NEVER(fmi3EnterEventMode)
NEVER(fmi3EnterStepMode)
NEVER(fmi3EnterContinuousTimeMode)

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const int32_t orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues;
    return allowed(instance, 0, "fmi3GetOutputDerivatives") ? 0 : 3;
}

/* The rest: exported, as FMI 3.0 requires, and never called by the tests' masters. */
#define REFUSED(name)                                                                                                 \
    fmi3Status name(void) { return 3; }
REFUSED(fmi3InstantiateScheduledExecution)
REFUSED(fmi3GetFloat32)
REFUSED(fmi3GetInt8)
REFUSED(fmi3GetUInt8)
REFUSED(fmi3GetInt16)
REFUSED(fmi3GetUInt16)
REFUSED(fmi3GetInt32)
REFUSED(fmi3GetUInt32)
REFUSED(fmi3GetUInt64)
REFUSED(fmi3GetBoolean)
REFUSED(fmi3GetString)
REFUSED(fmi3GetBinary)
REFUSED(fmi3GetClock)
REFUSED(fmi3SetFloat32)
REFUSED(fmi3SetInt8)
REFUSED(fmi3SetUInt8)
REFUSED(fmi3SetInt16)
REFUSED(fmi3SetUInt16)
REFUSED(fmi3SetInt32)
REFUSED(fmi3SetUInt32)
REFUSED(fmi3SetInt64)
REFUSED(fmi3SetUInt64)
REFUSED(fmi3SetBoolean)
REFUSED(fmi3SetString)
REFUSED(fmi3SetBinary)
REFUSED(fmi3SetClock)
REFUSED(fmi3GetNumberOfVariableDependencies)
REFUSED(fmi3GetVariableDependencies)
REFUSED(fmi3GetFMUState)
REFUSED(fmi3SetFMUState)
REFUSED(fmi3FreeFMUState)
REFUSED(fmi3SerializedFMUStateSize)
REFUSED(fmi3SerializeFMUState)
REFUSED(fmi3DeserializeFMUState)
REFUSED(fmi3GetDirectionalDerivative)
REFUSED(fmi3GetAdjointDerivative)
REFUSED(fmi3EnterConfigurationMode)
REFUSED(fmi3ExitConfigurationMode)
REFUSED(fmi3GetIntervalDecimal)
REFUSED(fmi3GetIntervalFraction)
REFUSED(fmi3GetShiftDecimal)
REFUSED(fmi3GetShiftFraction)
REFUSED(fmi3SetIntervalDecimal)
REFUSED(fmi3SetIntervalFraction)
REFUSED(fmi3SetShiftDecimal)
REFUSED(fmi3SetShiftFraction)
REFUSED(fmi3EvaluateDiscreteStates)
REFUSED(fmi3UpdateDiscreteStates)
REFUSED(fmi3CompletedIntegratorStep)
REFUSED(fmi3SetTime)
REFUSED(fmi3SetContinuousStates)
REFUSED(fmi3GetContinuousStateDerivatives)
REFUSED(fmi3GetEventIndicators)
REFUSED(fmi3GetContinuousStates)
REFUSED(fmi3GetNominalsOfContinuousStates)
REFUSED(fmi3GetNumberOfEventIndicators)
REFUSED(fmi3GetNumberOfContinuousStates)
REFUSED(fmi3ActivateModelPartition)
#endif
