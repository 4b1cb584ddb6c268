/* test_parsers.c: the parsers' refusals and acceptances, case by case (group
 * "parsers").
 *
 * The number parser (num.h): every integer and real edge (LONG_MIN and LONG_MAX
 * and one past them, 2^32 - 1 and 2^32 for seeds, 1e400 overflow, 1e-400 and
 * subnormal underflow refused while 0e-400 and DBL_MIN are kept, signs, spaces,
 * hexadecimal, NaN, infinities), the four range texts of the messages, "AxB"
 * pairs; declared parameters (param.h): ranges, enumerations, name=value lists
 * (unknown, twice, not name=value, too long), the enumeration's list cut at the
 * buffer; the study parser (study_parse.c): one bad value of every key, with the
 * file:line and the key in the one-line message, and the checks that need the
 * whole file; the mesh readers (PLY, OFF, OBJ): defects the other groups do not
 * reach, each refused with the file (and line where there is one) named, *out
 * left NULL, and odd but valid forms read.  Each accepted value is checked
 * exactly (a parser is exact or wrong).                                          */
#include "hx.h"
#include "hxtest.h"
#include "mesh.h"
#include "meshio.h"
#include "num.h"
#include "param.h"
#include "run.h"

#include <dirent.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char tdir[64];

/* ---- num.h ----------------------------------------------------------------------- */

static void test_num_long(void)
{
    static const struct {
        const char *t;
        long lo, hi;
        int ok;
        long v;
    } c[] = {
        {"0", 0, 10, 1, 0},
        {"+7", 0, 10, 1, 7},
        {"-0", 0, 10, 1, 0},
        {"-3", -5, 5, 1, -3},
        {"10", 0, 10, 1, 10},
        {"11", 0, 10, 0, 0},
        {"-1", 0, 10, 0, 0},
        {"-9223372036854775808", LONG_MIN, LONG_MAX, 1, LONG_MIN},
        {"9223372036854775807", LONG_MIN, LONG_MAX, 1, LONG_MAX},
        {"9223372036854775808", LONG_MIN, LONG_MAX, 0, 0},
        {"-9223372036854775809", LONG_MIN, LONG_MAX, 0, 0},
        {"99999999999999999999999", LONG_MIN, LONG_MAX, 0, 0},
        {"", 0, 10, 0, 0},
        {"+", 0, 10, 0, 0},
        {"-", 0, 10, 0, 0},
        {" 5", 0, 10, 0, 0},
        {"5 ", 0, 10, 0, 0},
        {"0x10", 0, 100, 0, 0},
        {"1.0", 0, 10, 0, 0},
        {"1e3", 0, 10000, 0, 0},
        {"--5", -10, 10, 0, 0},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        long v = 12345;
        int rc = num_long("opt", c[i].t, c[i].lo, c[i].hi, &v);
        CHECK((rc == HX_OK) == c[i].ok);
        if (c[i].ok)
            CHECK(v == c[i].v);
        else
            CHECK(v == 12345 && strstr(hx_last_error(), "opt: '") && strstr(hx_last_error(), c[i].t) &&
                  strstr(hx_last_error(), "is not an integer in ["));
    }
    long v = 1;
    CHECK(num_long("opt", NULL, 0, 1, &v) == HX_EINVAL && strstr(hx_last_error(), "opt: ''"));
    /* A value with a newline or other control bytes still gives one line (found by
     * fuzz_num: "429\n"); a long value is cut.                                   */
    CHECK(num_long("opt", "429\n", 0, 1000, &v) == HX_EINVAL && strstr(hx_last_error(), "opt: '429\\x0A'") &&
          !strchr(hx_last_error(), '\n'));
    double d;
    CHECK(num_double("opt", "1\r\t\xff", 0, 1, &d) == HX_EINVAL && strstr(hx_last_error(), "'1\\x0D\\x09\\xFF'"));
    char sh[16], lng[300];
    memset(lng, '7', sizeof lng - 1);
    lng[sizeof lng - 1] = '\0';
    CHECK(strcmp(num_shown("abc", sh, sizeof sh), "abc") == 0);
    CHECK(strcmp(num_shown("0123456789abcdef", sh, sizeof sh), "0123456789ab...") == 0);
    CHECK(strcmp(num_shown("0123456789\n", sh, sizeof sh), "0123456789...") == 0);
    CHECK(strcmp(num_shown(NULL, sh, sizeof sh), "") == 0);
    CHECK(num_long("opt", lng, 0, 1, &v) == HX_EINVAL && strstr(hx_last_error(), "777...'"));
    CHECK(num_long_q(NULL, 0, 1, &v) == 1);
}

