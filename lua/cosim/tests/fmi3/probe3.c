/* A small FMI 3.0 Co-Simulation FMU of our own, for what the importer, the engine and
 * `cosim check` must do with FMI 3.0 that our Rust FMUs never ask of them:
 *   y        Float64 output, the integral of the input u (y(0) = y0);
 *   mode     Enumeration output (an Int64 in FMI 3.0): the number of steps taken, mod 3;
 *   stop_at  Float64 parameter: the first step that reaches it sets terminateSimulation,
 *            with lastSuccessfulTime at its end;
 *   u_<T>, y_<T>  for each numeric type and Boolean, an input and an output array of n
 *            (the structural parameter, 3): y = u + 1 (Boolean: not u), after each step;
 *   samples  Float32 output array: (1, 2, 3) times the time;
 *   m        Float64 output matrix [2, n]: m[i, j] = 10 i + j + time (1-based);
 *   blob_in, blob  Binary input and output: blob is blob_in reversed, after each step;
 *   big      UInt64 local 2^60 + 1, a value no 64-bit float holds;
 *   event_at Float64 parameter: with eventModeUsed the step that reaches it asks for
 *            Event Mode (with earlyReturnAllowed it returns early there), and the event
 *            resets y to y0 and counts itself in the Int32 output `events`.
 * Built plainly it exports only the ten functions its first tests call (FMI 3.0 asks for
 * all 75): the importer lists the missing ones and runs it while none of them is called.
 * Compiled with -DALL_EXPORTS it exports all 75: the getters and setters of every type,
 * fmi3GetVersion, fmi3SetDebugLogging, and refusals of the rest.
 * It keeps the Co-Simulation state machine (FMI 3.0 §2.3, §4.2) and refuses illegal
 * arguments, unless the environment variable FAULTY_FMU names faults (comma-separated):
 *   accepts_illegal_calls   no state is checked;
 *   accepts_wrong_token     any instantiationToken is taken;
 *   ignores_n_values        nValues is not compared with the variables' elements;
 *   accepts_unknown_references  a get of an unknown value reference returns 0 and OK;
 *   accepts_bad_steps       fmi3DoStep takes any step size and communication point.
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
typedef const uint8_t *fmi3Binary;
typedef int fmi3Status; /* fmi3OK 0, fmi3Warning 1, fmi3Discard 2, fmi3Error 3 */
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

enum {
    VR_TIME = 0, VR_Y = 1, VR_U = 2, VR_MODE = 3, VR_BLOB = 4, VR_SAMPLES = 5, VR_STOP_AT = 6, VR_Y0 = 7,
    VR_N = 8, VR_M = 9, VR_BLOB_IN = 10, VR_BIG = 11, VR_EVENT_AT = 12, VR_EVENTS = 13, VR_INPUTS = 100,
    VR_OUTPUTS = 200
};
enum { N = 3, BLOB_MAX = 64 };

/* Every type with arrays: name, C type, its index (u_<T> is VR_INPUTS + index). */
#define TYPES(X)                                                                                                      \
    X(Float32, float, 0)                                                                                              \
    X(Float64, double, 1)                                                                                             \
    X(Int8, int8_t, 2)                                                                                                \
    X(UInt8, uint8_t, 3)                                                                                              \
    X(Int16, int16_t, 4)                                                                                              \
    X(UInt16, uint16_t, 5)                                                                                            \
    X(Int32, int32_t, 6)                                                                                              \
    X(UInt32, uint32_t, 7)                                                                                            \
    X(Int64, int64_t, 8)                                                                                              \
    X(UInt64, uint64_t, 9)                                                                                            \
    X(Boolean, bool, 10)

enum { INSTANTIATED = 1, INITIALIZATION_MODE = 2, STEP_MODE = 4, TERMINATED = 8, EVENT_MODE = 16 };

#define ARRAYS(T, C, K) C u_##T[N], y_##T[N];
typedef struct {
    double time, y, u, stop_at, y0, event_at, m[2 * N];
    bool event_mode_used, early_return_allowed, event_pending;
    int32_t events;
    float samples[N];
    int64_t mode, steps;
    uint64_t n, big;
    TYPES(ARRAYS)
    uint8_t blob_in[BLOB_MAX], blob[BLOB_MAX];
    size_t blob_in_size, blob_size;
    int state;
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
} Probe;

