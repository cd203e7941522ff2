/* The faults the tests' C FMUs take: the comma-separated names in the environment
 * variable FAULTY_FMU. Included by faulty/faulty.c and fmi3/probe3.c. */
#include <stdlib.h>
#include <string.h>

/* Whether the fault `name` is asked for. */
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
