/* num.h: the one number parser of the harness.
 *
 * Every number read from a study file, a command-line option or a mesh header goes
 * through these functions, so that every reader refuses the same things:
 *   - empty text, leading or trailing garbage ("3x", " 3", "0x1p3" for integers),
 *   - integers beyond the range asked for, including values that overflow long
 *     (no silent wrap: "4294967301" is not 5, "99999999999999999999" is not ULONG_MAX),
 *   - reals that overflow (1e400) or underflow to zero or a subnormal (1e-400 is
 *     not silently 0), NaN and infinities, and values outside [lo, hi].
 * On failure they return HX_EINVAL after reporting one line
 *     "WHAT: 'TEXT' is not an integer in [LO, HI]"  /  "... a finite number in [LO, HI]"
 * where WHAT names the place (e.g. "study.exp:3: h" or "--seed").  The *_q forms
 * report nothing (for callers that build their own message).                      */
#ifndef NUM_H
#define NUM_H

#include <stddef.h>

/* A decimal integer in [lo, hi] (no sign for lo >= 0 beyond an optional '+'). */
int num_long(const char *what, const char *text, long lo, long hi, long *v);
/* A finite real in [lo, hi] (hi may be HUGE_VAL, lo -HUGE_VAL); a non-zero value
 * whose magnitude is below DBL_MIN (subnormal or rounded to 0) is refused.     */
int num_double(const char *what, const char *text, double lo, double hi, double *v);
/* The same, silent: 0 on success, 1 when text is not such a number. */
int num_long_q(const char *text, long lo, long hi, long *v);
int num_double_q(const char *text, double lo, double hi, double *v);

/* text as shown inside quotes in a message: at most cap - 1 bytes, control and
 * non-ASCII bytes written as \xNN, cut with "..." when longer, so that a value
 * holding a newline still gives a one-line message.  Returns buf.               */
const char *num_shown(const char *text, char *buf, size_t cap);

/* A generator seed: an integer in [1, 2^32 - 1].  Seed 0 is refused because GSL's
 * mt19937 maps it to its default 4357, so seeds 0 and 4357 would be one stream.  */
int num_seed(const char *what, const char *text, unsigned long *seed);
#define NUM_SEED_MAX 4294967295UL

/* "AxB" with two integers in [lo, hi] (e.g. "63x63"). */
int num_pair(const char *what, const char *text, long lo, long hi, long *a, long *b);

#endif
