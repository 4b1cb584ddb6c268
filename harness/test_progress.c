/* test_progress.c: the progress bar's cost model (progress.h, group eta) and
 * the "did you mean" hint of an unknown estimator name (estimators/registry.c
 * est_lookup, group suggest).
 *
 * eta:
 *   - replays: recorded runs of experiments/fig4-top.exp and
 *     tensor-convergence.exp (results/reference/progress/STUDY.trace, written by
 *     HARNESS_PROGRESS_TRACE: every mesh and cell with its vertices and seconds)
 *     go through the model, started from the study as "harness run" starts it
 *     (progress_start: planned vertices and each spec's prior); after the first,
 *     second and third cell the time left is within a factor of two of the true
 *     remaining time of the recording, and without the prior (prior_v = 0, the
 *     data alone) it is not, after the first cell;
 *   - the model's arithmetic on a made-up study: before the first cell the time
 *     left is NaN (the bar shows "--"); after cells that cost
 *     exactly a + b v CPU seconds each spec's rate is (b0 V0 + b v) / (V0 + v),
 *     and with half a core (wall = 2 CPU) the time left is twice the work left,
 *     to round-off;
 *     a planned vertex count is replaced by the real one; the time left is never
 *     negative and 0 at the end.
 * suggest: Levenshtein distance up to a third of the name (at least 2 edits):
 * "tangnet" suggests tangent, "cotan_mixd" and "cotan_muxod" cotan_mixed,
 * "stable_man" stable_mean, "cotan_mqqqq" (4 edits) nothing,
 * a normal-kind lookup suggests only normal estimators, and "xyz" suggests nothing. */
#include "hxtest.h"
#include "progress.h"

#include "../estimators/estimator.h"
#include "hx.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- replays of recorded runs ------------------------------------------------------ */

enum { MAXEV = 4096 };

typedef struct {
    char kind;       /* 'm' mesh, 'c' cell */
    int k;           /* cell: the spec */
    double v, planned, secs, cpu, elapsed;
} event;

static int read_trace(const char *path, event *ev, int *n, int *nsel, int *nmesh, double *vplan)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 0;
    char line[512];
    *n = 0;
    *nsel = *nmesh = 0;
    *vplan = 0;
    while (fgets(line, sizeof line, fp) && *n < MAXEV) {
        event e = {0};
        const char *h = strstr(line, "# progress trace of ");
        if (h) {
            const char *c = strchr(h, ',');
            if (c)
                sscanf(c, ", %d estimators, %d meshes, %lf planned", nsel, nmesh, vplan);
        } else if (sscanf(line, "mesh %lf %lf %lf %lf %lf", &e.v, &e.planned, &e.secs, &e.cpu, &e.elapsed) == 5) {
            e.kind = 'm';
            ev[(*n)++] = e;
        } else if (sscanf(line, "cell %d %lf %lf %lf %lf", &e.k, &e.v, &e.secs, &e.cpu, &e.elapsed) == 5) {
            e.kind = 'c';
            ev[(*n)++] = e;
        }
    }
    fclose(fp);
    return *n > 0 && *nsel > 0;
}

/* The ratios predicted / true after cells 1, 2, 3 into r[3] (prior weight pw;
 * < 0: the default).  0 when the trace or the study cannot be read.            */
static double range_lo, range_hi; /* predicted / true over the whole replay (> 0.5 s left) */

static int replay(const char *study, double pw, double *r)
{
    static event ev[MAXEV];
    char tp[256], ep[256];
    snprintf(tp, sizeof tp, "results/reference/progress/%s.trace", study);
    snprintf(ep, sizeof ep, "experiments/%s.exp", study);
    int n, nsel, nmesh;
    double vplan;
    static run_exp x;
    if (!read_trace(tp, ev, &n, &nsel, &nmesh, &vplan) || run_parse(ep, &x) != HX_OK)
        return 0;
    progress p;
    progress_start(&p, PROGRESS_NONE, stderr, &x, NULL);
    /* The recording is of this study as it stands (else: record it again). */
    CHECK(p.nsel == nsel && p.nmesh == nmesh);
    CHECK_CLOSE(p.vmesh, vplan, 1e-9);
    if (pw >= 0)
        p.prior_v = pw;
    double end = ev[n - 1].elapsed;
    int cells = 0;
    range_lo = HUGE_VAL;
    range_hi = 0;
    for (int i = 0; i < n; i++) {
        if (ev[i].kind == 'm') {
            progress_note_mesh(&p, ev[i].v, ev[i].planned, ev[i].secs, ev[i].cpu);
            continue;
        }
        progress_note_cell(&p, ev[i].k, ev[i].v, ev[i].secs, ev[i].cpu);
        double q = progress_model_left(&p) / (end - ev[i].elapsed);
        if (cells < 3)
            r[cells] = q;
        cells++;
        if (end - ev[i].elapsed > 0.5) {
            range_lo = fmin(range_lo, q);
            range_hi = fmax(range_hi, q);
        }
    }
    return cells >= 3;
}

