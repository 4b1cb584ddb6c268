/* test_progress.c: the progress bar's cost model (progress.h, group eta) and
 * the "did you mean" hint of an unknown estimator name (estimators/registry.c
 * est_lookup, group suggest).
 *
 * eta: a made-up study of 4 estimators x 5 sizes x 2 seeds whose cells cost
 * exactly a + b_k v seconds (a start-up a per cell, a rate b_k per estimator; the
 * sizes grow 4x, as halving h does) and whose meshes cost a_m + b_m v:
 *   - after the first mesh (every estimator run once, on the smallest mesh) the
 *     time left is within a factor of two of the truth, and so it is after the
 *     very first cell when the estimators cost alike (the start-up is 60% of
 *     every first cell: the old rule, the latest cell's time per vertex, charged
 *     it as per-vertex work and was 2.5x high; the model's prior, half of the
 *     first size's time is start-up, is within 2x for start-ups up to 75%);
 *   - once every estimator has run on two sizes the model has the exact line, so
 *     the time left is the truth to round-off;
 *   - an estimator that has not run yet is charged the others' mean cost, and the
 *     time left is never negative and reaches 0 at the end.
 * suggest: Levenshtein distance up to a third of the name (at least 2 edits):
 * "tangnet" suggests tangent, "cotan_mixd" and "cotan_muxod" cotan_mixed,
 * "stable_man" stable_mean, "cotan_mqqqq" (4 edits) nothing,
 * a normal-kind lookup suggests only normal estimators, and "xyz" suggests nothing. */
#include "hxtest.h"
#include "progress.h"

#include "../estimators/estimator.h"
#include "hx.h"

#include <math.h>
#include <string.h>

enum { NE = 4, NS = 5, NSEED = 2 };

static const double rate[NE] = {2e-7, 1e-6, 5e-6, 3e-6}; /* b_k, seconds per vertex */
/* Start-ups 1.5x the work on the first mesh: 60% of the first cells' time. */
#define STARTUP(b) (1.5 * (b) * 768.0)
static const double make_b = 4e-6, make_a = STARTUP(4e-6); /* mesh making */

static double verts(int si) { return 768.0 * pow(4.0, si); }
static double cell_cost(int k, int si) { return STARTUP(rate[k]) + rate[k] * verts(si); }

/* The true seconds left after the first done_cells cells (and the meshes they need). */
static double truth_left(int done_cells)
{
    double left = 0.0;
    int c = 0;
    for (int si = 0; si < NS; si++)
        for (int sd = 0; sd < NSEED; sd++) {
            if (c >= done_cells)
                left += make_a + make_b * verts(si);
            for (int k = 0; k < NE; k++, c++)
                if (c >= done_cells)
                    left += cell_cost(k, si);
        }
    return left;
}

static void test_model(void)
{
    progress p;
    memset(&p, 0, sizeof p);
    double vall = 0.0;
    for (int si = 0; si < NS; si++)
        vall += NSEED * verts(si);
    /* The first mesh planned 10 vertices short: the real count replaces it. */
    progress_model_init(&p, NE, NS * NSEED, vall - 10.0);
    CHECK(isnan(progress_model_left(&p)));
    int c = 0, exact_from = 2 * NSEED * NE; /* every estimator has 2 sizes */
    double worst_exact = 0.0;
    for (int si = 0; si < NS; si++)
        for (int sd = 0; sd < NSEED; sd++) {
            progress_note_mesh(&p, verts(si), verts(si) - (c == 0 ? 10.0 : 0.0), make_a + make_b * verts(si));
            for (int k = 0; k < NE; k++) {
                progress_note_cell(&p, k, verts(si), cell_cost(k, si));
                c++;
                double got = progress_model_left(&p), want = truth_left(c);
                CHECK(got >= 0.0);
                if (c == NE) {
                    /* The first mesh done, every estimator seen once: within 2x. */
                    CHECK_LE(got / want, 2.0);
                    CHECK_LE(want / got, 2.0);
                }
                if (c >= exact_from && want > 0.0)
                    worst_exact = fmax(worst_exact, fabs(got - want) / want);
            }
        }
    CHECK_LE(worst_exact, 1e-9);
    CHECK_CLOSE(progress_model_left(&p), 0.0, 1e-12);
    CHECK_CLOSE(p.vmesh, vall, 1e-12);
}

/* After the very first cell, when the estimators cost alike (nothing can know
 * that an estimator not yet run is dearer): within 2x.                        */
static void test_first_cell(void)
{
    progress p;
    memset(&p, 0, sizeof p);
    double vall = 0.0, b = 2e-6, truth = 0.0;
    for (int si = 0; si < NS; si++)
        for (int sd = 0; sd < NSEED; sd++) {
            vall += verts(si);
            truth += make_a + make_b * verts(si) + NE * (STARTUP(b) + b * verts(si));
        }
    progress_model_init(&p, NE, NS * NSEED, vall);
    progress_note_mesh(&p, verts(0), verts(0), make_a + make_b * verts(0));
    progress_note_cell(&p, 0, verts(0), STARTUP(b) + b * verts(0));
    double want = truth - (make_a + make_b * verts(0)) - (STARTUP(b) + b * verts(0));
    double got = progress_model_left(&p);
    CHECK_LE(got / want, 2.0);
    CHECK_LE(want / got, 2.0);
}

void test_eta(void)
{
    test_model();
    test_first_cell();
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