static void test_num_double(void)
{
    static const struct {
        const char *t;
        double lo, hi;
        int ok;
        double v;
    } c[] = {
        {"0.5", 0, 1, 1, 0.5},
        {"-0", -1, 1, 1, 0.0},
        {"0e-400", 0, 1, 1, 0.0},
        {"0.000e5", 0, 1, 1, 0.0},
        {"2.2250738585072014e-308", 0, 1, 1, DBL_MIN},
        {"1.7976931348623157e308", 0, HUGE_VAL, 1, DBL_MAX},
        {"1e308", -HUGE_VAL, HUGE_VAL, 1, 1e308},
        {"+.25", 0, 1, 1, 0.25},
        {"1e400", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"-1e400", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"1e-400", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"4.9e-324", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"2.2250738585072011e-308", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"0.0000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
         "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
         "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
         "0000000000000000000000000000000000000000000000000000000000000000000000000000000000001",
         -HUGE_VAL, HUGE_VAL, 0, 0},
        {"nan", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"inf", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"-infinity", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"0x1p3", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"", -HUGE_VAL, HUGE_VAL, 0, 0},
        {" 1", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"1 ", -HUGE_VAL, HUGE_VAL, 0, 0},
        {".", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"e5", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"1e5e5", -HUGE_VAL, HUGE_VAL, 0, 0},
        {"1.5", 0, 1, 0, 0},
        {"-0.5", 0, 1, 0, 0},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        double v = 12345.0;
        int rc = num_double("key", c[i].t, c[i].lo, c[i].hi, &v);
        CHECK((rc == HX_OK) == c[i].ok);
        if (c[i].ok)
            CHECK(v == c[i].v);
        else
            CHECK(v == 12345.0 && strstr(hx_last_error(), "key: '") && strstr(hx_last_error(), "is not a finite number"));
    }
    /* The four forms of the range in the message. */
    double v;
    CHECK(num_double("a", "x", -HUGE_VAL, HUGE_VAL, &v) && strstr(hx_last_error(), "any finite value"));
    CHECK(num_double("a", "x", 0.0, HUGE_VAL, &v) && strstr(hx_last_error(), "in [0, inf)"));
    CHECK(num_double("a", "x", -HUGE_VAL, 2.0, &v) && strstr(hx_last_error(), "in (-inf, 2]"));
    CHECK(num_double("a", "x", 1.0, 2.0, &v) && strstr(hx_last_error(), "in [1, 2]"));
    CHECK(num_double("a", NULL, 1.0, 2.0, &v) && strstr(hx_last_error(), "a: ''"));
    CHECK(num_double_q(NULL, 0.0, 1.0, &v) == 1);
}

static void test_num_seed_pair(void)
{
    unsigned long s = 0;
    CHECK(num_seed("--seed", "1", &s) == HX_OK && s == 1);
    CHECK(num_seed("--seed", "4294967295", &s) == HX_OK && s == 4294967295UL);
    static const char *const bad[] = {"0", "4294967296", "4294967301", "-1", "99999999999999999999999", "1.5", ""};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        s = 7;
        CHECK(num_seed("--seed", bad[i], &s) == HX_EINVAL && s == 7);
        CHECK(strstr(hx_last_error(), "--seed: seed '") && strstr(hx_last_error(), "[1, 4294967295]"));
    }
    CHECK(num_seed("--seed", NULL, &s) == HX_EINVAL && strstr(hx_last_error(), "seed ''"));

    long a = 0, b = 0;
    CHECK(num_pair("grid", "63x65", 3, 100000, &a, &b) == HX_OK && a == 63 && b == 65);
    static const char *const badp[] = {"4294967299x5", "5x4294967299", "2x5", "5x2", "x5", "5x", "5", "",
                                       "5x5x5", "5 x5", "111111111111111111111111111111111x5", "-5x5"};
    for (size_t i = 0; i < sizeof badp / sizeof badp[0]; i++) {
        a = b = 9;
        CHECK(num_pair("grid", badp[i], 3, 100000, &a, &b) == HX_EINVAL);
        CHECK(strstr(hx_last_error(), "grid: '") && strstr(hx_last_error(), "is not AxB with integers in [3, 100000]"));
    }
    CHECK(num_pair("grid", NULL, 3, 9, &a, &b) == HX_EINVAL && strstr(hx_last_error(), "grid: ''"));
}

/* ---- param.h --------------------------------------------------------------------- */

static const char *const kinds[] = {"main", "anti", "alternate", NULL};
static const hx_param ptab[] = {
    {"r", HX_PARAM_REAL, 0.5, 0.0, 1.0, NULL, "a real"},
    {"n", HX_PARAM_INT, 3, 1, 64, NULL, "an integer"},
    {"kind", HX_PARAM_ENUM, 0, 0, 0, kinds, "an enumeration"},
    {"big", HX_PARAM_REAL, 1.0, 1e-300, HUGE_VAL, NULL, "a positive real"},
    {"wide", HX_PARAM_INT, 0, -3e9, 3e9, NULL, "an integer beyond what the parser allows"},
    {"high", HX_PARAM_INT, 0, 0, 3e9, NULL, "an integer whose top is beyond what the parser allows"},
};
enum { NP = sizeof ptab / sizeof ptab[0] };

