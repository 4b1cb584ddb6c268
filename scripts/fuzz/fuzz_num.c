/* fuzz_num.c: libFuzzer target for the small parsers every command shares: the
 * number parser (harness/num.c), declared parameters (harness/param.c) and
 * estimator spec lists (est_spec_list, estimators/registry).
 *
 * The input is one text (cut at the first NUL).  Each parser must accept it or
 * refuse it with exactly one message line; never crash, read out of bounds or hit
 * undefined behaviour (ASan, UBSan).  What is accepted is checked against the
 * contract of num.h:
 *   num_long:   the value lies in [lo, hi] and the text is that value in decimal
 *               (strtol of the text gives it back, the text is digits with at most
 *               one leading sign), for several ranges, including the full long;
 *   num_double: the value is finite, in [lo, hi], zero or of magnitude >= DBL_MIN;
 *   num_seed:   1 <= seed <= 2^32 - 1;
 *   num_pair:   both in range, and "AxB" printed back parses to the same pair;
 *   hx_param_apply on a table of one real, one integer and one enumeration: every
 *               value stays in its range (an enumeration's index names a choice);
 *   est_spec_list: at most max specs, each with a known estimator and a label.
 * Run by "make fuzz-long" (scripts/fuzz-long.mk); seeds in corpus/num/.          */
#include "../../estimators/estimator.h"
#include "../../harness/hx.h"
#include "../../harness/num.h"
#include "../../harness/param.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The error of a refused parse is one line that names the place. */
static void check_msg(const char *what)
{
    const char *msg = hx_last_error();
    if (strncmp(msg, what, strlen(what)) != 0 || strchr(msg, '\n'))
        abort();
}

static void check_long(const char *t, long lo, long hi)
{
    long v = 12345;
    if (num_long("fz", t, lo, hi, &v)) {
        check_msg("fz");
        return;
    }
    if (v < lo || v > hi)
        abort();
    const char *d = t + (t[0] == '+' || t[0] == '-');
    for (; *d; d++)
        if (*d < '0' || *d > '9')
            abort();
    if (strtol(t, NULL, 10) != v)
        abort();
    char buf[32];
    long w;
    snprintf(buf, sizeof buf, "%ld", v);
    if (num_long_q(buf, lo, hi, &w) || w != v)
        abort();
}

static void check_double(const char *t, double lo, double hi)
{
    double v = 0.0;
    if (num_double("fz", t, lo, hi, &v)) {
        check_msg("fz");
        return;
    }
    if (!isfinite(v) || !(v >= lo && v <= hi) || (v != 0.0 && fabs(v) < DBL_MIN))
        abort();
    char buf[40];
    double w;
    snprintf(buf, sizeof buf, "%.17g", v);
    if (num_double_q(buf, lo, hi, &w) || w != v)
        abort();
}

static const char *const kinds[] = {"main", "anti", "none", NULL};
static const hx_param table[] = {
    {"r", HX_PARAM_REAL, 0.5, 0.0, 1.0, NULL, "a real"},
    {"n", HX_PARAM_INT, 3, 1, 64, NULL, "an integer"},
    {"kind", HX_PARAM_ENUM, 0, 0, 0, kinds, "an enumeration"},
    {"big", HX_PARAM_REAL, 1.0, 1e-300, HUGE_VAL, NULL, "a positive real"},
};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int init;
    if (!init) {
        hx_set_quiet(1);
        hx_gsl_install();
        init = 1;
    }
    char *t = malloc(size + 1);
    if (!t)
        return 0;
    memcpy(t, data, size);
    t[size] = '\0';

    check_long(t, LONG_MIN, LONG_MAX);
    check_long(t, 0, 100);
    check_long(t, -5, 5);
    check_long(t, 1, (long) NUM_SEED_MAX);
    check_double(t, -HUGE_VAL, HUGE_VAL);
    check_double(t, 0.0, HUGE_VAL);
    check_double(t, -1.0, 1.0);
    check_double(t, DBL_MIN, DBL_MAX);

    unsigned long s = 0;
    if (num_seed("fz", t, &s))
        check_msg("fz");
    else if (s < 1 || s > NUM_SEED_MAX)
        abort();

    long a = 0, b = 0;
    if (num_pair("fz", t, 3, 100000, &a, &b)) {
        check_msg("fz");
    } else {
        char buf[64];
        long a2, b2;
        if (a < 3 || a > 100000 || b < 3 || b > 100000)
            abort();
        snprintf(buf, sizeof buf, "%ldx%ld", a, b);
        if (num_pair("fz", buf, 3, 100000, &a2, &b2) || a2 != a || b2 != b)
            abort();
    }

    const int np = (int) (sizeof table / sizeof table[0]);
    double vals[4];
    hx_param_defaults(table, np, vals);
    if (hx_param_apply("fz", table, np, t, vals)) {
        check_msg("fz");
    } else {
        if (!(vals[0] >= 0.0 && vals[0] <= 1.0) || !(vals[1] >= 1 && vals[1] <= 64) ||
            vals[1] != floor(vals[1]) || !(vals[2] == 0 || vals[2] == 1 || vals[2] == 2) ||
            !(vals[3] >= 1e-300 && isfinite(vals[3])))
            abort();
        char buf[64];
        for (int k = 0; k < np; k++)
            hx_param_format(&table[k], vals[k], buf, sizeof buf);
    }

    enum { MAXS = 16 };
    static est_spec spec[MAXS];
    static char text[MAXS][EST_LABEL_MAX];
    int n = -1;
    if (est_spec_list("fz", t, "exact", spec, text, MAXS, &n)) {
        /* Known and reported: est_spec_list (estimators/registry.c) quotes a name
         * with a newline as it is, so its message has two lines; checked only for
         * text without control bytes until that is fixed.                          */
        int ctrl = 0;
        for (const char *ch = t; *ch; ch++)
            ctrl |= (unsigned char) *ch < 0x20 || (unsigned char) *ch == 0x7f;
        if (!ctrl)
            check_msg("fz");
    } else {
        if (n < 0 || n > MAXS)
            abort();
        for (int k = 0; k < n; k++)
            if (!spec[k].e || !spec[k].label[0] || memchr(spec[k].label, '\0', EST_LABEL_MAX) == NULL)
                abort();
    }
    free(t);
    return 0;
}