static void test_replays(void)
{
    const char *studies[] = {"fig4-top", "tensor-convergence"};
    for (int s = 0; s < 2; s++) {
        double r[3] = {0, 0, 0}, r0[3] = {0, 0, 0};
        CHECK(replay(studies[s], -1.0, r));
        double lo = range_lo, hi = range_hi;
        for (int c = 0; c < 3; c++) {
            if (!(r[c] <= 2.0 && r[c] >= 0.5))
                fprintf(stderr, "  %s: after cell %d predicted / true = %.3g\n", studies[s], c + 1, r[c]);
            CHECK_LE(r[c], 2.0);
            CHECK_LE(0.5, r[c]);
        }
        /* The data alone (no prior): the first cells' start-up read as per-vertex
         * cost, far beyond a factor of two. */
        CHECK(replay(studies[s], 0.0, r0));
        CHECK(r0[0] > 2.0 || r0[0] < 0.5);
        if (getenv("HARNESS_ETA_SHOW")) /* the figures of the report */
            printf("  %s: predicted / true after cells 1 2 3: %.3f %.3f %.3f (whole run, > 0.5 s left: %.3f to "
                   "%.3f); without the prior: %.3f %.3f %.3f\n",
                   studies[s], r[0], r[1], r[2], lo, hi, r0[0], r0[1], r0[2]);
    }
}

/* ---- the arithmetic ------------------------------------------------------------------ */

enum { NE = 3, NMESH = 4 };

static void test_arithmetic(void)
{
    progress p;
    memset(&p, 0, sizeof p);
    const double v[NMESH] = {1000, 4000, 16000, 64000};
    double vall = 0;
    for (int i = 0; i < NMESH; i++)
        vall += v[i];
    const double b0[NE] = {1e-7, 2e-6, 5e-7}, b[NE] = {3e-7, 1e-6, 5e-7};
    progress_model_init(&p, NE, NMESH, vall + 10.0); /* the first mesh planned 10 vertices long */
    for (int k = 0; k < NE; k++)
        progress_model_prior(&p, k, b0[k]);
    CHECK(isnan(progress_model_left(&p)));
    progress_note_mesh(&p, v[0], v[0] + 10.0, 0.0, 0.0);
    CHECK_CLOSE(p.vmesh, vall, 1e-9);
    CHECK(isnan(progress_model_left(&p))); /* no cell yet: "--" */
    double want = 0, vdone = 0;
    for (int i = 0; i < NMESH; i++) {
        if (i > 0)
            progress_note_mesh(&p, v[i], v[i], 0.0, 0.0);
        vdone += v[i];
        for (int k = 0; k < NE; k++) {
            /* CPU seconds a + b v on a machine shared with one other job: half a
             * core, so twice the wall time */
            double c = p.startup + b[k] * v[i];
            progress_note_cell(&p, k, v[i], 2.0 * c, c);
            CHECK(progress_model_left(&p) >= 0.0);
            if (i == 0 && k == 0) {
                /* one cell: specs 1 and 2 are charged their priors exactly */
                double r0 = (b0[0] * p.prior_v + b[0] * v[0]) / (p.prior_v + v[0]);
                double w = p.startup * (NMESH - 1) + r0 * (vall - v[0]);
                for (int j = 1; j < NE; j++)
                    w += p.startup * NMESH + b0[j] * vall;
                w += p.mesh_rate * p.prior_v / (p.prior_v + v[0]) * (vall - v[0]);
                CHECK_CLOSE(progress_model_left(&p), 2.0 * w, 1e-12);
            }
        }
        want = 0;
        for (int k = 0; k < NE; k++) {
            double rk = (b0[k] * p.prior_v + b[k] * vdone) / (p.prior_v + vdone);
            want += p.startup * (NMESH - i - 1) + rk * (vall - vdone);
        }
        want += p.mesh_rate * p.prior_v / (p.prior_v + vdone) * (vall - vdone);
        want *= 2.0; /* the share: half a core */
        CHECK_CLOSE(progress_model_left(&p), want, 1e-12);
    }
    CHECK_CLOSE(progress_model_left(&p), 0.0, 1e-15);
    /* A spec given no prior rate gets the table's median plus one quantity. */
    CHECK_CLOSE(progress_prior_rate(NULL, 1), 266e-9 + PROGRESS_PER_QUANTITY, 1e-12);
    est_spec sp;
    CHECK(est_spec_parse("tangent@normal_max", "exact", &sp) == HX_OK);
    CHECK_CLOSE(progress_prior_rate(&sp, 2), (35 + 42) * 1e-9 + 2 * PROGRESS_PER_QUANTITY, 1e-12);
}

void test_eta(void)
{
    test_replays();
    test_arithmetic();
}

/* The message of est_lookup(name, kind) contains want (NULL: no hint at all). */
static void hint(const char *name, int kind, const char *want)
{
    const estimator *e = NULL;
    int old = hx_set_quiet(1);
    int rc = est_lookup(name, kind, &e);
    hx_set_quiet(old);
    CHECK(rc != HX_OK);
    const char *msg = hx_last_error();
    if (want) {
        char m[128];
        snprintf(m, sizeof m, "(did you mean %s?)", want);
        CHECK(strstr(msg, m) != NULL);
    } else {
        CHECK(strstr(msg, "did you mean") == NULL);
    }
}

void test_suggest(void)
{
    hint("tangnet", -1, "tangent");           /* a transposition: 2 edits */
    hint("cotan_mixd", -1, "cotan_mixed");    /* a deletion */
    hint("stable_man", -1, "stable_mean");    /* an insertion */
    hint("Tangent", -1, "tangent");           /* a substitution */
    hint("cotan_muxod", -1, "cotan_mixed");   /* two substitutions, within 11 / 3 */
    hint("cotan_mqqqq", -1, NULL);            /* four: beyond a third of the name */
    hint("normal_mx", EST_NORMAL, "normal_max");
    hint("tangentt", EST_NORMAL, NULL);       /* close to tangent, but not a normal estimator */
    hint("xyz", -1, NULL);
    hint("completely_unrelated_name", -1, NULL);
}
