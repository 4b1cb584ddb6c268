/* provenance.c: the commit, compiler and flags, GSL version and date of a result
 * (see provenance.h).  The build-time strings hx_prov_commit and hx_prov_cflags
 * come from the generated $(B)/gen/provenance_build.c (scripts/provenance.mk); they
 * are declared weak, so a binary linked without that object reads "unknown".     */
#include "provenance.h"

#include <gsl/gsl_version.h>

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

extern const char hx_prov_commit[] __attribute__((weak));
extern const char hx_prov_cflags[] __attribute__((weak));

#if defined(__clang__)
#define PROV_COMPILER "clang " __clang_version__
#elif defined(__GNUC__)
#define PROV_COMPILER "gcc " __VERSION__
#elif defined(__VERSION__)
#define PROV_COMPILER __VERSION__
#else
#define PROV_COMPILER "unknown"
#endif

/* SOURCE_DATE_EPOCH when it is a valid non-negative integer, else now. */
static time_t prov_time(void)
{
    const char *s = getenv("SOURCE_DATE_EPOCH");
    if (s && *s) {
        char *end;
        errno = 0;
        long long v = strtoll(s, &end, 10);
        if (errno == 0 && *end == '\0' && v >= 0)
            return (time_t) v;
    }
    return time(NULL);
}

/* A weak build-time string: "unknown" when it is not linked in or empty. */
static const char *prov_str(const char *s)
{
    return s && s[0] ? s : "unknown";
}

void prov_get(hx_prov *p)
{
    p->commit = prov_str(hx_prov_commit);
    p->cflags = prov_str(hx_prov_cflags);
    p->compiler = PROV_COMPILER;
    if (strcmp(gsl_version, GSL_VERSION) == 0)
        snprintf(p->gsl, sizeof p->gsl, "%s", gsl_version);
    else
        snprintf(p->gsl, sizeof p->gsl, "%s (built with %s)", gsl_version, GSL_VERSION);
    time_t t = prov_time();
    struct tm tm;
    if (gmtime_r(&t, &tm) && strftime(p->date, sizeof p->date, "%Y-%m-%dT%H:%M:%SZ", &tm) > 0)
        return;
    snprintf(p->date, sizeof p->date, "unknown");
}

int prov_line(char *buf, size_t cap)
{
    hx_prov p;
    prov_get(&p);
    return snprintf(buf, cap, "commit %s, %s %s, GSL %s, %s", p.commit, p.compiler, p.cflags, p.gsl, p.date);
}

void prov_fprint(FILE *out, const char *prefix)
{
    char line[512];
    prov_line(line, sizeof line);
    fprintf(out, "%s%s\n", prefix ? prefix : "", line);
}
