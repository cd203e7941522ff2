/* A deliberately faulty FMI 2.0 Co-Simulation FMU for the checker's tests: a
 * first-order lag y' = u - y whose fault is chosen by the environment variable
 * FAULTY_FMU (none, crash_in_do_step, leak, broken_reset, global_state,
 * accepts_illegal_calls, accepts_wrong_guid, hang_in_do_step, foreign_environment:
 * logs each step with a componentEnvironment it was not given, as some exporters do;
 * asks_to_stop: from t = 0.05 doStep returns fmi2Discard with fmi2Terminated true
 * before taking the step; stops_after_step: the step from t = 0.05 is taken, then
 * refused the same way, fmi2LastSuccessfulTime its end (as the Reference FMU Stair
 * does); discards: a Discard without the terminate request;
 * output_moves_with_input: y reads y + u although y declares no dependency;
 * reports_tolerance: y is the tolerance fmi2SetupExperiment gave, or -1 for none;
 * refuses_reset: fmi2Reset returns fmi2Error; once_per_library: a second
 * initialization in the same loaded library fails, as a Hopsan FMU's does).
 * needs_resources: fmi2Instantiate refuses a NULL resource location;
 * terminated_after_refusal: a refused call moves the instance to Terminated, as the
 * Reference FMUs do; once_per_process: a second fmi2Instantiate in the process gets
 * NULL; slow_far_step: a doStep from another point than the instance's first takes a
 * second per simulated second of difference (as integrating up to it would);
 * crash_in_free_instance: fmi2FreeInstance crashes; forges_results: each doStep prints
 * stray bytes and forged checker lines to stdout and to fd 3; exit_in_constructor,
 * crash_in_constructor, hang_in_constructor: the library's constructor does so when
 * it is loaded; aborts_on_null_resources: fmi2Instantiate aborts on a NULL resource
 * location before it looks at anything else (as 20-sim, Hopsan and Overture FMUs do);
 * hangs_in_early_do_step: fmi2DoStep called in Instantiated never returns (as an
 * OpenModelica 1.12 FMU's does); accepts_early_get_real: fmi2GetReal in Instantiated
 * returns fmi2OK; slow_step: each doStep takes the seconds in FAULTY_SLOW_STEP
 * (0.06 s if unset); crashes_as_model_exchange: fmi2Instantiate with fmi2ModelExchange
 * crashes; resets_in_setup: fmi2SetupExperiment sets u back to its start, 0 (as a
 * 20-sim FMU resets its parameters there).
 * Several faults may be given, separated by commas.
 * Beside y and u, three discrete pass-throughs for descriptions that declare them:
 * Integer input 2 → output 3, Boolean input 4 → output 5, Integer (or Enumeration)
 * input 6 → output 7; each output reads its input at once. */
#include <signal.h>
#include <stdio.h>
#include <time.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
enum { OK = 0, ERROR = 3 };
#define GUID "{faulty-0000-0000-0000-000000000001}"

typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *allocate, *free_memory, *step_finished;
    void *env;
} callbacks;

typedef struct {
    double y, u, time;
    int state; /* 0 instantiated, 1 init, 2 step complete, 3 terminated */
    char *leak;
    const callbacks *cb;
    char name[64];
    double tolerance;
    int stopped;
    int held[3]; /* the discrete inputs, value references 2, 4, 6 */
} instance;

static instance shared; /* used by the global_state fault */

#include "../common/fault.h"

static int initialized_in_this_library; /* for once_per_library */

static instance *self(fmi2Component c) { return fault("global_state") ? &shared : (instance *)c; }

static int allowed(instance *s, int states) {
    int ok = fault("accepts_illegal_calls") || (states & (1 << s->state));
    if (!ok && fault("terminated_after_refusal")) s->state = 3;
    return ok;
}

static int instances_made; /* for once_per_process */

__attribute__((constructor)) static void on_load(void) {
    if (fault("exit_in_constructor")) exit(42);
    if (fault("crash_in_constructor")) *(volatile int *)0 = 0;
    if (fault("hang_in_constructor")) for (;;) pause();
}

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, int on, size_t n, const char *const cats[]) {
    (void)c; (void)on;
    for (size_t i = 0; i < n; i++)
        if (strcmp(cats[i], "logAll") != 0) return ERROR;
    return OK;
}

