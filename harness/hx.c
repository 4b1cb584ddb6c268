/* hx.c: error reporting, panics, the GSL error handler, checked allocation, the
 * fault-injection test hook (HX_TEST_FAULT, hx.h) and small utilities.         */
#include "hx.h"

#include <gsl/gsl_errno.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/mman.h>
#include <malloc.h>
#include <time.h>
#include <unistd.h>

static int hx_quiet;
static char hx_last[512];
static long hx_nerrors;

long hx_error_count(void) { return hx_nerrors; }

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
    hx_nerrors++;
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

/* ---- the fault hook (hx.h) -------------------------------------------------------- */

static char fault_site[16];   /* "" when disarmed: the only test on the fast path */
static long fault_nth, fault_calls;

void hx_fault_set(const char *spec)
{
    fault_site[0] = '\0';
    fault_nth = fault_calls = 0;
    const char *colon = spec ? strchr(spec, ':') : NULL;
    size_t len = !spec ? 0 : colon ? (size_t) (colon - spec) : strlen(spec);
    long nth = 0;
    if (colon) {   /* N: decimal digits, 1 .. 10^9; anything else disarms */
        const char *c = colon + 1;
        for (; *c >= '0' && *c <= '9' && nth <= 100000000L; c++)
            nth = 10 * nth + (*c - '0');
        if (*c || c == colon + 1 || nth < 1 || nth > 1000000000L)
            return;
    }
    if (len == 0 || len >= sizeof fault_site)
        return;
    memcpy(fault_site, spec, len);
    fault_site[len] = '\0';
    fault_nth = nth;
}

/* Read once, before main (and before any thread exists). */
__attribute__((constructor)) static void fault_init(void) { hx_fault_set(getenv("HX_TEST_FAULT")); }

int hx_fault(const char *site)
{
    if (!fault_site[0] || strcmp(site, fault_site) != 0)
        return 0;
    long k = __atomic_add_fetch(&fault_calls, 1, __ATOMIC_RELAXED);
    if (fault_nth != 0 && k != fault_nth)
        return 0;
    errno = strcmp(site, "alloc") == 0 ? ENOMEM : EIO;
    return 1;
}

long hx_fault_calls(void) { return __atomic_load_n(&fault_calls, __ATOMIC_RELAXED); }

#define ALLOC_FAULT() (fault_site[0] && hx_fault("alloc"))

/* ---- allocation --------------------------------------------------------------------- */

/* n * size, or 0 after a report when it overflows (n == 0 counts as 1). */
static size_t alloc_bytes(size_t n, size_t size, const char *what)
{
    if (n == 0)
        n = 1;
    if (size != 0 && n > (size_t) -1 / size) {
        HX_REPORT(HX_ENOMEM, "out of memory: %s needs %zu x %zu bytes", what, n, size);
        return 0;
    }
    return size ? n * size : 1;
}

static void *alloc_failed(size_t bytes, const char *what)
{
    HX_REPORT(HX_ENOMEM, "out of memory: %s needs %.3g MB", what, (double) bytes / 1e6);
    return NULL;
}

void *hx_calloc(size_t n, size_t size, const char *what)
{
    size_t b = alloc_bytes(n, size, what);
    if (!b)
        return NULL;
    void *p = ALLOC_FAULT() ? NULL : calloc(1, b);
    return p ? p : alloc_failed(b, what);
}

void *hx_realloc(void *p, size_t n, size_t size, const char *what)
{
    size_t b = alloc_bytes(n, size, what);
    if (!b)
        return NULL;
    void *q = ALLOC_FAULT() ? NULL : realloc(p, b);
    return q ? q : alloc_failed(b, what);
}

char *hx_strdup(const char *s, const char *what)
{
    size_t b = strlen(s) + 1;
    char *p = ALLOC_FAULT() ? NULL : malloc(b);
    if (!p)
        return alloc_failed(b, what);
    memcpy(p, s, b);
    return p;
}

void *hx_alloc(size_t n, size_t size, const char *what)
{
    size_t b = alloc_bytes(n, size, what);
    if (!b)
        return NULL;
    void *p = ALLOC_FAULT() ? NULL : malloc(b);
    if (!p)
        return alloc_failed(b, what);
    /* Large arrays (mesh, rings, truth, outputs of million-vertex meshes): ask for
     * transparent huge pages.  First touching 4 KB pages dominates sampling time on
     * virtual machines; this is advice only, so failure is ignored.                */
    if (b >= ((size_t) 4 << 20)) {
        long page = sysconf(_SC_PAGESIZE);
        if (page > 0) {
            uintptr_t a = ((uintptr_t) p + (uintptr_t) page - 1) & ~((uintptr_t) page - 1);
            uintptr_t e = ((uintptr_t) p + b) & ~((uintptr_t) page - 1);
            if (e > a)
                (void) madvise((void *) a, e - a, MADV_HUGEPAGE);
        }
    }
    return p;
}

void hx_malloc_reuse(void)
{
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
    (void) mallopt(M_MMAP_THRESHOLD, 32 << 20);
    (void) mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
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
