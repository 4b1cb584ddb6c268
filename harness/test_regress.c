/* test_regress.c: the regression check against the frozen reference tables.
 *
 * results/reference/NAME.tsv is the table of the fast study experiments/NAME.exp as it
 * was when frozen (make freeze).  This test reruns each study in-process, builds its
 * table the way make does, and compares field by field: numbers must agree to a
 * relative 1e-6 (plus 1e-12 absolute), text exactly; the timing columns (seconds,
 * us_per_vertex, threads) are skipped.  A change that silently alters the science of
 * these studies fails here.  Run from the repository root (make test does).        */
#include "hx.h"
#include "hxtest.h"
#include "run.h"

#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define REGRESS_RTOL 1e-6
#define REGRESS_ATOL 1e-12

static int same_field(const char *a, const char *b)
{
    char *ea, *eb;
    double x = strtod(a, &ea), y = strtod(b, &eb);
    if (*a && *b && *ea == '\0' && *eb == '\0') {
        if (isnan(x) || isnan(y))
            return isnan(x) && isnan(y);
        return fabs(x - y) <= REGRESS_RTOL * fmax(fabs(x), fabs(y)) + REGRESS_ATOL;
    }
    return strcmp(a, b) == 0;
}

/* Compare table fp against reference path; report the first difference. */
static void compare(FILE *fp, const char *ref)
{
    FILE *rf = fopen(ref, "r");
    if (!rf) {
        hxt_fail_msg(__FILE__, __LINE__, "cannot open a reference table");
        return;
    }
    char la[8192], lb[8192], *fa[64], *fb[64], names[64][64];
    int skip[64] = {0}, map[64] = {0}, row = 0, ok = 1, ncol = 0, nfresh0 = 0;
    char msg[1024] = "";
    while (ok) {
        char *ga = fgets(la, sizeof la, fp), *gb = fgets(lb, sizeof lb, rf);
        while (ga && la[0] == '#') /* provenance and other comments */
            ga = fgets(la, sizeof la, fp);
        while (gb && lb[0] == '#')
            gb = fgets(lb, sizeof lb, rf);
        if (!ga || !gb) {
            if (ga || gb) {
                snprintf(msg, sizeof msg, "%s: %s has more rows than the fresh run (row %d)", ref,
                         gb ? "the reference" : "the fresh run", row);
                ok = 0;
            }
            break;
        }
        int na = run_split_tabs(la, fa, 64), nb = run_split_tabs(lb, fb, 64);
        if (row == 0) {
            /* Columns are matched by header name: the fresh table may have more
             * (new columns are appended, never shifting the reference's).      */
            ncol = nb;
            for (int c = 0; c < nb; c++) {
                skip[c] = strcmp(fb[c], "seconds") == 0 || strcmp(fb[c], "us_per_vertex") == 0 ||
                          strcmp(fb[c], "threads") == 0;
                map[c] = -1;
                snprintf(names[c], sizeof names[c], "%s", fb[c]);
                for (int d = 0; d < na; d++)
                    if (strcmp(fa[d], fb[c]) == 0)
                        map[c] = d;
                if (map[c] < 0) {
                    snprintf(msg, sizeof msg, "%s: column '%s' is missing from the fresh table", ref, fb[c]);
                    ok = 0;
                }
            }
        }
        if (ok && na < nfresh0) {
            snprintf(msg, sizeof msg, "%s: row %d has %d fields, the fresh header %d", ref, row, na, nfresh0);
            ok = 0;
        }
        if (row == 0)
            nfresh0 = na;
        if (nb != ncol) {
            snprintf(msg, sizeof msg, "%s: reference row %d has %d fields, its header %d", ref, row, nb, ncol);
            ok = 0;
        }
        for (int c = 0; c < nb && ok; c++)
            if (!skip[c] && !same_field(fa[map[c]], fb[c])) {
                snprintf(msg, sizeof msg, "%s: row %d (%s %s %s) column %s: fresh %s, reference %s "
                         "(beyond rel %g; rerun 'make freeze' only if the change is intended)",
                         ref, row, fb[0], nb > 1 ? fb[1] : "", nb > 2 ? fb[2] : "", names[c], fa[map[c]], fb[c],
                         REGRESS_RTOL);
                ok = 0;
            }
        row++;
    }
    (void) ncol;
    fclose(rf);
    if (ok && row < 2)
        snprintf(msg, sizeof msg, "%s: no rows", ref), ok = 0;
    if (ok)
        CHECK(ok);
    else
        hxt_fail_msg(__FILE__, __LINE__, msg);
}

void test_regress(void)
{
    glob_t g;
    if (glob("results/reference/*.tsv", 0, NULL, &g) != 0 || g.gl_pathc == 0) {
        hxt_fail_msg(__FILE__, __LINE__, "no results/reference/*.tsv (run bin/test from the repository root)");
        return;
    }
    for (size_t i = 0; i < g.gl_pathc; i++) {
        const char *ref = g.gl_pathv[i];
        const char *base = strrchr(ref, '/') + 1;
        char exp[512];
        snprintf(exp, sizeof exp, "experiments/%.*s.exp", (int) (strlen(base) - 4), base);
        run_exp x;
        if (run_parse(exp, &x) != HX_OK) {
            hxt_fail_msg(__FILE__, __LINE__, "a reference table has no parsable experiment");
            continue;
        }
        /* One cell per estimator, in the study's order, as make builds them: its
         * per-vertex store and CELL.time, then the table from the stores.       */
        char cells_buf[RUN_MAX][64], tpath[700];
        char *cells[RUN_MAX];
        int rc = HX_OK, ncell = 0;
        for (int k = 0; k < x.nspec && rc == HX_OK; k++) {
            snprintf(cells_buf[k], sizeof cells_buf[k], "/tmp/hx-regress-XXXXXX");
            int fd = mkstemp(cells_buf[k]);
            FILE *store = fd >= 0 ? fdopen(fd, "w+") : NULL;
            cells[ncell++] = cells_buf[k];
            snprintf(tpath, sizeof tpath, "%.60s.time", cells_buf[k]);
            FILE *tf = fopen(tpath, "w");
            run_cell_sinks ck = {store, tf, cells_buf[k]};
            rc = store && tf ? run_cell_mon(&x, x.spec_text[k], &ck, NULL) : HX_EIO;
            if (store)
                fclose(store);
            if (tf)
                fclose(tf);
        }
        FILE *table = tmpfile(), *side = tmpfile();
        if (rc == HX_OK)
            rc = run_table(&x, ncell, cells, table, side, NULL);
        CHECK(rc == HX_OK);
        if (rc == HX_OK) {
            rewind(table);
            compare(table, ref);
        }
        fclose(table);
        fclose(side);
        for (int k = 0; k < ncell; k++) {
            snprintf(tpath, sizeof tpath, "%.60s.time", cells_buf[k]);
            remove(cells[k]);
            remove(tpath);
        }
    }
    globfree(&g);
}