static void test_params(void)
{
    double v[NP];
    hx_param_defaults(ptab, NP, v);
    CHECK(v[0] == 0.5 && v[1] == 3 && v[2] == 0 && v[3] == 1.0);
    CHECK(hx_param_index(ptab, NP, "kind") == 2 && hx_param_index(ptab, NP, "nope") == -1);
    CHECK(hx_param_apply("s", ptab, NP, NULL, v) == HX_OK && hx_param_apply("s", ptab, NP, "", v) == HX_OK);
    CHECK(hx_param_apply("s", ptab, NP, "r=0.25, n=64 kind=alternate\tbig=1e300", v) == HX_OK);
    CHECK(v[0] == 0.25 && v[1] == 64 && v[2] == 2 && v[3] == 1e300);

    static const struct {
        const char *spec, *want;
    } bad[] = {
        {"r=1.5", "s: r = '1.5' is not valid; valid: a number in [0, 1]"},
        {"r=nan", "s: r = 'nan' is not valid"},
        {"n=0", "s: n = '0' is not valid; valid: an integer in [1, 64]"},
        {"n=2.5", "s: n = '2.5' is not valid"},
        {"kind=diagonal", "s: kind = 'diagonal' is not valid; valid: main | anti | alternate"},
        {"big=0", "s: big = '0' is not valid; valid: a number in [1e-300, inf)"},
        {"wide=1", "s: wide = '1' is not valid"},
        {"nope=1", "s: unknown parameter 'nope'; valid: r n kind big wide high"},
        {"high=1", "s: high = '1' is not valid"},
        {"r=0.1,r=0.2", "s: parameter 'r' given twice"},
        {"r", "s: 'r' is not name=value"},
        {"=3", "s: '=3' is not name=value"},
        {"r=0.5\n", "s: r = '0.5\\x0A' is not valid"},
        {"x\n=1", "s: unknown parameter 'x\\x0A'"},
        {"r\n", "s: 'r\\x0A' is not name=value"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        hx_param_defaults(ptab, NP, v);
        CHECK(hx_param_apply("s", ptab, NP, bad[i].spec, v) == HX_EINVAL);
        CHECK(strstr(hx_last_error(), bad[i].want) != NULL);
    }
    CHECK(hx_param_apply("s", ptab, 0, "x=1", v) == HX_EINVAL &&
          strstr(hx_last_error(), "unknown parameter 'x'; valid: none"));
    char longspec[1200];
    memset(longspec, 'a', sizeof longspec - 1);
    longspec[sizeof longspec - 1] = '\0';
    CHECK(hx_param_apply("s", ptab, NP, longspec, v) == HX_EINVAL &&
          strstr(hx_last_error(), "parameter list longer than 1023 characters"));

    /* 70 parameters: the list of names is cut at its buffer, and a parameter past
     * the 64th may be given (its repetition is not tracked). */
    static hx_param many[70];
    static char names[70][16];
    for (int k = 0; k < 70; k++) {
        snprintf(names[k], sizeof names[k], "parameter_%02d", k);
        many[k] = ptab[0];
        many[k].name = names[k];
    }
    double mv[70];
    hx_param_defaults(many, 70, mv);
    CHECK(hx_param_apply("s", many, 70, "parameter_69=0.25", mv) == HX_OK && mv[69] == 0.25);
    CHECK(hx_param_apply("s", many, 70, "zzz=1", mv) == HX_EINVAL && strstr(hx_last_error(), "parameter_00 parameter_01") &&
          !strstr(hx_last_error(), "parameter_69"));
    /* The keys' help text goes through every key and sampler parameter. */
    FILE *dn = fopen("/dev/null", "w");
    HX_ASSERT(dn);
    run_print_keys(dn);
    CHECK(fclose(dn) == 0);

    /* Texts: the enumeration's list cut at a small buffer, names, "?" out of range. */
    char buf[64];
    hx_param_valid(&ptab[2], buf, 8);
    CHECK(strlen(buf) < 8 && strncmp(buf, "main |", 6) == 0);
    hx_param_valid(&ptab[2], buf, sizeof buf);
    CHECK(strcmp(buf, "main | anti | alternate") == 0);
    hx_param_format(&ptab[2], 1, buf, sizeof buf);
    CHECK(strcmp(buf, "anti") == 0);
    hx_param_format(&ptab[2], 3, buf, sizeof buf);
    CHECK(strcmp(buf, "?") == 0);
    hx_param_format(&ptab[2], -1, buf, sizeof buf);
    CHECK(strcmp(buf, "?") == 0);
    hx_param_format(&ptab[0], 0.1, buf, sizeof buf);
    CHECK(strcmp(buf, "0.1") == 0);
}

/* ---- study files ----------------------------------------------------------------- */

#define ST_OK "surface = expgraph\nh = 0.2\nestimators = tangent\n"

static void test_study(void)
{
    static const struct {
        const char *text, *want;   /* want NULL: accepted */
    } c[] = {
        {ST_OK, NULL},
        {"surface = torus, sphere\ngrid = 12x10 14x12\nestimators = tangent uniform@normal_max\n"
         "rho = 0 0.25\nseeds = 1 2\nquantities = H K\nthreads = 1\numbilic = 0\nlayout = summary\n"
         "measure = interior\nplot = convergence\ntitle = x\nnormals = normal_area\n"
         "angle_bins = 0 60 6\n# a comment\n\n", NULL},
        {ST_OK "sampler = grid anisotropic\naspect = 2\ndiagonal = anti\n", NULL},
        {ST_OK "normals = exact\n", NULL},
        {ST_OK "noise = normal\nsigma = 0.1 0.2\nnoise_power = 2\n", NULL},
        {ST_OK "histogram = -1 1 10\nlayout = histogram\ndump = tangent\n", NULL},
        {"surface = expgraph\nh = 0.2\nestimators = tangent\nsurface = torus\n", "t.exp:4: key 'surface' given twice"},
        {"surface = expgraph, expgraph\nh = 0.2\nestimators = tangent\n", "t.exp:1: surface: 'expgraph' given twice"},
        {"surface = nosuch\nh = 0.2\nestimators = tangent\n", "t.exp:1: surface:"},
        {"surface =\nh = 0.2\nestimators = tangent\n", "t.exp:1: key 'surface' has no value"},
        {"surface = , ,\nh = 0.2\nestimators = tangent\n", "t.exp:1: surface: no value"},
        {"surface = expgraph\nh = 0.2 0.2\nestimators = tangent\n", "t.exp:2: h: value '0.2' given twice"},
        {"surface = expgraph\nh = -0.2\nestimators = tangent\n", "t.exp:2: h = -0.2 is not valid"},
        {"surface = expgraph\nh = 1e-400\nestimators = tangent\n", "t.exp:2: h: '1e-400'"},
        {"surface = expgraph\nh = 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 "
         "30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 "
         "65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 "
         "100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 "
         "126 127 128 129 130\nestimators = tangent\n", "t.exp:2: h: more than"},
        {"surface = expgraph\ngrid = 4294967299x5\nestimators = tangent\n", "t.exp:2: grid: '4294967299x5'"},
        {"surface = expgraph\ngrid = 9x9 9x9\nestimators = tangent\n", "t.exp:2: grid: value '9x9' given twice"},
        {"surface = expgraph\ngrid = 9x9\nh = 0.1\nestimators = tangent\n", "t.exp: give either 'h' or 'grid'"},
        {ST_OK "rho = 0.5\n", "t.exp:4: rho"},
        {ST_OK "rho = 0.1 0.1\n", "t.exp:4: rho: value '0.1' given twice"},
        {ST_OK "seeds = 0 4357\n", "t.exp:4: seeds: seed '0' is not valid"},
        {ST_OK "seeds = 5 5\n", "t.exp:4: seeds: seed 5 given twice"},
        {ST_OK "seeds = 4294967301\n", "t.exp:4: seeds: seed '4294967301'"},
        {ST_OK "sampler = grid grid\n", "t.exp:4: sampler: 'grid' given twice"},
        {ST_OK "sampler = nosuch\n", "t.exp:4: sampler:"},
        {ST_OK "sampler = grid anisotropic lantern icosphere delaunay grid anisotropic lantern icosphere\n",
         "t.exp:4: sampler: more than"},
        {ST_OK "noise = loud\n", "t.exp:4: noise:"},
        {ST_OK "sigma = 0.1\n", "t.exp:4: sigma needs 'noise = normal | tangent | iso'"},
        {ST_OK "noise_power = 2\n", "t.exp:4: noise_power needs 'noise"},
        {ST_OK "noise = normal\n", "t.exp:4: noise = normal needs the key 'sigma'"},
        {ST_OK "noise = normal\nsigma = -1\n", "t.exp:5: sigma: '-1'"},
        {ST_OK "normals = tangent\n", "t.exp:4: normals:"},
        {ST_OK "quantities = H H\n", "t.exp:4: quantities: 'H' given twice"},
        {ST_OK "quantities = H X\n", "t.exp:4: quantities: unknown 'X'"},
        {ST_OK "umbilic = -1\n", "t.exp:4: umbilic: '-1'"},
        {ST_OK "threads = 2000\n", "t.exp:4: threads: '2000'"},
        {ST_OK "histogram = 1 0 10\n", "t.exp:4: histogram: want 'lo hi bins'"},
        {ST_OK "histogram = 0 1\n", "t.exp:4: histogram: want"},
        {ST_OK "histogram = x 1 3\n", "t.exp:4: histogram: want"},
        {ST_OK "histogram = 0 x 3\n", "t.exp:4: histogram: want"},
        {ST_OK "histogram = 0 1 0\n", "t.exp:4: histogram: want"},
        {ST_OK "layout = histogram\n", "t.exp: layout = histogram needs the key 'histogram"},
        {ST_OK "layout = wide\n", "t.exp:4: layout: unknown 'wide'"},
        {ST_OK "measure = all\n", "t.exp:4: measure: unknown 'all'"},
        {ST_OK "angle_bins = 0 200 5\n", "t.exp:4: angle_bins: want"},
        {ST_OK "angle_bins = 0 60\n", "t.exp:4: angle_bins: want"},
        {ST_OK "angle_bins = x 60 5\n", "t.exp:4: angle_bins: want"},
        {ST_OK "angle_bins = 0 x 5\n", "t.exp:4: angle_bins: want"},
        {ST_OK "angle_bins = 0 60 0\n", "t.exp:4: angle_bins: want"},
        {ST_OK "angle_bins = 60 10 5\n", "t.exp:4: angle_bins: want"},
        {ST_OK "angle_bins = ,\n", "t.exp:4: angle_bins: no value"},
        {ST_OK "plot = ../x\n", "t.exp:4: plot: '../x' is not a script name"},
        {ST_OK "plot = aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"
               "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"
               "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\n",
         "t.exp:4: plot:"},
        {ST_OK "dump = jet3\n", "t.exp:4: dump: 'jet3' is not one of the study's estimators"},
        {ST_OK "dump = aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"
               "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"
               "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\n",
         "t.exp:4: dump:"},
        {ST_OK "colour = red\n", "t.exp:4: unknown key 'colour'; valid: surface"},
        {ST_OK "plot = my_plot-2\n", NULL},
        {"surface = expgraph\ngrid = 9x9 9x11 11x9\nestimators = tangent\n", NULL},
        {"surface = expgraph\ngrid = ,\nestimators = tangent\n", "t.exp:2: grid: no value"},
        {ST_OK "seeds = ,\n", "t.exp:4: seeds: no value"},
        {ST_OK "sampler = ,\n", "t.exp:4: sampler: no value"},
        {ST_OK "quantities = ,\n", "t.exp:4: quantities: no value"},
        {ST_OK "histogram = ,\n", "t.exp:4: histogram: no value"},
        {ST_OK "sampler = anisotropic\naspect = 1111111111111111111111111111111111111111111111111111111111111111111111111111111"
               "11111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111"
               "11111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111\n",
         "t.exp:5: key 'aspect': too many sampler keys or too long a value"},
        {ST_OK "just words\n", "t.exp:4: 'just words' is not 'key = value'"},
        {ST_OK "aspect = 2\n", "t.exp:4: key 'aspect' belongs to sampler anisotropic, not to this study's sampler grid"},
        {ST_OK "sampler = grid lantern\naspect = 2\n", "not to this study's samplers grid ..."},
        {ST_OK "sampler = anisotropic\naspect = 2\naspect = 3\n", "t.exp:6: key 'aspect' given twice"},
        {ST_OK "sampler = anisotropic\naspect =\n", "t.exp:5: key 'aspect' has no value"},
        {ST_OK "sampler = anisotropic\naspect = 0.5\n", "t.exp:5: sampler anisotropic: aspect = '0.5' is not valid"},
        {"surface = expgraph\nestimators = tangent\n", "t.exp: missing key 'h' (or 'grid')"},
        {"h = 0.2\nestimators = tangent\n", "t.exp: missing key 'surface'"},
        {"surface = expgraph\nh = 0.2\n", "t.exp: missing key 'estimators'"},
        {"surface = expgraph torus\nh = 0.2\nestimators = tangent\nparams = c=0.1\n",
         "t.exp:4: params: only for a study of one surface"},
        {"surface = torus\nh = 0.2\nestimators = tangent\nparams = nope=1\n", "t.exp:4: params:"},
        {ST_OK "estimators = uniform\n", "t.exp:4: key 'estimators' given twice"},
        {"surface = expgraph\nh = 0.2\nestimators = nosuch\n", "t.exp:3: estimators"},
        {"surface = expgraph\nh = 1e-6\nestimators = tangent\n", "t.exp:2: expgraph:"},
    };
    static run_exp x;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        int rc = run_parse_text("t.exp", c[i].text, &x);
        if (c[i].want == NULL) {
            CHECK(rc == HX_OK);
            if (rc)
                fprintf(stderr, "  case %zu: %s\n", i, hx_last_error());
        } else {
            int hit = rc == HX_EINVAL && strstr(hx_last_error(), c[i].want) && !strchr(hx_last_error(), '\n');
            CHECK(hit);
            if (!hit)
                fprintf(stderr, "  case %zu: want '%s', got '%s'\n", i, c[i].want, rc ? hx_last_error() : "(accepted)");
        }
    }
    /* The accepted second case, value by value. */
    CHECK(run_parse_text("dir/t2.exp", c[1].text, &x) == HX_OK);
    CHECK(x.nsurf == 2 && x.nsize == 2 && x.nu[0] == 12 && x.nv[1] == 12 && x.nrho == 2 && x.rho[1] == 0.25 &&
          x.nseed == 2 && x.seed[1] == 2 && x.threads == 1 && x.umbilic == 0.0 && x.nspec == 2 &&
          x.angle_bins == 6 && x.angle_hi == 60.0 && strcmp(x.name, "t2") == 0);
    CHECK(run_parse_text(".hidden", ST_OK, &x) == HX_OK && strcmp(x.name, ".hidden") == 0);

    /* A line of 4096 characters: refused with its number. */
    char *big = malloc(8192);
    HX_ASSERT(big);
    snprintf(big, 8192, ST_OK "title = ");
    size_t len = strlen(big);
    memset(big + len, 'a', 4200);
    big[len + 4200] = '\0';
    CHECK(run_parse_text("t.exp", big, &x) == HX_EINVAL && strstr(hx_last_error(), "t.exp:4: line longer than 4095"));
    /* The last line without a newline still counts. */
    CHECK(run_parse_text("t.exp", "surface = expgraph\nh = 0.2\nestimators = tangent", &x) == HX_OK);
    free(big);

    /* From a file: a NUL byte, a missing file. */
    char p[128];
    snprintf(p, sizeof p, "%s/nul.exp", tdir);
    FILE *fp = fopen(p, "wb");
    HX_ASSERT(fp);
    fwrite(ST_OK "title = a\0b\n", 1, sizeof ST_OK + 11, fp);
    fclose(fp);
    CHECK(run_parse(p, &x) == HX_EINVAL && strstr(hx_last_error(), p));
    remove(p);
    snprintf(p, sizeof p, "%s/none.exp", tdir);
    CHECK(run_parse(p, &x) == HX_EIO && strstr(hx_last_error(), p));
    /* The size limit of a study file (64 KiB). */
    snprintf(p, sizeof p, "%s/big.exp", tdir);
    fp = fopen(p, "w");
    HX_ASSERT(fp);
    fputs(ST_OK, fp);
    for (int i = 0; i < 3000; i++)
        fputs("# a comment line to make the file longer than the first buffer\n", fp);
    fclose(fp);
    CHECK(run_parse(p, &x) == HX_EINVAL && strstr(hx_last_error(), p) &&
          strstr(hx_last_error(), "experiment file larger than 65535 bytes"));
    remove(p);
}