static const char *TOKEN = "{probe3-0000-0000-0000-000000000003}";

#include "../common/fault.h"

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

/* The start values, at instantiation and after fmi3Reset. */
#define STARTS(T, C, K)                                                                                               \
    for (int i = 0; i < N; i++) p->u_##T[i] = (C)(K == 10 ? i % 2 == 0 : i + 1);
static void start(Probe *p) {
    fmi3InstanceEnvironment environment = p->environment;
    fmi3LogMessageCallback log = p->log;
    bool event_mode_used = p->event_mode_used, early_return_allowed = p->early_return_allowed;
    memset(p, 0, sizeof *p);
    p->environment = environment;
    p->log = log;
    p->event_mode_used = event_mode_used, p->early_return_allowed = early_return_allowed;
    p->stop_at = 1e300;
    p->event_at = 1e300;
    p->n = N;
    p->big = (UINT64_C(1) << 60) + 1;
    TYPES(STARTS)
    p->blob_in[0] = 1, p->blob_in[1] = 2, p->blob_in_size = 2;
    p->state = INSTANTIATED;
}

/* The outputs from the inputs and the time. */
#define OUTPUTS(T, C, K)                                                                                              \
    for (int i = 0; i < N; i++) p->y_##T[i] = (C)(K == 10 ? !p->u_##T[i] : p->u_##T[i] + 1);
static void compute(Probe *p) {
    TYPES(OUTPUTS)
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < N; j++) p->m[i * N + j] = 10 * (i + 1) + (j + 1) + p->time;
    for (int i = 0; i < N; i++) p->samples[i] = (float)((i + 1) * p->time);
    p->mode = p->steps % 3;
    for (size_t i = 0; i < p->blob_in_size; i++) p->blob[i] = p->blob_in[p->blob_in_size - 1 - i];
    p->blob_size = p->blob_in_size;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String resources,
                                         fmi3Boolean visible, fmi3Boolean logging, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed, const fmi3ValueReference required[],
                                         size_t nRequired, fmi3InstanceEnvironment environment,
                                         fmi3LogMessageCallback log, void *intermediateUpdate) {
    (void)name, (void)resources, (void)visible, (void)logging, (void)earlyReturnAllowed, (void)required,
        (void)nRequired, (void)intermediateUpdate;
    if (token == NULL || (strcmp(token, TOKEN) != 0 && !fault("accepts_wrong_token"))) {
        if (log) {
            log(environment, 3, "logStatusError", "wrong instantiationToken");
        }
        return NULL;
    }
    Probe *p = calloc(1, sizeof(Probe));
    if (p == NULL) {
        return NULL;
    }
    p->environment = environment;
    p->log = log;
    p->event_mode_used = eventModeUsed, p->early_return_allowed = earlyReturnAllowed;
    start(p);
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
    compute(p);
    p->state = p->event_mode_used ? EVENT_MODE : STEP_MODE;
    return 0;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    Probe *p = instance;
    if (!allowed(p, STEP_MODE | EVENT_MODE, "fmi3Terminate")) return 3;
    p->state = TERMINATED;
    return 0;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    start(instance);
    return 0;
}

/* The scalars and arrays of each type that are not u_<T>, y_<T>: the variable behind a
 * value reference and its number of values, or NULL (none, or not to be set). */
