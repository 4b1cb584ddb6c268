/* num.c: range- and overflow-checked number parsing (num.h). */
#include "num.h"

#include "hx.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int num_long_q(const char *text, long lo, long hi, long *v)
{
    if (!text || !*text || isspace((unsigned char) text[0]))
        return 1;
    /* Decimal digits only (strtol would take "0x10" with base 0, and skip spaces). */
    const char *c = text + (text[0] == '+' || text[0] == '-');
    if (!*c)
        return 1;
    for (const char *d = c; *d; d++)
        if (!isdigit((unsigned char) *d))
            return 1;
    errno = 0;
    long x = strtol(text, NULL, 10);   /* [+-] digits, checked above: all of it is read */
    if (errno == ERANGE || x < lo || x > hi)
        return 1;
    *v = x;
    return 0;
}

int num_double_q(const char *text, double lo, double hi, double *v)
{
    if (!text || !*text || isspace((unsigned char) text[0]))
        return 1;
    /* Decimal notation only: no "nan", "inf", hexadecimal floats. */
    for (const char *d = text; *d; d++)
        if (!(isdigit((unsigned char) *d) || strchr("+-.eE", *d)))
            return 1;
    char *end;
    errno = 0;
    double x = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(x))
        return 1;
    /* Underflow: strtod may or may not set ERANGE; a non-zero literal that came out
     * as 0 or subnormal has lost its value either way.                            */
    int literal_zero = 1;
    for (const char *d = text; *d && *d != 'e' && *d != 'E'; d++)
        if (*d >= '1')   /* the mantissa's characters are digits, '+', '-', '.' (< '1') */
            literal_zero = 0;
    /* ERANGE needs no test of its own: strtod sets it on overflow (x infinite,
     * refused above) and on underflow (|x| < DBL_MIN, refused here unless the
     * literal is zero, which does not underflow).                               */
    if (!literal_zero && fabs(x) < DBL_MIN)
        return 1;
    if (!(x >= lo && x <= hi))
        return 1;
    *v = x;
    return 0;
}

const char *num_shown(const char *text, char *buf, size_t cap)
{
    size_t len = 0;
    if (!text)
        text = "";
    for (const unsigned char *c = (const unsigned char *) text; *c; c++) {
        char one[8];
        if (*c >= 0x20 && *c < 0x7f)
            snprintf(one, sizeof one, "%c", *c);
        else
            snprintf(one, sizeof one, "\\x%02X", *c);
        size_t n = strlen(one);
        if (len + n + 4 > cap) {
            snprintf(buf + len, cap - len, "...");
            return buf;
        }
        memcpy(buf + len, one, n + 1);
        len += n;
    }
    buf[len] = '\0';
    return buf;
}

int num_long(const char *what, const char *text, long lo, long hi, long *v)
{
    char sh[160];
    if (num_long_q(text, lo, hi, v))
        HX_ERROR(HX_EINVAL, "%s: '%s' is not an integer in [%ld, %ld]", what, num_shown(text, sh, sizeof sh), lo, hi);
    return HX_OK;
}

/* "[lo, hi]" with infinite ends written as "> lo" etc. */
static void range_text(char *buf, size_t cap, double lo, double hi)
{
    if (isinf(lo) && isinf(hi))
        snprintf(buf, cap, "any finite value");
    else if (isinf(hi))
        snprintf(buf, cap, "in [%g, inf)", lo);
    else if (isinf(lo))
        snprintf(buf, cap, "in (-inf, %g]", hi);
    else
        snprintf(buf, cap, "in [%g, %g]", lo, hi);
}

int num_double(const char *what, const char *text, double lo, double hi, double *v)
{
    if (num_double_q(text, lo, hi, v)) {
        char r[96];
        range_text(r, sizeof r, lo, hi);
        char sh[160];
        HX_ERROR(HX_EINVAL, "%s: '%s' is not a finite number %s", what, num_shown(text, sh, sizeof sh), r);
    }
    return HX_OK;
}

int num_seed(const char *what, const char *text, unsigned long *seed)
{
    long s;
    char sh[160];
    if (num_long_q(text, 1, (long) NUM_SEED_MAX, &s))
        HX_ERROR(HX_EINVAL, "%s: seed '%s' is not valid; seeds are integers in [1, %lu] "
                 "(0 is GSL's alias of 4357)", what, num_shown(text, sh, sizeof sh), NUM_SEED_MAX);
    *seed = (unsigned long) s;
    return HX_OK;
}

int num_pair(const char *what, const char *text, long lo, long hi, long *a, long *b)
{
    const char *x = text ? strchr(text, 'x') : NULL;
    char first[32], sh[160];
    size_t n = x ? (size_t) (x - text) : 0;
    if (!x || n == 0 || n >= sizeof first)
        HX_ERROR(HX_EINVAL, "%s: '%s' is not AxB with integers in [%ld, %ld]", what, num_shown(text, sh, sizeof sh),
                 lo, hi);
    memcpy(first, text, n);
    first[n] = '\0';
    if (num_long_q(first, lo, hi, a) || num_long_q(x + 1, lo, hi, b))
        HX_ERROR(HX_EINVAL, "%s: '%s' is not AxB with integers in [%ld, %ld]", what, num_shown(text, sh, sizeof sh),
                 lo, hi);
    return HX_OK;
}
