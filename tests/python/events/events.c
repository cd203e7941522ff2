/* A small FMI 2.0 Model Exchange FMU with one kind of event each, chosen by the
 * environment variable EVENTS_FMU when it is instantiated, for the master's tests
 * against fmpy's Model Exchange loop. States x0, x1; output n counts events.
 *
 *   state_event  a bouncing ball: x0' = x1, x1' = -9.81; indicator x0; at its
 *                root the ball bounces (x1 = -0.7 x1), x0 = 0
 *   time_event   x0' = 1 + x1, x1' = -x1; at t = 0.25, 0.5, 0.75 (announced by
 *                nextEventTime) x0 = 0
 *   step_event   x0' = 1, x1' = -x1; fmi2CompletedIntegratorStep asks for an event
 *                once x0 >= 0.305 (between output points, so rounding cannot move it), where x0 = 0
 *   terminate    x0' = 1, x1' = -x1; a time event at t = 0.5 asks to terminate
 *   iteration    as time_event, but each event takes three rounds of
 *                fmi2NewDiscreteStates (n counts each round; x0 = 0 on the last)
 *   endless_iteration  a fault, for `cosim check`: fmi2NewDiscreteStates never
 *                converges (newDiscreteStatesNeeded always true)
 *   stateless    no continuous states (nx = 0): time events at t = 0.25, 0.5, 0.75
 *                count in n, and x0, x1 are plain outputs (t and 0)
 */
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status, fmi2Boolean;
enum { OK = 0, ERROR = 3 };
enum { STATE_EVENT, TIME_EVENT, STEP_EVENT, TERMINATE, ITERATION, ENDLESS_ITERATION, STATELESS };

typedef struct {
    fmi2Boolean newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined;
    double nextEventTime;
} fmi2EventInfo;

typedef struct {
    int kind;
    double time, x[2], n;
    int rounds; /* rounds of the event iteration so far */
} instance;

static int kind_from_environment(void) {
    const char *k = getenv("EVENTS_FMU");
    if (!k || !strcmp(k, "state_event")) return STATE_EVENT;
    if (!strcmp(k, "time_event")) return TIME_EVENT;
    if (!strcmp(k, "step_event")) return STEP_EVENT;
    if (!strcmp(k, "terminate")) return TERMINATE;
    if (!strcmp(k, "iteration")) return ITERATION;
    if (!strcmp(k, "endless_iteration")) return ENDLESS_ITERATION;
    if (!strcmp(k, "stateless")) return STATELESS;
    return -1;
}

static void derivatives(const instance *m, double *dx) {
    switch (m->kind) {
    case STATE_EVENT: dx[0] = m->x[1]; dx[1] = -9.81; break;
    case TIME_EVENT: case ITERATION: dx[0] = 1.0 + m->x[1]; dx[1] = -m->x[1]; break;
    default: dx[0] = 1.0; dx[1] = -m->x[1]; break;
    }
}

/* The next time event after t, or a negative number for none. */
static double next_time_event(const instance *m) {
    if (m->kind == TERMINATE) return m->time < 0.5 - 1e-12 ? 0.5 : -1.0;
    if (m->kind != TIME_EVENT && m->kind != ITERATION && m->kind != STATELESS) return -1.0;
    for (int k = 1; k <= 3; k++)
        if (m->time < 0.25 * k - 1e-12) return 0.25 * k;
    return -1.0;
}

static int at_time_event(const instance *m) {
    for (int k = 1; k <= 3; k++)
        if (m->time > 0.25 * k - 1e-12 && m->time < 0.25 * k + 1e-12) return 1;
    return 0;
}

fmi2Component fmi2Instantiate(const char *name, int type, const char *guid, const char *res, const void *cb,
                              fmi2Boolean visible, fmi2Boolean logging) {
    (void)name; (void)guid; (void)res; (void)cb; (void)visible; (void)logging;
    int kind = kind_from_environment();
    if (type != 0 || kind < 0) return NULL;
    instance *m = calloc(1, sizeof *m);
    m->kind = kind;
    if (kind == STATE_EVENT) m->x[0] = 1.0;
    else if (kind != STATELESS) m->x[1] = 1.0;
    return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const char *const *cat) {
    (void)c; (void)on; (void)n; (void)cat;
    return OK;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, double tol, double start, fmi2Boolean sd, double stop) {
    (void)td; (void)tol; (void)sd; (void)stop;
    ((instance *)c)->time = start;
    return OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2Reset(fmi2Component c) {
    instance *m = c;
    int kind = m->kind;
    memset(m, 0, sizeof *m);
    m->kind = kind;
    if (kind == STATE_EVENT) m->x[0] = 1.0;
    else if (kind != STATELESS) m->x[1] = 1.0;
    return OK;
}

/* Value references: 0 x0, 1 der(x0), 2 x1, 3 der(x1), 4 n. */
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, double *value) {
    instance *m = c;
    double dx[2];
    derivatives(m, dx);
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: value[i] = m->kind == STATELESS ? m->time : m->x[0]; break;
        case 1: value[i] = dx[0]; break;
        case 2: value[i] = m->x[1]; break;
        case 3: value[i] = dx[1]; break;
        case 4: value[i] = m->n; break;
        default: return ERROR;
        }
    }
    return OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, const double *value) {
    (void)c; (void)vr; (void)value;
    return n == 0 ? OK : ERROR;
}
#define NO_VALUES(name, type)                                                                    \
    fmi2Status name(fmi2Component c, const fmi2ValueReference *vr, size_t n, type value) {       \
        (void)c; (void)vr; (void)value;                                                          \
        return n == 0 ? OK : ERROR;                                                              \
    }