static double *other_Float64(Probe *p, fmi3ValueReference vr, size_t *n, bool set) {
    *n = 1;
    switch (vr) {
    case VR_TIME: return set ? NULL : &p->time;
    case VR_Y: return set ? NULL : &p->y;
    case VR_U: return &p->u;
    case VR_STOP_AT: return &p->stop_at;
    case VR_Y0: return &p->y0;
    case VR_EVENT_AT: return &p->event_at;
    case VR_M: *n = 2 * N; return set ? NULL : p->m;
    default: return NULL;
    }
}
static float *other_Float32(Probe *p, fmi3ValueReference vr, size_t *n, bool set) {
    *n = N;
    return vr == VR_SAMPLES && !set ? p->samples : NULL;
}
static int64_t *other_Int64(Probe *p, fmi3ValueReference vr, size_t *n, bool set) {
    *n = 1;
    return vr == VR_MODE && !set ? &p->mode : NULL;
}
static uint64_t *other_UInt64(Probe *p, fmi3ValueReference vr, size_t *n, bool set) {
    *n = 1;
    if (set) return NULL;
    return vr == VR_N ? &p->n : vr == VR_BIG ? &p->big : NULL;
}
#define NO_OTHERS(T, C)                                                                                               \
    static inline C *other_##T(Probe *p, fmi3ValueReference vr, size_t *n, bool set) {                                      \
        (void)p, (void)vr, (void)n, (void)set;                                                                        \
        return NULL;                                                                                                  \
    }
NO_OTHERS(Int8, int8_t)
NO_OTHERS(UInt8, uint8_t)
NO_OTHERS(Int16, int16_t)
NO_OTHERS(UInt16, uint16_t)
static inline int32_t *other_Int32(Probe *p, fmi3ValueReference vr, size_t *n, bool set) {
    *n = 1;
    return vr == VR_EVENTS && !set ? &p->events : NULL;
}
NO_OTHERS(UInt32, uint32_t)
NO_OTHERS(Boolean, bool)

#define SLOT(T, C, K)                                                                                                 \
    static inline C *slot_##T(Probe *p, fmi3ValueReference vr, size_t *n, bool set) {                                      \
        *n = N;                                                                                                       \
        if (vr == VR_INPUTS + K) return p->u_##T;                                                                     \
        if (vr == VR_OUTPUTS + K) return set ? NULL : p->y_##T;                                                       \
        return other_##T(p, vr, n, set);                                                                              \
    }
TYPES(SLOT)

/* fmi3Get<T> and fmi3Set<T>: each value reference's values in order, nValues their sum;
 * a set refuses NaN (x != x only for a NaN). */