/* ---- mesh readers ---------------------------------------------------------------- */

#define AV "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
#define AF "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
#define JV "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
#define JF "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
#define PHA "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n" \
            "element face 4\nproperty list uchar int vertex_indices\nend_header\n"

static void test_meshes(void)
{
    static const struct {
        const char *name, *text, *want;   /* want NULL: read, 4 vertices */
    } c[] = {
        {"a.ply", PHA AV AF, NULL},
        {"dupprop.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 9 0 0\n1 9 0 0\n0 9 1 0\n0 9 0 1\n" AF, NULL},
        {"twofaceprops.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 4\nproperty list uchar int vertex_index\n"
                             "property list uchar int vertex_indices\nend_header\n" AV
                             "3 0 2 1 3 9 9 9\n3 0 1 3 0\n3 0 3 2 1 7\n3 1 2 3 2 1 1\n", NULL},
        {"obj_info.ply", "ply\nformat ascii 1.0\nobj_info made by hand\ncomment x\n\nelement vertex 4\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                         "end_header\n" AV AF, NULL},
        {"formats.ply", "ply\nformat ascii 1.0\nformat ascii 1.0\nend_header\n", "formats.ply:3: bad format line"},
        {"elem3.ply", "ply\nformat ascii 1.0\nelement vertex 4 5\nend_header\n", "elem3.ply:3: expected 'element NAME COUNT'"},
        {"listshort.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int\nend_header\n",
         "listshort.ply:4: expected 'property TYPE NAME'"},
        {"listtype.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int128 vertex_indices\nend_header\n",
         "listtype.ply:4: unknown property type"},
        {"listcnt.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list short8 int vertex_indices\nend_header\n",
         "listcnt.ply:4: unknown property type"},
        {"noxy.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nelement face 1\n"
                     "property list uchar int vertex_indices\nend_header\n0 0\n3 0 0 0\n",
         "the vertex element lacks a scalar property x"},
        {"listx.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n1 0 0 0\n3 0 0 0\n",
         "the vertex element lacks a scalar property x"},
        {"noidx.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int corners\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
         "empty mesh: no faces"},
        {"scalaridx.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 1\nproperty int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3\n",
         "face property vertex_indices must be a list of integers"},
        {"negcnt.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                       "property list char float extra\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0 0\n1 0 0 -2 1 1\n0 1 0 0\n0 0 1 0\n" AF,
         "negative list count -2"},
        {"skipbad.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                        "property uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0 1\n1 0 0 300\n0 1 0 1\n0 0 1 1\n" AF,
         "element 'vertex' item 1: red '300' is out of range"},
        {"idxreal.ply", PHA AV "3 0 2 1\n3 0 1 3.5\n3 0 3 2\n3 1 2 3\n", "vertex index '3.5' is not"},
        {"asciiend.ply", PHA AV "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2", "truncated"},
        {"a.off", "OFF\n4 4 6\n" AV AF, NULL},
        {"noff.off", "NOFF\n4 4 6\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n" AF, NULL},
        {"stoff.off", "STOFF\n4 4 6\n0 0 0 0 0\n1 0 0 0 0\n0 1 0 0 0\n0 0 1 0 0\n" AF, NULL},
        {"cnoff.off", "CNOFF\n4 4 6\n0 0 0 0 0 1 1 1 1\n1 0 0 0 0 1 1 1 1\n0 1 0 0 0 1 1 1 1\n0 0 1 0 0 1 1 1 1\n" AF, NULL},
        {"counts2.off", "OFF\n4 4\n" AV AF, NULL},
        {"twoff.off", "OFF OFF\n4 4 6\n" AV AF, "twoff.off:1"},
        {"nf.off", "OFF\n4 4 6\n" AV "three 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "nf.off:7:"},
        {"onlyoff.off", "OFF", "onlyoff.off:1: file ends before the counts line"},
        {"comment.off", "# only a comment\n", "comment.off"},
        {"a.obj", JV JF, NULL},
        {"negref.obj", JV "f -4 -2 -3\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", NULL},
        {"tab.obj", "v\t0 0 0\nv 1\t0 0\nv 0 1 0\nv 0 0 1\nf\t1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", NULL},
        {"crlf.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\nf 1 3 2\r\nf 1 2 4\r\nf 1 4 3\r\nf 2 3 4\r\n", NULL},
        {"slashes.obj", JV "f 1/ 3/ 2/\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", NULL},
        {"badslash.obj", JV "f 1/x 3 2\n", "badslash.obj:5: face 0: '1/x' is not a vertex reference"},
        {"badnormal.obj", JV "f 1/1/y 3 2\n", "badnormal.obj:5: face 0: '1/1/y' is not a vertex reference"},
        {"fourparts.obj", JV "f 1/1/1/1 3 2\n", "fourparts.obj:5: face 0: '1/1/1/1' is not"},
        {"longvt.obj", JV "f 1/111111111111111111111111111111111111 3 2\n", "longvt.obj:5: face 0:"},
        {"vcoord.obj", "v 0 0 zero\n", "vcoord.obj:1: vertex 0: expected three coordinates"},
        {"fneg0.obj", JV "f -0 1 2\n", "fneg0.obj:5: face 0"},
        {"contfinal.obj", JV JF "v 1 1 1 \\", NULL},
        {"numforms.off", "OFF\n4 4 6\n0 0 0\n1e+0 0 0\n0 1E0 -0.0\n+0 .0 10e-1\n" AF, NULL},
        {"expbad.off", "OFF\n4 4 6\n0 0 0\n1e 0 0\n0 1 0\n0 0 1\n" AF, "expbad.off:4: vertex 1"},
        {"expsign.off", "OFF\n4 4 6\n0 0 0\n1e+ 0 0\n0 1 0\n0 0 1\n" AF, "expsign.off:4: vertex 1"},
        {"infprop.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                        "property double q\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0 inf\n1 0 0 -Infinity\n0 1 0 +nan\n0 0 1 -\n" AF, "item 3: q '-' is not a number"},
    };
    /* A directory named like a mesh; a relative path; no extension. */
    char dp[160], cwd[512];
    mesh *dm = NULL;
    snprintf(dp, sizeof dp, "%s/dir.ply", tdir);
    HX_ASSERT(mkdir(dp, 0755) == 0);
    CHECK(meshio_read(dp, &dm) != HX_OK && !dm && strstr(hx_last_error(), "dir.ply") &&
          strstr(hx_last_error(), strerror(EISDIR)));
    CHECK(rmdir(dp) == 0);
    HX_ASSERT(getcwd(cwd, sizeof cwd) && chdir(tdir) == 0);
    FILE *rf = fopen("rel.off", "w");
    HX_ASSERT(rf);
    fputs("OFF\n4 4 6\n" AV AF, rf);
    fclose(rf);
    CHECK(meshio_read("rel.off", &dm) == HX_OK && dm && dm->nv == 4);
    if (dm)
        mesh_free(dm);
    dm = NULL;
    CHECK(meshio_read("noext", &dm) != HX_OK && !dm && strstr(hx_last_error(), "noext: unknown mesh format"));
    CHECK(meshio_read("dot.", &dm) != HX_OK && !dm && strstr(hx_last_error(), "unknown mesh format"));
    remove("rel.off");
    HX_ASSERT(chdir(cwd) == 0);

    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char p[160];
        snprintf(p, sizeof p, "%s/%s", tdir, c[i].name);
        FILE *fp = fopen(p, "wb");
        HX_ASSERT(fp);
        fputs(c[i].text, fp);
        fclose(fp);
        mesh *m = (mesh *) p;
        int rc = meshio_read(p, &m);
        if (!c[i].want) {
            int ok = rc == HX_OK && m && m->nv >= 4 && m->nf == 4;
            CHECK(ok);
            if (!ok)
                fprintf(stderr, "  %s: %s\n", c[i].name, rc ? hx_last_error() : "wrong counts");
            if (rc == HX_OK)
                mesh_free(m);
        } else {
            int ok = rc != HX_OK && m == NULL && strstr(hx_last_error(), p) && strstr(hx_last_error(), c[i].want) &&
                     !strchr(hx_last_error(), '\n');
            CHECK(ok);
            if (!ok)
                fprintf(stderr, "  %s: want '%s', got '%s'\n", c[i].name, c[i].want, rc ? hx_last_error() : "(read)");
            if (rc == HX_OK)
                mesh_free(m);
        }
        remove(p);
    }
}

/* ---- binary OFF and streamed input -------------------------------------------- */

static size_t be4(unsigned char *p, long v)
{
    unsigned long u = (unsigned long) v;
    p[0] = (unsigned char) (u >> 24);
    p[1] = (unsigned char) (u >> 16);
    p[2] = (unsigned char) (u >> 8);
    p[3] = (unsigned char) u;
    return 4;
}

static size_t bef(unsigned char *p, float f)
{
    unsigned int u;
    memcpy(&u, &f, 4);
    return be4(p, (long) u);
}

/* "OFF BINARY" with the tetrahedron; defect k changes one thing. */
static size_t bin_off(unsigned char *b, int k)
{
    static const int fv[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    size_t n = (size_t) sprintf((char *) b, "OFF BINARY\n");
    n += be4(b + n, k == 1 ? 4 : 4);
    n += be4(b + n, k == 2 ? (long) INT_MAX : 4);
    n += be4(b + n, 6);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 3; j++)
            n += bef(b + n, k == 3 && i == 2 ? (float) INFINITY : (float) (i == j + 1));
    if (k == 4)
        return n - 2;   /* truncated in a vertex */
    for (int f = 0; f < 4; f++) {
        n += be4(b + n, k == 5 && f == 1 ? 4 : 3);
        for (int j = 0; j < 3; j++)
            n += be4(b + n, k == 6 && f == 3 && j == 2 ? 4 : fv[f][j]);
        n += be4(b + n, k == 7 && f == 0 ? 5 : k == 8 && f == 3 ? 2 : f == 2 ? 1 : 0);
        if (f == 2)
            n += bef(b + n, 0.5f);
    }
    if (k == 8)
        return n;       /* two colour values promised, none given */
    if (k == 9)
        b[n++] = 0;     /* trailing byte */
    return n;
}

static void test_binary_off(void)
{
    static const char *const want[] = {
        NULL, NULL, "binary OFF: bad counts 4 vertices, 2147483647 faces", "vertex 2 has a non-finite coordinate",
        "which need at least 128 bytes; the file has 46", "face 1 has 4 vertices; only triangles",
        "face 3 uses vertex 4, out of range", "face 0: colour count 5 (want 0 to 4)",
        "truncated: binary OFF ends in face 3 of 4", "unexpected data after the last face, at byte"};
    unsigned char b[1024];
    char p[160];
    snprintf(p, sizeof p, "%s/bin.off", tdir);
    for (int k = 0; k < 10; k++) {
        size_t n = bin_off(b, k);
        FILE *fp = fopen(p, "wb");
        HX_ASSERT(fp);
        fwrite(b, 1, n, fp);
        fclose(fp);
        mesh *m = NULL;
        int rc = meshio_read(p, &m);
        if (!want[k]) {
            CHECK(rc == HX_OK && m && m->nv == 4 && m->nf == 4 && m->x[3] == 1.0 && m->x[11] == 1.0);
            if (rc == HX_OK)
                mesh_free(m);
        } else {
            int ok = rc != HX_OK && !m && strstr(hx_last_error(), p) && strstr(hx_last_error(), want[k]);
            CHECK(ok);
            if (!ok)
                fprintf(stderr, "  binary OFF %d: want '%s', got '%s'\n", k, want[k], rc ? hx_last_error() : "(read)");
            if (rc == HX_OK)
                mesh_free(m);
        }
    }
    /* Short of the counts. */
    FILE *fp = fopen(p, "wb");
    HX_ASSERT(fp);
    fputs("OFF BINARY\n\001\002", fp);
    fclose(fp);
    mesh *m = NULL;
    CHECK(meshio_read(p, &m) != HX_OK && !m && strstr(hx_last_error(), "binary OFF: file ends before the counts"));
    remove(p);
}

/* A mesh read from a pipe (no size known: the readers grow their arrays as
 * they go): the same mesh as from the file, and defects still refused.       */
static int read_fifo(const char *name, const char *text, size_t len, mesh **m)
{
    char p[160];
    snprintf(p, sizeof p, "%s/%s", tdir, name);
    HX_ASSERT(mkfifo(p, 0600) == 0);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    HX_ASSERT(pid >= 0);
    if (pid == 0) {
        FILE *fp = fopen(p, "wb");
        if (fp) {
            fwrite(text, 1, len, fp);
            fclose(fp);
        }
        _exit(0);
    }
    int rc = meshio_read(p, m);
    int st;
    waitpid(pid, &st, 0);
    remove(p);
    return rc;
}

static void test_streams(void)
{
    /* Big enough to grow past the first allocation: a 120 x 120 grid. */
    enum { N = 120 };
    size_t cap = 64u * N * N * 3, len;
    char *t = malloc(cap);
    HX_ASSERT(t);
    static const char *const fmt[3] = {"g.ply", "g.off", "g.obj"};
    for (int f = 0; f < 3; f++) {
        len = 0;
        size_t nv = (size_t) N * N, nf = 2 * (size_t) (N - 1) * (N - 1);
        if (f == 0)
            len += (size_t) snprintf(t + len, cap - len, "ply\nformat ascii 1.0\nelement vertex %zu\nproperty double x\n"
                                     "property double y\nproperty double z\nproperty float q\nelement face %zu\n"
                                     "property list uchar int vertex_indices\nend_header\n", nv, nf);
        else if (f == 1)
            len += (size_t) snprintf(t + len, cap - len, "OFF\n%zu %zu 0\n", nv, nf);
        for (int i = 0; i < N; i++)
            for (int j = 0; j < N; j++)
                len += (size_t) snprintf(t + len, cap - len, f == 2 ? "v %d %d %.17g\n" : f == 0 ? "%d %d %.17g 1\n" : "%d %d %.17g\n",
                                         i, j, 0.01 * i * j);
        for (int i = 0; i + 1 < N; i++)
            for (int j = 0; j + 1 < N; j++) {
                int a = i * N + j, b = a + 1, c = a + N, d = c + 1, o = f == 2;
                len += (size_t) snprintf(t + len, cap - len, f == 2 ? "f %d %d %d\nf %d %d %d\n" : "3 %d %d %d\n3 %d %d %d\n",
                                         a + o, c + o, b + o, b + o, c + o, d + o);
            }
        mesh *m = NULL;
        int rc = read_fifo(fmt[f], t, len, &m);
        CHECK(rc == HX_OK && m && m->nv == (size_t) N * N && m->nf == 2 * (size_t) (N - 1) * (N - 1));
        if (rc)
            fprintf(stderr, "  stream %s: %s\n", fmt[f], hx_last_error());
        if (m) {
            CHECK(m->x[3 * (N * N - 1) + 2] == 0.01 * (N - 1) * (N - 1));
            mesh_free(m);
        }
        /* Cut in the middle of the faces: refused, named. */
        m = NULL;
        rc = read_fifo(fmt[f], t, len - len / 5, &m);
        CHECK(f == 2 ? rc != HX_OK || m : rc != HX_OK && !m && strstr(hx_last_error(), fmt[f]));
        if (m)
            mesh_free(m);
    }
    /* Binary OFF from a pipe: the truncations the size check catches for a file. */
    static const int bk[] = {0, 4, 8};
    static const char *const bw[] = {NULL, "truncated: binary OFF ends in vertex 3 of 4",
                                     "truncated: binary OFF ends in face 3 of 4"};
    for (int i = 0; i < 3; i++) {
        size_t n = bin_off((unsigned char *) t, bk[i]);
        mesh *m = NULL;
        int rc = read_fifo("b.off", t, n, &m);
        CHECK(bw[i] ? rc != HX_OK && !m && strstr(hx_last_error(), bw[i]) : rc == HX_OK && m && m->nv == 4);
        if (m)
            mesh_free(m);
    }
    free(t);
}

/* ---- weld (mesh_clean.c) ------------------------------------------------------- */

/* The tetrahedron as a soup: every face with its own three corners, uv = (x, y). */
static mesh *tet_soup(int with_uv)
{
    static const double x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const int f[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    mesh *m = mesh_alloc(12, 4, with_uv);
    HX_ASSERT(m);
    for (int v = 0; v < 12; v++) {
        memcpy(m->x + 3 * v, x + 3 * f[v], 3 * sizeof(double));
        if (with_uv) {
            m->uv[2 * v] = x[3 * f[v]];
            m->uv[2 * v + 1] = x[3 * f[v] + 1];
        }
        m->f[v] = v;
    }
    return m;
}

static void test_weld_forms(void)
{
    size_t merged = 9, dropped = 9;
    /* With uv, no name, no input map: 12 corners become 4 vertices, uv carried. */
    mesh *m = tet_soup(1);
    CHECK(meshio_weld(m, NULL, NULL, &merged, &dropped) == HX_OK);
    CHECK(m->nv == 4 && m->nf == 4 && merged == 8 && dropped == 0 && m->uv && m->ring_off);
    int uv_ok = 1;
    for (size_t v = 0; v < m->nv; v++)
        uv_ok &= m->uv[2 * v] == m->x[3 * v] && m->uv[2 * v + 1] == m->x[3 * v + 1];
    CHECK(uv_ok);
    /* Welding again: nothing to merge, the mesh unchanged, no input map asked. */
    CHECK(meshio_weld(m, NULL, NULL, &merged, &dropped) == HX_OK && m->nv == 4 && merged == 0);
    mesh_free(m);
    /* Every face degenerate after welding: refused, mesh as it was. */
    m = tet_soup(0);
    for (int v = 0; v < 12; v++)
        m->x[3 * v] = m->x[3 * v + 1] = m->x[3 * v + 2] = 0.0;
    CHECK(meshio_weld(m, NULL, NULL, &merged, &dropped) == HX_EINVAL && m->nv == 12 && merged == 0 && dropped == 0);
    CHECK(strstr(hx_last_error(), "mesh: welding duplicate vertices leaves no face (all 4 degenerate)"));
    mesh_free(m);
}

void test_parsers(void)
{
    snprintf(tdir, sizeof tdir, "/tmp/hx-parsers-XXXXXX");
    if (!mkdtemp(tdir)) {
        hxt_fail_msg(__FILE__, __LINE__, "mkdtemp failed");
        return;
    }
    int quiet = hx_set_quiet(1);
    test_num_long();
    test_num_double();
    test_num_seed_pair();
    test_params();
    test_study();
    test_meshes();
    test_binary_off();
    test_streams();
    test_weld_forms();
    hx_set_quiet(quiet);
    CHECK(rmdir(tdir) == 0);
}
