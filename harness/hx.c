/* hx.c: error reporting, panics, the GSL error handler and small utilities. */
#include "hx.h"

#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

static int hx_quiet;
static char hx_last[512];

int hx_set_quiet(int quiet)
{
    int old = hx_quiet;
    hx_quiet = quiet;
    return old;
}

const char *hx_last_error(void) { return hx_last; }

void hx_error(const char *file, int line, int code, const char *fmt, ...)
{
    (void) file;
    (void) line;
    (void) code;
    char buf[sizeof hx_last];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap); /* args may point into hx_last */
    va_end(ap);
    /* One line whatever the arguments hold: control bytes of quoted input (a
     * newline in a value, an escape sequence) are written as \xNN.             */
    size_t o = 0;
    for (const unsigned char *p = (const unsigned char *) buf; *p && o + 5 < sizeof hx_last; p++) {
        if (*p < 0x20 || *p == 0x7f)
            o += (size_t) snprintf(hx_last + o, sizeof hx_last - o, "\\x%02x", *p);
        else
            hx_last[o++] = (char) *p;
    }
    hx_last[o] = '\0';
    if (!hx_quiet)
        fprintf(stderr, "harness: %s\n", hx_last);
}

_Noreturn void hx_panic(const char *file, int line, const char *what)
{
    fprintf(stderr, "harness: internal error at %s:%d: assertion '%s' failed\n", file, line, what);
    abort();
}

static long hx_gsl_count;
static char hx_gsl_reason[256];

static void hx_gsl_handler(const char *reason, const char *file, int line, int gsl_errno)
{
    if (hx_gsl_count++ == 0)
        snprintf(hx_gsl_reason, sizeof hx_gsl_reason, "%s (%s:%d, gsl error %d)", reason, file,
                 line, gsl_errno);
}

void hx_gsl_install(void) { gsl_set_error_handler(hx_gsl_handler); }
long hx_gsl_errors(void) { return hx_gsl_count; }
const char *hx_gsl_first(void) { return hx_gsl_reason; }

void *hx_alloc(size_t n, size_t size, const char *what)
{
    if (n == 0)
        n = 1;
    if (size != 0 && n > (size_t) -1 / size) {
        HX_REPORT(HX_ENOMEM, "out of memory: %s needs %zu x %zu bytes", what, n, size);
        return NULL;
    }
    void *p = malloc(n * size);
    if (!p) {
        HX_REPORT(HX_ENOMEM, "out of memory: %s needs %.3g MB", what, (double) n * (double) size / 1e6);
        return NULL;
    }
    /* Large arrays (mesh, rings, truth, outputs of million-vertex meshes): ask for
     * transparent huge pages.  First touching 4 KB pages dominates sampling time on
     * virtual machines; this is advice only, so failure is ignored.                */
    if (n * size >= ((size_t) 4 << 20)) {
        long page = sysconf(_SC_PAGESIZE);
        if (page > 0) {
            uintptr_t a = ((uintptr_t) p + (uintptr_t) page - 1) & ~((uintptr_t) page - 1);
            uintptr_t e = ((uintptr_t) p + n * size) & ~((uintptr_t) page - 1);
            if (e > a)
                (void) madvise((void *) a, e - a, MADV_HUGEPAGE);
        }
    }
    return p;
}

double hx_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

unsigned long long hx_hash64(const char *s)
{
    unsigned long long h = 1469598103934665603ULL;
    for (; *s; s++) {
        h ^= (unsigned char) *s;
        h *= 1099511628211ULL;
    }
    return h;
}