#define GETTER(T, C)                                                                                                  \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, C values[],              \
                          size_t nValues) {                                                                           \
        Probe *p = instance;                                                                                          \
        size_t k = 0;                                                                                                 \
        for (size_t i = 0; i < nvr; i++) {                                                                            \
            size_t n;                                                                                                 \
            C *x = slot_##T(p, vr[i], &n, false);                                                                     \
            if (x == NULL && fault("accepts_unknown_references")) {                                                   \
                if (k < nValues) values[k++] = 0;                                                                     \
                continue;                                                                                             \
            }                                                                                                         \
            if (x == NULL) return refuse(p, "not a " #T " value reference");                                          \
            if (k + n > nValues) return refuse(p, "nValues is less than the variables' values");                     \
            memcpy(values + k, x, n * sizeof(C));                                                                     \
            k += n;                                                                                                   \
        }                                                                                                             \
        if (k != nValues && !fault("ignores_n_values")) return refuse(p, "nValues differs from the variables' values"); \
        return 0;                                                                                                     \
    }
#define SETTER(T, C)                                                                                                  \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const C values[],         \
                          size_t nValues) {                                                                           \
        Probe *p = instance;                                                                                          \
        size_t k = 0;                                                                                                 \
        for (size_t i = 0; i < nvr; i++) {                                                                            \
            size_t n;                                                                                                 \
            C *x = slot_##T(p, vr[i], &n, true);                                                                      \
            if (x == NULL) return refuse(p, "not a settable " #T " value reference");                                 \
            if (k + n > nValues) return refuse(p, "nValues is less than the variables' values");                     \
            for (size_t j = 0; j < n; j++)                                                                            \
                if (values[k + j] != values[k + j]) return refuse(p, "NaN");                                          \
            memcpy(x, values + k, n * sizeof(C));                                                                     \
            k += n;                                                                                                   \
        }                                                                                                             \
        if (k != nValues && !fault("ignores_n_values")) return refuse(p, "nValues differs from the variables' values"); \
        return 0;                                                                                                     \
    }

GETTER(Float64, double)
SETTER(Float64, double)
GETTER(Int64, int64_t)

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSetFMUStatePrior,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePrior;
    Probe *p = instance;
    if (!allowed(p, STEP_MODE, "fmi3DoStep")) return 3;
    double off = t > p->time ? t - p->time : p->time - t, scale = t > 1.0 || t < -1.0 ? (t > 0 ? t : -t) : 1.0;
    if (!fault("accepts_bad_steps") && (h <= 0 || off > 1e-9 * scale)) {
        return refuse(p, "a step size <= 0, or a communication point the FMU is not at");
    }
    /* A step that reaches event_at ends there if it may return early. */
    bool event = p->event_mode_used && t < p->event_at && p->event_at <= t + h;
    bool early = event && p->early_return_allowed && p->event_at < t + h;
    double reached = early ? p->event_at : t + h;
    p->y += p->u * (reached - t);
    p->time = reached;
    p->steps += 1;
    p->event_pending = event;
    compute(p);
    *eventHandlingNeeded = event;
    *earlyReturn = early;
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

GETTER(Float32, float)
SETTER(Float32, float)
GETTER(Int8, int8_t)
SETTER(Int8, int8_t)
GETTER(UInt8, uint8_t)
SETTER(UInt8, uint8_t)
GETTER(Int16, int16_t)
SETTER(Int16, int16_t)
GETTER(UInt16, uint16_t)
SETTER(UInt16, uint16_t)
GETTER(Int32, int32_t)
SETTER(Int32, int32_t)
GETTER(UInt32, uint32_t)
SETTER(UInt32, uint32_t)
SETTER(Int64, int64_t)
GETTER(UInt64, uint64_t)
SETTER(UInt64, uint64_t)
GETTER(Boolean, bool)
SETTER(Boolean, bool)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t sizes[],
                         fmi3Binary values[], size_t nValues) {
    Probe *p = instance;
    if (nValues != nvr) return refuse(p, "nValues differs from the variables' values");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == VR_BLOB) sizes[i] = p->blob_size, values[i] = p->blob;
        else if (vr[i] == VR_BLOB_IN) sizes[i] = p->blob_in_size, values[i] = p->blob_in;
        else return refuse(p, "not a Binary value reference");
    }
    return 0;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t sizes[],
                         const fmi3Binary values[], size_t nValues) {
    Probe *p = instance;
    if (nValues != nvr) return refuse(p, "nValues differs from the variables' values");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_BLOB_IN) return refuse(p, "not a settable Binary value reference");
        if (sizes[i] > BLOB_MAX) return refuse(p, "a Binary value longer than 64 bytes");
        memcpy(p->blob_in, values[i], sizes[i]);
        p->blob_in_size = sizes[i];
    }
    return 0;
}

/* Event Mode, when the instance was made with eventModeUsed. */
fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    Probe *p = instance;
    if (!allowed(p, p->event_mode_used ? STEP_MODE : 0, "fmi3EnterEventMode")) return 3;
    p->state = EVENT_MODE;
    return 0;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsChanged,
                                    fmi3Boolean *valuesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    Probe *p = instance;
    if (!allowed(p, EVENT_MODE, "fmi3UpdateDiscreteStates")) return 3;
    if (p->event_pending) {
        p->y = p->y0;
        p->events += 1;
        p->event_pending = false;
    }
    *discreteStatesNeedUpdate = false, *terminateSimulation = false, *nominalsChanged = false;
    *valuesChanged = false, *nextEventTimeDefined = false, *nextEventTime = 0;
    return 0;
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    Probe *p = instance;
    if (!allowed(p, EVENT_MODE, "fmi3EnterStepMode")) return 3;
    p->state = STEP_MODE;
    return 0;
}

/* Model Exchange's, which a Co-Simulation FMU never allows. */
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    return allowed(instance, 0, "fmi3EnterContinuousTimeMode") ? 0 : 3;
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const int32_t orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues;
    return allowed(instance, 0, "fmi3GetOutputDerivatives") ? 0 : 3;
}

/* The rest: exported, as FMI 3.0 requires, and never called by the tests' masters. */
#define REFUSED(name)                                                                                                 \
    fmi3Status name(void) { return 3; }
REFUSED(fmi3InstantiateScheduledExecution)
REFUSED(fmi3GetString)
REFUSED(fmi3GetClock)
REFUSED(fmi3SetString)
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