fmi2Component fmi2Instantiate(const char *name, int type, const char *guid, const char *res, const callbacks *cb,
                              int visible, int logging) {
    (void)visible; (void)logging;
    if (fault("aborts_on_null_resources") && res == NULL) abort();
    if (fault("crashes_as_model_exchange") && type == 0) *(volatile int *)0 = 0;
    if (type != 1) return NULL;
    if (fault("needs_resources") && res == NULL) {
        if (cb && cb->logger) cb->logger(cb->env, name, ERROR, "logAll", "Resource location must not be NULL");
        return NULL;
    }
    if (fault("once_per_process") && instances_made++) return NULL;
    if (!fault("accepts_wrong_guid") && (guid == NULL || strcmp(guid, GUID) != 0)) return NULL;
    instance *s = calloc(1, sizeof(instance));
    if (fault("global_state")) memset(&shared, 0, sizeof shared);
    s->cb = cb;
    strncpy(s->name, name ? name : "", sizeof s->name - 1);
    return s;
}

void fmi2FreeInstance(fmi2Component c) {
    instance *s = (instance *)c;
    if (s == NULL) return;
    if (fault("crash_in_free_instance")) *(volatile int *)0 = 0; /* a real fault, not a raise a handler may swallow */
    if (fault("leak")) return; /* never freed */
    free(s);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, int td, double tol, double start, int sd, double stop) {
    (void)sd; (void)stop;
    instance *s = self(c);
    if (!allowed(s, 1 << 0)) return ERROR;
    s->time = start;
    s->tolerance = td ? tol : -1;
    if (fault("resets_in_setup")) s->u = 0;
    return OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    instance *s = self(c);
    if (!allowed(s, 1 << 0)) return ERROR;
    s->state = 1;
    return OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    instance *s = self(c);
    if (!allowed(s, 1 << 1)) return ERROR;
    if (fault("once_per_library") && initialized_in_this_library++) {
        if (s->cb && s->cb->logger) s->cb->logger(s->cb->env, s->name, ERROR, "logAll", "property index 0 is already defined");
        return ERROR;
    }
    s->state = 2;
    if (fault("leak")) {
        s->leak = malloc(1 << 16);
        if (s->leak) memset(s->leak, 1, 1 << 16);
    }
    return OK;
}
fmi2Status fmi2Terminate(fmi2Component c) {
    instance *s = self(c);
    if (!allowed(s, 1 << 2)) return ERROR;
    s->state = 3;
    return OK;
}
fmi2Status fmi2Reset(fmi2Component c) {
    instance *s = self(c);
    if (fault("refuses_reset")) {
        if (s->cb && s->cb->logger) s->cb->logger(s->cb->env, s->name, ERROR, "logAll", "fmi2Reset called. This is not allowed");
        return ERROR;
    }
    s->state = 0;
    if (!fault("broken_reset")) s->y = 0; /* the broken reset keeps y */
    s->u = 0;
    s->time = 0;
    s->stopped = 0;
    memset(s->held, 0, sizeof s->held);
    return OK;
}
static fmi2Status get_set(fmi2Component c, const fmi2ValueReference vr[], size_t n, double v[], int set) {
    instance *s = self(c);
    int early_get = !set && s->state == 0 && fault("accepts_early_get_real");
    if (!early_get && !allowed(s, set ? 0x7 : 0xE)) return ERROR;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0) {
            if (set) return ERROR;
            v[i] = fault("reports_tolerance") ? s->tolerance : fault("output_moves_with_input") ? s->y + s->u : s->y;
        }
        else if (vr[i] == 1) {
            if (set && v[i] != v[i]) return ERROR; /* NaN */
            if (set) s->u = v[i]; else v[i] = s->u;
        }
        else return ERROR;
    }
    return OK;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double v[]) { return get_set(c, vr, n, v, 0); }
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double v[]) {
    return get_set(c, vr, n, (double *)v, 1);
}
/* The discrete pass-throughs: `booleans` chooses the pair of value references 4, 5. */
static fmi2Status get_set_discrete(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[], int set, int booleans) {
    instance *s = self(c);
    if (!allowed(s, set ? 0x7 : 0xE)) return ERROR;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] < 2 || vr[i] > 7 || (vr[i] == 4 || vr[i] == 5) != booleans) return ERROR;
        int *held = &s->held[(vr[i] - 2) / 2];
        int is_input = vr[i] % 2 == 0;
        if (set && !is_input) return ERROR;
        if (set) *held = booleans ? v[i] != 0 : v[i]; else v[i] = *held;
    }
    return OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) { return get_set_discrete(c, vr, n, v, 0, 0); }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, int v[]) { return get_set_discrete(c, vr, n, v, 0, 1); }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *v[]) { (void)c; (void)vr; (void)n; (void)v; return ERROR; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) { return get_set_discrete(c, vr, n, (int *)v, 1, 0); }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int v[]) { return get_set_discrete(c, vr, n, (int *)v, 1, 1); }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *const v[]) { (void)c; (void)vr; (void)n; (void)v; return ERROR; }
