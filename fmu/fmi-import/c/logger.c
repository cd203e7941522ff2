/* The fmi2CallbackLogger the importer passes to FMUs: formats printf-style
 * messages (FMUs may pass any format) and forwards them to the importer's sink. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi_import_sink)(void *environment, const char *instance, int status, const char *category,
                                 const char *message);

/* Set once by the importer before any instance exists. The environment pointer an
 * FMU hands back is passed on as an opaque token and never dereferenced: some FMUs
 * pass another value than the one they were given. */
static fmi_import_sink sink;

void fmi_import_set_sink(fmi_import_sink s) { __atomic_store_n(&sink, s, __ATOMIC_RELEASE); }

void fmi_import_logger(void *environment, const char *instance, int status, const char *category,
                        const char *format, ...) {
    fmi_import_sink to = __atomic_load_n(&sink, __ATOMIC_ACQUIRE);
    char small[1024];
    va_list args;
    int needed;
    if (to == NULL) {
        return;
    }
    if (format == NULL) {
        to(environment, instance, status, category, "");
        return;
    }
    va_start(args, format);
    needed = vsnprintf(small, sizeof small, format, args);
    va_end(args);
    if (needed < 0) {
        to(environment, instance, status, category, format);
    } else if ((size_t)needed < sizeof small) {
        to(environment, instance, status, category, small);
    } else {
        char *large = malloc((size_t)needed + 1);
        if (large == NULL) {
            to(environment, instance, status, category, small);
            return;
        }
        va_start(args, format);
        vsnprintf(large, (size_t)needed + 1, format, args);
        va_end(args);
        to(environment, instance, status, category, large);
        free(large);
    }
}
