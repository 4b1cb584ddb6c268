/* hx.h: errors, assertions and constants shared by the whole harness.
 *
 * Conventions:
 *   bad input            -> return HX_ERROR(HX_EINVAL, "fmt", ...): one message, a code
 *   caller gets non-zero -> return it unchanged, print nothing more
 *   per-vertex failure   -> (double) NAN, counted by the runner, no message
 *   harness bug          -> HX_ASSERT(c): always on, prints file:line, aborts
 * Messages read "harness: what failed: detail", lower case, no full stop.      */
#ifndef HX_H
#define HX_H

#include <stddef.h>

enum { HX_OK = 0, HX_EINVAL = 1, HX_ENOMEM = 2, HX_EIO = 3, HX_ENUMERIC = 4 };

#define HX_PI 3.14159265358979323846

/* Print one error line "harness: <message>" to stderr (the one breakpoint). */
void hx_error(const char *file, int line, int code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define HX_ERROR(code, ...) \
    do { hx_error(__FILE__, __LINE__, (code), __VA_ARGS__); return (code); } while (0)
/* Same, as an expression statement that does not return. */
#define HX_REPORT(code, ...) hx_error(__FILE__, __LINE__, (code), __VA_ARGS__)

_Noreturn void hx_panic(const char *file, int line, const char *what);
#define HX_ASSERT(c) ((c) ? (void) 0 : hx_panic(__FILE__, __LINE__, #c))

/* Silence error output (tests that provoke errors on purpose); returns the old value. */
int hx_set_quiet(int quiet);
/* The last message reported (for tests), "" if none. */
const char *hx_last_error(void);

/* GSL error handler that records instead of aborting.  hx_gsl_errors() is the
 * count since start-up, hx_gsl_first() the first reason.                    */
void hx_gsl_install(void);
long hx_gsl_errors(void);
const char *hx_gsl_first(void);

/* Checked allocation: NULL on failure after reporting HX_ENOMEM with what
 * ("out of memory: WHAT needs N MB"), so the caller reports nothing more. */
void *hx_alloc(size_t n, size_t size, const char *what);
/* The same, zeroed (calloc); hx_realloc keeps p on failure (the caller frees it);
 * hx_strdup copies a string.                                                    */
void *hx_calloc(size_t n, size_t size, const char *what);
void *hx_realloc(void *p, size_t n, size_t size, const char *what);
char *hx_strdup(const char *s, const char *what);
/* Keep freed memory for reuse (called once at start-up by bin/harness and
 * bin/bench).  A study frees and allocates the same few arrays for every size
 * and seed; by default glibc gives freed blocks back to the system and takes
 * them again, and the first touch of every 4 KB page then costs a page fault
 * (about 10 us each on this kind of virtual machine: half of sampling and
 * building a 1e5-vertex mesh).  With glibc this asks malloc to serve blocks up
 * to 32 MB from its heap (mallopt M_MMAP_THRESHOLD) and to keep up to 512 MB
 * of free heap instead of trimming it (M_TRIM_THRESHOLD), so a block is reused
 * warm.  Larger blocks are still mapped and unmapped on their own, so the peak
 * resident set of a large study does not change.  A no-op without glibc.       */
void hx_malloc_reuse(void);

/* Test hook HX_TEST_FAULT=SITE[:N] (environment, read once at start-up): the N-th
 * call of one site (every call without :N) fails, with errno ENOMEM for the site
 * "alloc" (every hx_alloc, hx_calloc, hx_realloc, hx_strdup, and the stream and
 * FILE memory of out.c and the mesh readers) and EIO for the system call sites of
 * out.c (out.h) and of the mesh readers ("read": a read error).  When unset, an
 * allocation costs one test of a static flag.  hx_fault(site) is 1 when this call
 * is to fail; hx_fault_set(spec) re-arms (NULL or "" disarms) and restarts the
 * count, which hx_fault_calls() returns: calls of the armed site since then, so
 * a test can fail the N-th allocation for every N in turn.                      */
int hx_fault(const char *site);
void hx_fault_set(const char *spec);
long hx_fault_calls(void);
/* Messages reported by hx_error since start-up (tests: exactly one line). */
long hx_error_count(void);

/* 64-bit FNV-1a hash of a string (file names of caches and cells). */
unsigned long long hx_hash64(const char *s);

/* Monotonic wall clock in seconds. */
double hx_now(void);

#endif