#ifndef WITHOUT_STATE_FUNCTIONS /* compiled without them: a binary missing 6 of the 34 */
fmi2Status fmi2GetFMUstate(fmi2Component c, void **s) { (void)c; (void)s; return ERROR; }
fmi2Status fmi2SetFMUstate(fmi2Component c, void *s) { (void)c; (void)s; return ERROR; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, void **s) { (void)c; (void)s; return ERROR; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, void *s, size_t *n) { (void)c; (void)s; (void)n; return ERROR; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, void *s, char b[], size_t n) { (void)c; (void)s; (void)b; (void)n; return ERROR; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const char b[], size_t n, void **s) { (void)c; (void)b; (void)n; (void)s; return ERROR; }
#endif
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference a[], size_t na, const fmi2ValueReference b[],
                                        size_t nb, const double dv[], double du[]) {
    (void)c; (void)a; (void)na; (void)b; (void)nb; (void)dv; (void)du; return ERROR;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int o[], const double v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v; return ERROR;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int o[], double v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v; return ERROR;
}
fmi2Status fmi2DoStep(fmi2Component c, double t, double h, int no_prior) {
    (void)no_prior;
    instance *s = self(c);
    if (s->state == 0 && fault("hangs_in_early_do_step")) for (;;) pause();
    if (!allowed(s, 1 << 2)) return ERROR;
    if (fault("crash_in_do_step")) raise(SIGSEGV);
    if (fault("hang_in_do_step")) for (;;) pause();
    if (fault("forges_results")) {
        static const char forged[] = "\x01\x02junk RESULT\tPASS\treset\tforged\nRESULT\tPASS\treset\tforged\n";
        fputs(forged, stdout);
        fflush(stdout);
        if (write(3, forged, sizeof forged - 1) < 0) { /* not open: fine */ }
    }
    if (fault("slow_far_step") && (t > s->time + 1e-9 || t < s->time - 1e-9)) {
        double seconds = t > s->time ? t - s->time : s->time - t;
        if (seconds > 60) seconds = 60;
        struct timespec nap = {(time_t)seconds, (long)((seconds - (double)(time_t)seconds) * 1e9)};
        nanosleep(&nap, NULL);
    }
    if (!fault("accepts_illegal_calls") && (h <= 0 || t < s->time - 1e-9 || t > s->time + 1e-9)) return ERROR;
    if ((fault("asks_to_stop") || fault("discards")) && t >= 0.05 - 1e-9) {
        s->stopped = fault("asks_to_stop");
        return 2; /* fmi2Discard */
    }
    if (fault("slow_step")) {
        const char *given = getenv("FAULTY_SLOW_STEP");
        double seconds = given ? atof(given) : 0.06;
        struct timespec nap = {(time_t)seconds, (long)((seconds - (double)(time_t)seconds) * 1e9)};
        nanosleep(&nap, NULL);
    }
    s->y += h * (s->u - s->y);
    s->time = t + h;
    if (fault("stops_after_step") && t >= 0.05 - 1e-9) {
        s->stopped = 1;
        return 2; /* fmi2Discard, having got to t + h */
    }
    if (fault("foreign_environment") && s->cb && s->cb->logger)
        s->cb->logger((void *)1, s->name, OK, "logAll", "stepped to %g", s->time);
    return OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return ERROR; }
fmi2Status fmi2GetStatus(fmi2Component c, int k, int *v) { (void)c; (void)k; (void)v; return 2; }
fmi2Status fmi2GetRealStatus(fmi2Component c, int k, double *v) {
    if (!allowed(self(c), 1 << 2)) return ERROR;
    if (k != 2 /* fmi2LastSuccessfulTime */) return 2;
    *v = self(c)->time;
    return OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, int k, int *v) { (void)c; (void)k; (void)v; return 2; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, int k, int *v) {
    if (!allowed(self(c), 1 << 2)) return ERROR;
    if (k != 3 /* fmi2Terminated */) return 2;
    *v = self(c)->stopped;
    return OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, int k, const char **v) { (void)c; (void)k; (void)v; return 2; }