NO_VALUES(fmi2GetInteger, int *)
NO_VALUES(fmi2GetBoolean, int *)
NO_VALUES(fmi2GetString, const char **)
NO_VALUES(fmi2SetInteger, const int *)
NO_VALUES(fmi2SetBoolean, const int *)
NO_VALUES(fmi2SetString, const char *const *)

fmi2Status fmi2GetFMUstate(fmi2Component c, void **s) {
    if (!*s) *s = malloc(sizeof(instance));
    memcpy(*s, c, sizeof(instance));
    return OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, void *s) { memcpy(c, s, sizeof(instance)); return OK; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, void **s) { (void)c; free(*s); *s = NULL; return OK; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, void *s, size_t *size) { (void)c; (void)s; (void)size; return ERROR; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, void *s, char *b, size_t size) { (void)c; (void)s; (void)b; (void)size; return ERROR; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const char *b, size_t size, void **s) { (void)c; (void)b; (void)size; (void)s; return ERROR; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference *u, size_t nu,
                                        const fmi2ValueReference *k, size_t nk, const double *dk, double *du) {
    (void)c; (void)u; (void)nu; (void)k; (void)nk; (void)dk; (void)du;
    return ERROR;
}

fmi2Status fmi2EnterEventMode(fmi2Component c) { ((instance *)c)->rounds = 0; return OK; }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2SetTime(fmi2Component c, double t) { ((instance *)c)->time = t; return OK; }
static size_t state_count(const instance *m) { return m->kind == STATELESS ? 0 : 2; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const double *x, size_t nx) {
    if (nx != state_count(c)) return ERROR;
    memcpy(((instance *)c)->x, x, sizeof(double) * nx);
    return OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, double *x, size_t nx) {
    if (nx != state_count(c)) return ERROR;
    memcpy(x, ((instance *)c)->x, sizeof(double) * nx);
    return OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, double *dx, size_t nx) {
    if (nx != state_count(c)) return ERROR;
    if (nx) derivatives(c, dx);
    return OK;
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, double *x, size_t nx) {
    (void)c;
    for (size_t i = 0; i < nx; i++) x[i] = 1.0;
    return OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, double *z, size_t nz) {
    instance *m = c;
    if (nz != (m->kind == STATE_EVENT ? 1u : 0u)) return ERROR;
    if (nz) z[0] = m->x[0];
    return OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set, fmi2Boolean *enter, fmi2Boolean *terminate) {
    instance *m = c;
    (void)no_set;
    *enter = m->kind == STEP_EVENT && m->x[0] >= 0.305;
    *terminate = 0;
    return OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    instance *m = c;
    memset(info, 0, sizeof *info);
    switch (m->kind) {
    case STATE_EVENT:
        if (m->x[0] <= 0.0 && m->x[1] < 0.0) {
            m->x[0] = 0.0;
            m->x[1] = -0.7 * m->x[1];
            m->n += 1;
            info->valuesOfContinuousStatesChanged = 1;
        }
        break;
    case TIME_EVENT:
        if (at_time_event(m)) {
            m->x[0] = 0.0;
            m->n += 1;
            info->valuesOfContinuousStatesChanged = 1;
        }
        break;
    case STEP_EVENT:
        if (m->x[0] >= 0.305) {
            m->x[0] = 0.0;
            m->n += 1;
            info->valuesOfContinuousStatesChanged = 1;
        }
        break;
    case TERMINATE:
        info->terminateSimulation = m->time > 0.5 - 1e-12;
        break;
    case ENDLESS_ITERATION:
        info->newDiscreteStatesNeeded = 1;
        break;
    case STATELESS:
        if (at_time_event(m)) m->n += 1;
        break;
    case ITERATION:
        if (at_time_event(m)) {
            m->rounds += 1;
            m->n += 1;
            info->newDiscreteStatesNeeded = m->rounds < 3;
            if (m->rounds == 3) {
                m->x[0] = 0.0;
                info->valuesOfContinuousStatesChanged = 1;
            }
        }
        break;
    }
    double next = next_time_event(m);
    if (next >= 0.0 && !info->newDiscreteStatesNeeded) {
        info->nextEventTimeDefined = 1;
        info->nextEventTime = next;
    }
    return OK;
}
