/* The fmi2CallbackLogger the importer passes to FMUs: formats printf-style
 * messages (FMUs may pass any format) and forwards them to a Rust sink. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi2_import_sink)(void *user, const char *instance, int status, const char *category,
                                 const char *message);

/* What the importer passes as fmi2ComponentEnvironment. */
typedef struct {
    fmi2_import_sink sink;
    void *user;
} fmi2_import_environment;

void fmi2_import_logger(void *environment, const char *instance, int status, const char *category,
                        const char *format, ...) {
    fmi2_import_environment *env = (fmi2_import_environment *)environment;
    char small[1024];
    va_list args;
    int needed;
    if (env == NULL || env->sink == NULL) {
        return;
    }
    if (format == NULL) {
        env->sink(env->user, instance, status, category, "");
        return;
    }
    va_start(args, format);
    needed = vsnprintf(small, sizeof small, format, args);
    va_end(args);
    if (needed < 0) {
        env->sink(env->user, instance, status, category, format);
    } else if ((size_t)needed < sizeof small) {
        env->sink(env->user, instance, status, category, small);
    } else {
        char *large = malloc((size_t)needed + 1);
        if (large == NULL) {
            env->sink(env->user, instance, status, category, small);
            return;
        }
        va_start(args, format);
        vsnprintf(large, (size_t)needed + 1, format, args);
        va_end(args);
        env->sink(env->user, instance, status, category, large);
        free(large);
    }
}
