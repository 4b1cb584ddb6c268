/* cmd_plot.c: "harness plot", the figures of result tables (and "study --plot"),
 * and the shared figure helpers of figure.h (styles, gnuplot, provenance footer).
 *
 *   harness plot TABLE [--stat rms|median|p99|max|all] [--x COLUMN] [--by COLUMNS]
 *                [--layout NAME] [--title TEXT] [--script FILE] -o FIG.png
 *
 * Reads a result table (columns looked up by header name, never by position:
 * estimator normals quantity and the statistic are required; surface rho sampler
 * noise sigma noise_power h seed nonfinite are used when present) or a histogram
 * table (bin_lo bin_hi count), writes a gnuplot program with the data inline and
 * runs gnuplot, which writes FIG.png (pngcairo) and FIG.pdf (pdfcairo, vector)
 * through out.h (temporaries renamed only when both are complete).
 *
 * Result tables: one log-log panel per value of the columns that vary besides the
 * x column and the curve keys (quantity, surface, rho, sampler, noise, sigma,
 * noise_power, h), times the statistics drawn (--stat all: rms, median, p99 and
 * max).  The columns that do not vary go to the subtitle.  In each panel:
 *   - one curve per (estimator, normals) (and --by columns): the pooled rows (seed
 *     "all") when the table has them, else the first seed, joined; the single
 *     seeds as small points of the same colour;
 *   - styles from fig_style_of (figure.h): stable across figures;
 *   - x range fitted to the data (a 10% margin on the log scale); h decreases to
 *     the right; y range to the data drawn, in whole decades; ticks at powers of
 *     ten written 10^k (with 2 and 5 x 10^k when the range spans less than two
 *     decades);
 *   - reference lines of slope 1 and 2 through the median of the curves at the
 *     largest x (on x = h and x = sigma: the orders of docs/studies.md);
 *   - round-off curves: a curve whose values in a panel all lie below 1e-9 while
 *     another curve of the panel exceeds 1e-6 would stretch the axis over many
 *     decades and flatten the others; it is left out of that panel and named in a
 *     note inside the panel with its range ("below the axis (round-off): NAME
 *     4.5e-15 .. 1.4e-12");
 *   - where a drawn point has non-finite vertices (column nonfinite > 0) their
 *     count is printed next to it in the curve's colour; a statistic that is
 *     itself not finite leaves its point out and is counted in the panel's note;
 *   - angles (quantities theta and normal, radians in the tables) in degrees;
 *     curvature errors in 1/length.
 * One legend for the whole figure, in a column to the right of the panels.
 * Histogram tables: one panel per (estimator, normals) curve, stacked, with the
 * same x and y ranges (counts summed over seeds), so no histogram hides another.
 * A footer names the table, the date and the table's first "# " comment line (its
 * provenance, when the table has one).
 *
 * Bad input (a missing column, a value that is not a number, no row to draw, an
 * output that is not .png) is one error line naming the table, line or column, exit
 * status 1, and no output is replaced.                                            */
#include "cmds.h"
#include "figure.h"

#include "../estimators/estimator.h"
#include "hx.h"
#include "num.h"
#include "out.h"
#include "run.h"

#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* ---- styles --------------------------------------------------------------------- */

/* The estimators of estimators/list.h when the palette was fixed (slots 0..26). */
const char *const fig_style_names[FIG_NFROZEN] = {
    "angle_defect_mixed", "angle_defect_voronoi", "cotan_mixed", "cotan_voronoi", "euler_fit", "gi_cubic",
    "iccm", "jet2", "jet3", "normal_angle", "normal_area", "normal_max", "normal_meancurv", "normal_uniform",
    "quadric", "rusinkiewicz", "stable_gauss", "stable_mean", "stable_tensor", "tangent", "tangent_beta",
    "tangent_gauss", "tangent_gauss_beta", "taubin", "taubin_quad", "taubin_quad_beta", "uniform"};

/* Colour of each slot, chosen so that estimators shown together contrast. */
const char *const fig_palette[FIG_NPALETTE] = {
    "#8c564b", "#bd9e39", "#d62728", "#ff7f0e", "#9467bd", "#17becf", "#7b4173", "#637939", "#bcbd22", "#e377c2",
    "#8c6d31", "#000000", "#6baed6", "#7f7f7f", "#393b79", "#a55194", "#e7969c", "#2ca02c", "#006d2c", "#1f77b4",
    "#843c39", "#6b6ecf", "#de9ed6", "#5254a3", "#ad494a", "#fdae6b", "#636363", "#9c9ede", "#b5cf6b", "#31a354"};

/* Open shapes first (overlapping curves stay visible), then crosses and stars. */
static const int fig_points[FIG_NPOINTS] = {6, 4, 8, 12, 10, 1, 2, 14, 3, 7};

/* name up to its parameter list: "jet3(rings=3)" -> "jet3" (into buf[cap]). */
static const char *base_name(const char *name, char *buf, size_t cap)
{
    size_t n = strcspn(name, "(@");
    if (n >= cap)
        n = cap - 1;
    memcpy(buf, name, n);
    buf[n] = '\0';
    return buf;
}

int fig_slot(const char *name)
{
    char b[EST_LABEL_MAX];
    base_name(name, b, sizeof b);
    for (int k = 0; k < FIG_NFROZEN; k++)
        if (strcmp(fig_style_names[k], b) == 0)
            return k;
    int extra = 0;
    for (const estimator *const *p = est_registry; *p; p++) {
        int frozen = 0;
        for (int k = 0; k < FIG_NFROZEN && !frozen; k++)
            frozen = strcmp(fig_style_names[k], (*p)->name) == 0;
        if (frozen)
            continue;
        if (strcmp((*p)->name, b) == 0)
            return FIG_NFROZEN + extra;
        extra++;
    }
    return -1;
}

void fig_style_of(const char *est, const char *normals, fig_style *s)
{
    int slot = fig_slot(est);
    s->slot = slot;
    int k = slot < 0 ? FIG_NPALETTE - 1 : slot;
    s->color = fig_palette[k % FIG_NPALETTE];
    s->pt = fig_points[k % FIG_NPOINTS];
    if (!normals || !*normals || strcmp(normals, "-") == 0) {
        s->dash = 0;
        snprintf(s->dt, sizeof s->dt, "solid");
    } else if (strcmp(normals, "exact") == 0) {
        s->dash = 1;
        snprintf(s->dt, sizeof s->dt, "(10,5)");
    } else {
        int ns = fig_slot(normals);
        ns = ns < 0 ? 0 : ns;
        s->dash = 2 + ns;
        /* A dash of 3 + 3 (slot % 6) units, then 1 + (slot / 6) % 3 dots, with gaps
         * of 3 units (slots 0..17) or 5 (18..35): 36 distinct patterns of at most
         * 8 elements (gnuplot's limit for a dash pattern).                      */
        int gap = ns / 18 % 2 ? 5 : 3;
        int n = snprintf(s->dt, sizeof s->dt, "(%d,%d", 3 + 3 * (ns % 6), gap);
        for (int d = 0; d < 1 + ns / 6 % 3; d++)
            n += snprintf(s->dt + n, sizeof s->dt - (size_t) n, ",1,%d", gap);
        snprintf(s->dt + n, sizeof s->dt - (size_t) n, ")");
    }
}

/* ---- gnuplot -------------------------------------------------------------------- */

void fig_quote(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '\n') {
            fputs("\\n", fp);
            continue;
        }
        if (*s == '"' || *s == '\\')
            fputc('\\', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

int fig_pdf_path(const char *cmd, const char *fig, char *pdf, size_t cap)
{
    size_t n = strlen(fig);
    if (n < 5 || strcmp(fig + n - 4, ".png") != 0)
        HX_ERROR(HX_EINVAL, "%s: -o '%s': the figure must be a .png path (the PDF goes next to it)", cmd, fig);
    if (n + 1 > cap)
        HX_ERROR(HX_EINVAL, "%s: -o '%s': path too long", cmd, fig);
    memcpy(pdf, fig, n - 4);
    memcpy(pdf + n - 4, ".pdf", 5);
    return HX_OK;
}

void fig_footer(const char *source, const char *table_comment, char *buf, size_t cap)
{
    char date[32];
    time_t t = time(NULL);
    struct tm tm;
    if (!localtime_r(&t, &tm) || !strftime(date, sizeof date, "%Y-%m-%d %H:%M", &tm))
        snprintf(date, sizeof date, "?");
    const char *c = table_comment ? table_comment : "";
    while (*c == '#' || *c == ' ')
        c++;
    snprintf(buf, cap, "%s, drawn %s%s%.200s", source, date, *c ? "; " : "", c);
}

int fig_finish(int rc, out_file *png, out_file *pdf, const char *what, const char *fig)
{
    struct stat sp, sd;
    if (!rc && (stat(png->tmp, &sp) != 0 || stat(pdf->tmp, &sd) != 0 || sp.st_size == 0 || sd.st_size == 0)) {
        HX_REPORT(HX_EIO, "%s: gnuplot wrote no figure to %s", what, fig);
        rc = HX_EIO;
    }
    out_file *os[2] = {png, pdf};
    if (rc)
        out_abort_all(os, 2);
    else if (out_commit_all(os, 2))
        rc = HX_EIO;
    return rc;
}

int fig_gnuplot(const char *script, const char *what)
{
    char errpath[] = "/tmp/harness-gnuplot-XXXXXX";
    int efd = mkstemp(errpath);
    if (efd < 0)
        HX_ERROR(HX_EIO, "%s: cannot create a temporary file: %s", what, strerror(errno));
    pid_t pid = fork();
    if (pid < 0) {
        close(efd);
        unlink(errpath);
        HX_ERROR(HX_EIO, "%s: cannot start gnuplot: %s", what, strerror(errno));
    }
    if (pid == 0) {
        int nul = open("/dev/null", O_RDWR);
        if (nul >= 0) {
            dup2(nul, 0);
            dup2(nul, 1);
        }
        dup2(efd, 2);
        execlp("gnuplot", "gnuplot", script, (char *) NULL);
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    char msg[512] = "";
    FILE *ef = fdopen(efd, "r");
    if (ef) {
        rewind(ef);
        /* The line that says what went wrong: gnuplot echoes the command and a
         * caret first, then '"FILE" line N: MESSAGE' (an echoed command can be
         * longer than line[], so only whole lines that begin with a quote count). */
        char line[512];
        int start = 1, found = 0;
        while (!found && fgets(line, sizeof line, ef)) {
            int whole = strchr(line, '\n') != NULL, first = start;
            start = whole;
            line[strcspn(line, "\n")] = '\0';
            if (first && line[0] == '"' && strstr(line, "\" line ")) {
                snprintf(msg, sizeof msg, "%s", line);
                found = 1;
            } else if (first && (strstr(line, "rror") || strstr(line, "annot") || !msg[0])) {
                snprintf(msg, sizeof msg, "%.200s", line);
            }
        }
        fclose(ef);
    } else {
        close(efd);
    }
    unlink(errpath);
    if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
        HX_ERROR(HX_EINVAL, "%s: gnuplot is not installed (Debian: apt-get install gnuplot-nox)", what);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        HX_ERROR(HX_EIO, "%s: gnuplot failed: %s", what, msg[0] ? msg : "no message");
    return HX_OK;
}

/* ---- the table ------------------------------------------------------------------ */

enum { ST_RMS, ST_MEDIAN, ST_P99, ST_MAX, ST_COUNT };
static const char *const st_names[ST_COUNT] = {"rms", "median", "p99", "max"};

/* Panel dimensions (besides x), in the order of panel titles. */
enum { D_QTY, D_SURF, D_RHO, D_SAMP, D_NOISE, D_SIGMA, D_POWER, D_H, D_COUNT };
static const char *const dim_cols[D_COUNT] = {"quantity", "surface", "rho", "sampler", "noise", "sigma",
                                              "noise_power", "h"};
static const char *const dim_names[D_COUNT] = {"", "on", "rho", "sampler", "noise", "sigma", "noise power", "h"};

typedef struct {
    int est, nrm;            /* string ids */
    int by;                  /* string id of the --by values joined, or -1 */
    int dim[D_COUNT];        /* string ids, -1 when the table has no such column */
    int seed;                /* string id */
    double x, v[ST_COUNT], nonfinite;
    int line;
} prow;

typedef struct {
    char **s;                /* interned strings */
    int ns, cap;
    prow *r;
    size_t nr, rcap;
    char comment[512];       /* first "# " line */
} ptable;

static int intern(ptable *t, const char *s)
{
    for (int k = 0; k < t->ns; k++)
        if (strcmp(t->s[k], s) == 0)
            return k;
    if (t->ns == t->cap) {
        int nc = t->cap ? 2 * t->cap : 64;
        char **ns = realloc(t->s, (size_t) nc * sizeof *ns);
        if (!ns)
            return -1;
        t->s = ns;
        t->cap = nc;
    }
    t->s[t->ns] = strdup(s);
    return t->s[t->ns] ? t->ns++ : -1;
}

static void ptable_free(ptable *t)
{
    for (int k = 0; k < t->ns; k++)
        free(t->s[k]);
    free(t->s);
    free(t->r);
    memset(t, 0, sizeof *t);
}

/* A table value: a number, or NaN for "nan", "-" and "" (a quantity a method does
 * not yield).  Anything else is an error naming the place.                        */
static int value(const char *name, int line, const char *col, const char *text, double *v)
{
    if (!*text || strcmp(text, "-") == 0 || strcmp(text, "nan") == 0 || strcmp(text, "-nan") == 0) {
        *v = (double) NAN;
        return HX_OK;
    }
    if (strcmp(text, "inf") == 0 || strcmp(text, "-inf") == 0) {
        *v = text[0] == '-' ? -HUGE_VAL : HUGE_VAL;
        return HX_OK;
    }
    if (num_double_q(text, -HUGE_VAL, HUGE_VAL, v))
        HX_ERROR(HX_EINVAL, "plot: %s:%d: column %s: '%s' is not a number", name, line, col, text);
    return HX_OK;
}

/* Histogram rows use v[0] = bin_lo, v[1] = bin_hi, v[2] = count, x unused. */
static int read_table(FILE *in, const char *name, const plot_opts *o, ptable *t, int *hist)
{
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    int ln = 0, rc = HX_OK, nf = 0;
    enum { MAXF = 128 };
    char *f[MAXF], *hdr = NULL;
    char *hf[MAXF];
    int nh = 0;
    int ce = -1, cn = -1, cx = -1, cs[ST_COUNT], cd[D_COUNT], cseed = -1, cnf = -1, cby[8], nby = 0;
    char byname[8][64];
    if (o->by && *o->by) {
        char tmp[512];
        snprintf(tmp, sizeof tmp, "%s", o->by);
        for (char *sv = NULL, *w = strtok_r(tmp, ",", &sv); w; w = strtok_r(NULL, ",", &sv)) {
            if (strcmp(w, "estimator") == 0 || strcmp(w, "normals") == 0)
                continue;
            if (nby == 8)
                HX_ERROR(HX_EINVAL, "plot: --by: at most 8 columns");
            snprintf(byname[nby++], sizeof byname[0], "%s", w);
        }
    }
    const char *xname = o->x ? o->x : "h";
    *hist = 0;
    while ((len = getline(&line, &cap, in)) > 0) {
        ln++;
        if (line[0] == '#') {
            if (!t->comment[0]) {
                snprintf(t->comment, sizeof t->comment, "%s", line);
                t->comment[strcspn(t->comment, "\n")] = '\0';
            }
            continue;
        }
        if (!hdr) {
            hdr = strdup(line);
            if (!hdr) {
                rc = HX_ENOMEM;
                break;
            }
            nh = run_split_tabs(hdr, hf, MAXF);
            ce = run_col(hf, nh, "estimator");
            cn = run_col(hf, nh, "normals");
            *hist = run_col(hf, nh, "bin_lo") >= 0;
            const char *need[3] = {"estimator", "normals", *hist ? "count" : xname};
            for (int k = 0; k < 3 && !rc; k++)
                if (run_col(hf, nh, need[k]) < 0) {
                    HX_REPORT(HX_EINVAL, "plot: %s: no column '%s' in the header line", name, need[k]);
                    rc = HX_EINVAL;
                }
            if (rc)
                break;
            if (*hist) {
                cs[0] = run_col(hf, nh, "bin_lo");
                cs[1] = run_col(hf, nh, "bin_hi");
                cs[2] = run_col(hf, nh, "count");
                cs[3] = -1;
                if (cs[1] < 0) {
                    HX_REPORT(HX_EINVAL, "plot: %s: histogram table without column 'bin_hi'", name);
                    rc = HX_EINVAL;
                    break;
                }
            } else {
                cx = run_col(hf, nh, xname);
                int any = 0;
                for (int s = 0; s < ST_COUNT; s++)
                    any += (cs[s] = run_col(hf, nh, st_names[s])) >= 0;
                if (!any) {
                    HX_REPORT(HX_EINVAL, "plot: %s: no statistic column (rms, median, p99, max)", name);
                    rc = HX_EINVAL;
                    break;
                }
            }
            for (int d = 0; d < D_COUNT; d++)
                cd[d] = strcmp(dim_cols[d], xname) == 0 ? -1 : run_col(hf, nh, dim_cols[d]);
            for (int b = 0; b < nby && !rc; b++) {
                if ((cby[b] = run_col(hf, nh, byname[b])) < 0) {
                    HX_REPORT(HX_EINVAL, "plot: --by: %s has no column '%s'", name, byname[b]);
                    rc = HX_EINVAL;
                }
                for (int d = 0; d < D_COUNT; d++)
                    if (cd[d] == cby[b])
                        cd[d] = -1;
            }
            if (rc)
                break;
            cseed = run_col(hf, nh, "seed");
            cnf = run_col(hf, nh, "nonfinite");
            continue;
        }
        if (line[0] == '\n' || line[0] == '\0')
            continue;
        nf = run_split_tabs(line, f, MAXF);
        if (nf != nh) {
            HX_REPORT(HX_EINVAL, "plot: %s:%d: %d fields, the header has %d", name, ln, nf, nh);
            rc = HX_EINVAL;
            break;
        }
        if (t->nr == t->rcap) {
            size_t nc = t->rcap ? 2 * t->rcap : 256;
            prow *nr = realloc(t->r, nc * sizeof *nr);
            if (!nr) {
                rc = HX_ENOMEM;
                break;
            }
            t->r = nr;
            t->rcap = nc;
        }
        prow *r = &t->r[t->nr];
        memset(r, 0, sizeof *r);
        r->line = ln;
        r->est = intern(t, f[ce]);
        r->nrm = intern(t, f[cn]);
        r->seed = intern(t, cseed >= 0 ? f[cseed] : "1");
        for (int d = 0; d < D_COUNT; d++)
            r->dim[d] = cd[d] >= 0 ? intern(t, f[cd[d]]) : -1;
        r->by = -1;
        if (nby) {
            char b[512] = "";
            for (int k = 0; k < nby; k++)
                snprintf(b + strlen(b), sizeof b - strlen(b), "%s%s=%s", k ? " " : "", byname[k], f[cby[k]]);
            r->by = intern(t, b);
        }
        for (int s = 0; s < ST_COUNT && !rc; s++)
            r->v[s] = (double) NAN;
        for (int s = 0; s < ST_COUNT && !rc; s++)
            if (cs[s] >= 0)
                rc = value(name, ln, hf[cs[s]], f[cs[s]], &r->v[s]);
        if (!rc && cx >= 0)
            rc = value(name, ln, xname, f[cx], &r->x);
        r->nonfinite = 0.0;
        if (!rc && cnf >= 0)
            rc = value(name, ln, "nonfinite", f[cnf], &r->nonfinite);
        if (rc)
            break;
        t->nr++;
    }
    if (!rc && ferror(in)) {
        HX_REPORT(HX_EIO, "plot: cannot read %s: %s", name, strerror(errno));
        rc = HX_EIO;
    }
    if (!rc && !hdr) {
        HX_REPORT(HX_EINVAL, "plot: %s: empty table (no header line)", name);
        rc = HX_EINVAL;
    }
    if (!rc && t->nr == 0) {
        HX_REPORT(HX_EINVAL, "plot: %s: the table has a header but no rows", name);
        rc = HX_EINVAL;
    }
    free(hdr);
    free(line);
    return rc;
}

/* ---- layout --------------------------------------------------------------------- */

typedef struct {
    int est, nrm, by;
    fig_style st;
    char label[256];
} pcurve;

typedef struct {
    int key[D_COUNT];        /* string ids of the panel dimensions */
    int stat;
} ppanel;

static int is_angle(const ptable *t, int qid)
{
    return qid >= 0 && (strcmp(t->s[qid], "theta") == 0 || strcmp(t->s[qid], "normal") == 0);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return x < y ? -1 : x > y;
}

/* Log ticks from lo to hi (lo < hi): every power of ten, written 10^k; with 2 and 5
 * x 10^k labelled as well when the range spans less than two decades; minor ticks
 * at the other integers times 10^k.                                              */
static void log_tics(FILE *fp, const char *axis, double lo, double hi)
{
    int k0 = (int) floor(log10(lo)) - 1, k1 = (int) ceil(log10(hi)) + 1;
    int few = log10(hi / lo) < 2.0;
    fprintf(fp, "set %stics (", axis);
    int first = 1;
    for (int k = k0; k <= k1; k++)
        for (int m = 1; m <= 9; m++) {
            double v = m * pow(10.0, k);
            if (v < lo * 0.999 || v > hi * 1.001)
                continue;
            int major = m == 1 || (few && (m == 2 || m == 5));
            if (major && m == 1)
                fprintf(fp, "%s'10^{%d}' %.6g 0", first ? "" : ", ", k, v);
            else if (major)
                fprintf(fp, "%s'%d{\\267}10^{%d}' %.6g 0", first ? "" : ", ", m, k, v);
            else
                fprintf(fp, "%s'' %.6g 1", first ? "" : ", ", v);
            first = 0;
        }
    fprintf(fp, ")\n");
}

/* Does panel pp contain row r? */
static int in_panel(const prow *r, const ppanel *pp)
{
    for (int d = 0; d < D_COUNT; d++)
        if (r->dim[d] != pp->key[d])
            return 0;
    return 1;
}

static int same_curve(const prow *r, const pcurve *c) { return r->est == c->est && r->nrm == c->nrm && r->by == c->by; }

static int cmp_row_x(const void *a, const void *b)
{
    const prow *p = *(const prow *const *) a, *q = *(const prow *const *) b;
    return p->x < q->x ? -1 : p->x > q->x;
}

/* Shared sizes (pixels at the PNG's scale; the PDF uses inches = pixels / 100). */
enum { PW = 520, PH = 390, LEGW = 330, TOPH = 80, FOOTH = 28 };

static void terminal(FILE *fp, int out, double w, double h, const char *png, const char *pdf)
{
    if (out == 0)
        fprintf(fp, "set terminal pngcairo enhanced size %d,%d font 'DejaVu Sans,10'\nset output ", (int) w, (int) h);
    else
        fprintf(fp, "set terminal pdfcairo enhanced size %.2fin,%.2fin font 'DejaVu Sans,7'\nset output ", w / 100.0,
                h / 100.0);
    fig_quote(fp, out == 0 ? png : pdf);
    fputc('\n', fp);
}

/* Line width and point size of curve c of nc: the first drawn is the widest, so
 * curves that coincide stay visible as nested lines and concentric markers.      */
static double curve_lw(int c, int nc) { return nc > 1 ? 3.0 - 1.8 * c / (nc - 1) : 2.0; }
static double curve_ps(int c, int nc) { return nc > 1 ? 1.7 - 0.9 * c / (nc - 1) : 1.1; }

/* The figure's title, subtitle and height in pixels (set by the emitters). */
static const char *g_title, *g_sub;
static double g_H;

/* The legend: an empty plot in the right column whose key lists every curve and
 * the decorations used.                                                          */
static void legend(FILE *fp, const pcurve *c, int nc, double x0, double w, int seeds, int refs, int nfnote,
                   const char *pt_note)
{
    /* Every entry must fit in the column: an entry is about 1.15 x 1.5 font
     * points high (markers capped at point size 1.2), so with many curves the
     * font shrinks (down to 5 points) rather than gnuplot dropping entries.     */
    int entries = nc + (seeds ? 1 : 0) + (refs ? 2 : 0) + (nfnote ? 2 : 0);
    for (const char *q = pt_note; q && *q; q++)
        entries += *q == '\n';
    entries += pt_note && *pt_note;
    double avail = g_H * (1.0 - (double) TOPH / 2000.0) - 40.0;
    double font = fmin(10.0, fmax(5.0, floor(avail / (entries * 1.15 * 1.5))));
    fprintf(fp, "unset logscale\nunset title\nunset label\nunset xlabel\nunset ylabel\nunset border\n"
                "unset xtics\nunset ytics\nunset mxtics\nunset mytics\nunset grid\nset xrange [0:1]\n"
                "set yrange [0:1]\nset origin %.5f,0.0\nset size %.5f,%.5f\nset lmargin 0\nset rmargin 0\n"
                "set tmargin 0\nset bmargin 0\n"
                "set key inside left top Left reverse noenhanced samplen 4 spacing 1.15 width 2 font ',%g'\n",
                x0, w, 1.0 - (double) TOPH / 2000.0, font);
    fprintf(fp, "plot ");
    for (int i = 0; i < nc; i++) {
        fprintf(fp, "%sNaN with linespoints lw %.2f ps %.2f pt %d dt %s lc rgb '%s' title ", i ? ", " : "",
                curve_lw(i, nc), fmin(1.2, curve_ps(i, nc)), c[i].st.pt, c[i].st.dt, c[i].st.color);
        fig_quote(fp, c[i].label);
    }
    if (seeds)
        fprintf(fp, ", NaN with points pt 7 ps 0.35 lc rgb '#555555' title 'single seeds (small points)'");
    if (refs)
        fprintf(fp, ", NaN with lines lw 1.2 dt (2,3) lc rgb '#444444' title 'slope 1'"
                    ", NaN with lines lw 1.2 dt (8,3,2,3) lc rgb '#888888' title 'slope 2'");
    /* Notes one key entry per line: a multi-line entry is centred on its sample
     * and would overlap the entry above.                                        */
    if (nfnote)
        fprintf(fp, ", NaN with points pt 0 title 'n at a point: n vertices with a'"
                    ", NaN with points pt 0 title '  non-finite estimate (left out)'");
    if (pt_note && *pt_note) {
        char note[512];
        snprintf(note, sizeof note, "%s", pt_note);
        for (char *sv = NULL, *ln = strtok_r(note, "\n", &sv); ln; ln = strtok_r(NULL, "\n", &sv)) {
            fprintf(fp, ", NaN with points pt 0 title ");
            fig_quote(fp, ln);
        }
    }
    fputc('\n', fp);
}

/* The figure's title, subtitle and footer (labels 9997..9999), set again after
 * every "unset label" of a panel.                                                */
static void footer(FILE *fp, const char *text)
{
    fprintf(fp, "set label 9999 ");
    fig_quote(fp, text);
    fprintf(fp, " at screen 0.005,0.012 left font ',7' textcolor rgb '#666666' noenhanced front\n");
    if (g_title && *g_title) {
        fprintf(fp, "set label 9998 ");
        fig_quote(fp, g_title);
        fprintf(fp, " at screen 0.5,%.5f center font ',13' noenhanced front\n", 1.0 - 24.0 / g_H);
    }
    if (g_sub && *g_sub) {
        fprintf(fp, "set label 9997 ");
        fig_quote(fp, g_sub);
        fprintf(fp, " at screen 0.5,%.5f center font ',10' noenhanced front\n", 1.0 - 48.0 / g_H);
    }
}

/* Fill label with the curve's name: estimator[@normals][ by-values]. */
static void curve_label(const ptable *t, pcurve *c)
{
    const char *n = t->s[c->nrm];
    snprintf(c->label, sizeof c->label, "%s%s%s%s%s", t->s[c->est], strcmp(n, "-") == 0 ? "" : "@",
             strcmp(n, "-") == 0 ? "" : n, c->by >= 0 ? " " : "", c->by >= 0 ? t->s[c->by] : "");
}

static int find_or_add_curve(const ptable *t, pcurve **c, int *nc, const prow *r)
{
    for (int i = 0; i < *nc; i++)
        if (same_curve(r, &(*c)[i]))
            return i;
    pcurve *n = realloc(*c, (size_t) (*nc + 1) * sizeof *n);
    if (!n)
        return -1;
    *c = n;
    pcurve *x = &n[*nc];
    x->est = r->est;
    x->nrm = r->nrm;
    x->by = r->by;
    fig_style_of(t->s[r->est], t->s[r->nrm], &x->st);
    curve_label(t, x);
    return (*nc)++;
}

/* ---- result tables -------------------------------------------------------------- */

static int emit_results(FILE *fp, const ptable *t, const plot_opts *o, const char *png, const char *pdf,
                        const char *foot)
{
    const char *xname = o->x ? o->x : "h";
    int xh = strcmp(xname, "h") == 0;
    int stats[ST_COUNT], nst = 0;
    const char *stat = o->stat ? o->stat : "rms";
    if (strcmp(stat, "all") == 0) {
        for (int s = 0; s < ST_COUNT; s++)
            stats[nst++] = s;
    } else {
        for (int s = 0; s < ST_COUNT; s++)
            if (strcmp(stat, st_names[s]) == 0)
                stats[nst++] = s;
        if (!nst)
            HX_ERROR(HX_EINVAL, "plot: --stat '%s': valid: rms median p99 max all", stat);
    }
    /* Seed of the lines: "all" when present, else the first seed. */
    int sall = -1;
    for (int k = 0; k < t->ns; k++)
        if (strcmp(t->s[k], "all") == 0)
            sall = k;
    int seed0 = -1;
    for (size_t i = 0; i < t->nr && seed0 < 0; i++)
        if (sall < 0 || t->r[i].seed == sall)
            seed0 = sall >= 0 ? sall : t->r[i].seed;
    /* Rows with a drawable x (x > 0 on a log axis); the others are counted. */
    size_t badx = 0;
    for (size_t i = 0; i < t->nr; i++)
        badx += !(t->r[i].x > 0.0 && isfinite(t->r[i].x));
    /* Panel keys (first appearance), which dimensions vary, curves. */
    ppanel *pk = NULL;
    int npk = 0;
    pcurve *cv = NULL;
    int ncv = 0, rc = HX_OK;
    for (size_t i = 0; i < t->nr && !rc; i++) {
        const prow *r = &t->r[i];
        int j = 0;
        ppanel key;
        memcpy(key.key, r->dim, sizeof key.key);
        key.stat = 0;
        while (j < npk && !in_panel(r, &pk[j]))
            j++;
        if (j == npk) {
            ppanel *n = realloc(pk, (size_t) (npk + 1) * sizeof *n);
            if (!n) {
                rc = HX_ENOMEM;
                break;
            }
            pk = n;
            pk[npk++] = key;
        }
        if (find_or_add_curve(t, &cv, &ncv, r) < 0)
            rc = HX_ENOMEM;
    }
    int varies[D_COUNT] = {0};
    for (int d = 0; d < D_COUNT; d++)
        for (int j = 1; j < npk; j++)
            varies[d] |= pk[j].key[d] != pk[0].key[d];
    int np = npk * nst;
    int ncol = np <= 1 ? 1 : np <= 4 ? 2 : np <= 9 ? 3 : 4;
    int nrow = (np + ncol - 1) / ncol;
    double W = ncol * PW + LEGW, H = nrow * PH + TOPH + FOOTH;
    prow **sel = rc ? NULL : malloc((t->nr + 1) * sizeof *sel);
    double *vals = rc ? NULL : malloc((t->nr + 1) * sizeof *vals);
    if (!rc && (!sel || !vals))
        rc = HX_ENOMEM;
    /* The subtitle: the dimensions that do not vary. */
    char sub[1024] = "";
    for (int d = 0; d < D_COUNT && !rc; d++) {
        if (varies[d] || pk[0].key[d] < 0 || d == D_QTY)
            continue;
        const char *v = t->s[pk[0].key[d]];
        if ((d == D_NOISE && strcmp(v, "none") == 0) || ((d == D_SIGMA || d == D_POWER) && !varies[D_NOISE] &&
                                                         pk[0].key[D_NOISE] >= 0 &&
                                                         strcmp(t->s[pk[0].key[D_NOISE]], "none") == 0))
            continue;
        snprintf(sub + strlen(sub), sizeof sub - strlen(sub), "%s%s %s", *sub ? ", " : "",
                 d == D_SURF ? "surface" : dim_names[d], v);
    }
    int any_seeds = 0, any_nf = 0;
    for (int out = 0; out < 2 && !rc; out++) {
        terminal(fp, out, W, H, png, pdf);
        fprintf(fp, "set multiplot\n");
        static char s2[1200];
        snprintf(s2, sizeof s2, "%s%s%s", nst == 1 ? st_names[stats[0]] : "", nst == 1 ? " error" : "",
                 *sub ? (nst == 1 ? "; " : "") : "");
        snprintf(s2 + strlen(s2), sizeof s2 - strlen(s2), "%s", sub);
        g_title = o->title;
        g_sub = s2;
        g_H = H;
        footer(fp, foot);
        for (int p = 0; p < np; p++) {
            const ppanel *pp = &pk[p / nst];
            int s = stats[p % nst];
            int angle = is_angle(t, pp->key[D_QTY]);
            double sc = angle ? 180.0 / HX_PI : 1.0;
            /* The panel's rows and ranges. */
            size_t n = 0;
            for (size_t i = 0; i < t->nr; i++)
                if (in_panel(&t->r[i], pp) && t->r[i].x > 0.0 && isfinite(t->r[i].x))
                    sel[n++] = &t->r[i];
            qsort(sel, n, sizeof *sel, cmp_row_x);
            /* Round-off curves of this panel. */
            double panel_hi = 0.0;
            for (size_t i = 0; i < n; i++)
                if (isfinite(sel[i]->v[s]))
                    panel_hi = fmax(panel_hi, sc * sel[i]->v[s]);
            char note[1024] = "";
            int clipped[512] = {0};
            for (int c = 0; c < ncv && c < 512; c++) {
                double lo = HUGE_VAL, hi = 0.0;
                int k = 0;
                for (size_t i = 0; i < n; i++)
                    if (same_curve(sel[i], &cv[c]) && isfinite(sel[i]->v[s]) && sel[i]->v[s] > 0.0) {
                        lo = fmin(lo, sc * sel[i]->v[s]);
                        hi = fmax(hi, sc * sel[i]->v[s]);
                        k++;
                    }
                if (k && hi < 1e-9 && panel_hi > 1e-6) {
                    clipped[c] = 1;
                    snprintf(note + strlen(note), sizeof note - strlen(note), "%s%s %.2g .. %.2g",
                             *note ? "\n" : "below the axis (round-off):\n", cv[c].label, lo, hi);
                }
            }
            double xlo = HUGE_VAL, xhi = 0.0, ylo = HUGE_VAL, yhi = 0.0;
            size_t nanstat = 0, zero = 0;
            for (size_t i = 0; i < n; i++) {
                int c = 0;
                while (c < ncv && !same_curve(sel[i], &cv[c]))
                    c++;
                if (c < 512 && clipped[c])
                    continue;
                if (sel[i]->seed != seed0 && sel[i]->seed == sall)
                    continue;
                double v = sc * sel[i]->v[s];
                if (!isfinite(v)) {
                    nanstat += sel[i]->seed == seed0;
                    continue;
                }
                if (v <= 0.0) {
                    zero += sel[i]->seed == seed0;
                    continue;
                }
                xlo = fmin(xlo, sel[i]->x);
                xhi = fmax(xhi, sel[i]->x);
                ylo = fmin(ylo, v);
                yhi = fmax(yhi, v);
            }
            if (nanstat)
                snprintf(note + strlen(note), sizeof note - strlen(note), "%s%zu points without a finite %s",
                         *note ? "\n" : "", nanstat, st_names[s]);
            if (zero)
                snprintf(note + strlen(note), sizeof note - strlen(note), "%s%zu points with %s = 0 (not on a log axis)",
                         *note ? "\n" : "", zero, st_names[s]);
            /* Panel position. */
            int pr = p / ncol, pc = p % ncol;
            fprintf(fp, "unset label\nunset arrow\n");
            footer(fp, foot);
            fprintf(fp, "set origin %.5f,%.5f\nset size %.5f,%.5f\n", pc * PW / W,
                    (FOOTH + (nrow - 1 - pr) * PH) / H, PW / W, PH / H);
            fprintf(fp, "set lmargin 10\nset rmargin 2\nset tmargin 2\nset bmargin 3.5\nunset key\n");
            char ptitle[512];
            snprintf(ptitle, sizeof ptitle, "%s%s%s", nst > 1 ? st_names[s] : "", nst > 1 ? " error of " : "",
                     pp->key[D_QTY] >= 0 ? t->s[pp->key[D_QTY]] : "");
            for (int d = 1; d < D_COUNT; d++)
                if (varies[d] && pp->key[d] >= 0)
                    snprintf(ptitle + strlen(ptitle), sizeof ptitle - strlen(ptitle), "%s%s %s", ", ",
                             dim_names[d], t->s[pp->key[d]]);
            fprintf(fp, "set title ");
            fig_quote(fp, ptitle);
            fprintf(fp, " noenhanced\n");
            char yl[256];
            snprintf(yl, sizeof yl, "%s error of %s (%s)", st_names[s],
                     pp->key[D_QTY] >= 0 ? t->s[pp->key[D_QTY]] : "?", angle ? "degrees" : "1/length");
            fprintf(fp, "set ylabel ");
            fig_quote(fp, yl);
            fprintf(fp, " noenhanced\nset xlabel ");
            fig_quote(fp, xh ? "h (grid side, parameter units; finer to the right)"
                         : strcmp(xname, "sigma") == 0 ? "sigma (noise standard deviation / h^noise_power)"
                                                        : xname);
            fprintf(fp, " noenhanced\nset logscale xy\nset border 3\nset grid xtics ytics mxtics mytics lc rgb '#e4e4e4'\n");
            if (!(yhi > 0.0)) {
                /* Nothing finite to draw in this panel: say so. */
                fprintf(fp, "unset logscale\nset xrange [0:1]\nset yrange [0:1]\nunset xtics\nunset ytics\n"
                            "set label 1 'no finite value' at graph 0.5,0.5 center\nplot NaN notitle\n");
                fprintf(fp, "set xtics\nset ytics\n");
                continue;
            }
            double f = pow(10.0, 0.04 * fmax(log10(xhi / xlo), 0.3));
            double x0 = xlo / f, x1 = xhi * f;
            double y0 = pow(10.0, floor(log10(ylo))), y1 = pow(10.0, ceil(log10(yhi)));
            if (y1 / y0 < 10.01)
                y1 = y0 * 10.0;
            /* h decreases to the right: the range is given high to low. */
            fprintf(fp, "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\n", xh ? x1 : x0, xh ? x0 : x1, y0, y1);
            log_tics(fp, "x", x0, x1);
            log_tics(fp, "y", y0, y1);
            if (*note) {
                /* gnuplot's cairo terminals put the first line of a multi-line
                 * label at its position: lift it by its height (lines of the
                 * 8-point font, in characters of the 10-point default) so that its
                 * last line sits at the anchor, inside the axes.                  */
                int nlines = 1;
                for (const char *q = note; *q; q++)
                    nlines += *q == '\n';
                fprintf(fp, "set label 2 ");
                fig_quote(fp, note);
                fprintf(fp, " at graph 0.02,0.04 left offset character 0,%.2f font ',8' textcolor rgb '#444444' "
                            "noenhanced front\n", 0.85 * (nlines - 1));
            }
            /* Data: per curve its line, then its seed points; every block starts
             * with an undefined point, because gnuplot merges empty blocks and
             * "index" would then count wrong.                                    */
            fprintf(fp, "$D%d << EOD\n", p);
            int nlab = 0;
            for (int c = 0; c < ncv; c++) {
                fprintf(fp, "NaN NaN\n");
                for (size_t i = 0; i < n; i++)
                    if (same_curve(sel[i], &cv[c]) && sel[i]->seed == seed0 && !(c < 512 && clipped[c]))
                        fprintf(fp, "%.9g %.9g\n", sel[i]->x, sc * sel[i]->v[s]);
                fprintf(fp, "\n\nNaN NaN\n");
                for (size_t i = 0; i < n; i++)
                    if (same_curve(sel[i], &cv[c]) && sel[i]->seed != seed0 && sel[i]->seed != sall &&
                        sall >= 0 && !(c < 512 && clipped[c])) {
                        fprintf(fp, "%.9g %.9g\n", sel[i]->x, sc * sel[i]->v[s]);
                        any_seeds = 1;
                    }
                fprintf(fp, "\n\n");
            }
            fprintf(fp, "EOD\n");
            /* Non-finite counts at their points. */
            for (int c = 0; c < ncv; c++)
                for (size_t i = 0; i < n; i++)
                    if (same_curve(sel[i], &cv[c]) && sel[i]->seed == seed0 && sel[i]->nonfinite > 0 &&
                        !(c < 512 && clipped[c]) && isfinite(sel[i]->v[s]) && sel[i]->v[s] > 0) {
                        fprintf(fp, "set label %d '%.0f' at %.9g,%.9g offset 0.6,0.5 font ',7' textcolor rgb '%s' front\n",
                                10 + nlab++, sel[i]->nonfinite, sel[i]->x, sc * sel[i]->v[s], cv[c].st.color);
                        any_nf = 1;
                    }
            /* Reference lines through the median of the curves at the largest x. */
            double xr = 0.0;
            for (size_t i = 0; i < n; i++)
                if (sel[i]->seed == seed0 && isfinite(sel[i]->v[s]) && sel[i]->v[s] > 0)
                    xr = fmax(xr, sel[i]->x);
            size_t nv = 0;
            for (size_t i = 0; i < n; i++) {
                int c = 0;
                while (c < ncv && !same_curve(sel[i], &cv[c]))
                    c++;
                if (sel[i]->seed == seed0 && sel[i]->x == xr && isfinite(sel[i]->v[s]) && sel[i]->v[s] > 0 &&
                    !(c < 512 && clipped[c]))
                    vals[nv++] = sc * sel[i]->v[s];
            }
            qsort(vals, nv, sizeof *vals, cmp_double);
            double yr = nv ? vals[(nv - 1) / 2] : 1.0;
            fprintf(fp, "plot ");
            for (int c = 0; c < ncv; c++)
                fprintf(fp, "%s$D%d index %d using 1:2 with linespoints lw %.2f ps %.2f pt %d dt %s lc rgb '%s' notitle, "
                            "$D%d index %d using 1:2 with points pt 7 ps 0.35 lc rgb '%s' notitle",
                        c ? ", " : "", p, 2 * c, curve_lw(c, ncv), curve_ps(c, ncv), cv[c].st.pt, cv[c].st.dt,
                        cv[c].st.color, p, 2 * c + 1, cv[c].st.color);
            fprintf(fp, ", [%.9g:%.9g] %.9g * x / %.9g with lines lw 1.2 dt (2,3) lc rgb '#444444' notitle", x0, x1,
                    yr, xr);
            fprintf(fp, ", [%.9g:%.9g] %.9g * (x / %.9g)**2 with lines lw 1.2 dt (8,3,2,3) lc rgb '#888888' notitle\n",
                    x0, x1, yr, xr);
            fprintf(fp, "unset label\n");
        }
        char ptn[128] = "";
        if (badx)
            snprintf(ptn, sizeof ptn, "%zu rows with %s <= 0 not drawn (log axis)", badx, xname);
        legend(fp, cv, ncv, ncol * PW / W, LEGW / W, any_seeds, 1, any_nf, ptn);
        fprintf(fp, "unset multiplot\nunset output\nreset\n");
    }
    free(sel);
    free(vals);
    free(pk);
    free(cv);
    return rc;
}

/* ---- histogram tables ----------------------------------------------------------- */

static int emit_hist(FILE *fp, const ptable *t, const plot_opts *o, const char *png, const char *pdf,
                     const char *foot)
{
    pcurve *cv = NULL;
    int ncv = 0;
    for (size_t i = 0; i < t->nr; i++)
        if (find_or_add_curve(t, &cv, &ncv, &t->r[i]) < 0) {
            free(cv);
            return HX_ENOMEM;
        }
    /* Bins of every curve (summed over seeds and rows with the same bin). */
    double xlo = HUGE_VAL, xhi = -HUGE_VAL, cmax = 0.0;
    double *sum = calloc(t->nr + 1, sizeof *sum);
    if (!sum) {
        free(cv);
        return HX_ENOMEM;
    }
    for (size_t i = 0; i < t->nr; i++) {
        const prow *r = &t->r[i];
        if (!isfinite(r->v[0]) || !isfinite(r->v[1]))
            continue;
        xlo = fmin(xlo, r->v[0]);
        xhi = fmax(xhi, r->v[1]);
        size_t j = 0;
        while (j < i && !(t->r[j].est == r->est && t->r[j].nrm == r->nrm && t->r[j].v[0] == r->v[0]))
            j++;
        sum[j] += isfinite(r->v[2]) ? r->v[2] : 0.0;
        cmax = fmax(cmax, sum[j]);
    }
    int qid = t->r[0].dim[D_QTY];
    const char *q = qid >= 0 ? t->s[qid] : "value";
    int angle = is_angle(t, qid);
    double H = ncv * 210.0 + TOPH + FOOTH + 40, W = 900 + LEGW;
    for (int out = 0; out < 2; out++) {
        terminal(fp, out, W, H, png, pdf);
        fprintf(fp, "set multiplot\n");
        g_title = o->title;
        g_sub = "counts summed over seeds; the outer bins count everything beyond them";
        g_H = H;
        footer(fp, foot);
        fprintf(fp, "set style fill solid 0.35 border\nset grid xtics ytics lc rgb '#e4e4e4'\nset border 3\n"
                    "set xtics nomirror\nset ytics nomirror\nunset key\n");
        fprintf(fp, "set xrange [%.9g:%.9g]\nset yrange [0:%.9g]\n", xlo, xhi, cmax * 1.08 + 1);
        for (int c = 0; c < ncv; c++) {
            double total = 0.0;
            for (size_t i = 0; i < t->nr; i++)
                if (same_curve(&t->r[i], &cv[c]))
                    total += sum[i];
            fprintf(fp, "set origin 0.0,%.5f\nset size %.5f,%.5f\nset lmargin 10\nset rmargin 2\nset tmargin 1.5\n"
                        "set bmargin %s\n",
                    (FOOTH + (ncv - 1 - c) * 210.0 + (c == ncv - 1 ? 0 : 40)) / H, 900 / W,
                    (c == ncv - 1 ? 250.0 : 210.0) / H, c == ncv - 1 ? "4" : "1");
            char tt[400];
            snprintf(tt, sizeof tt, "%s (%.0f vertices)", cv[c].label, total);
            fprintf(fp, "set title ");
            fig_quote(fp, tt);
            fprintf(fp, " noenhanced textcolor rgb '%s'\nset ylabel 'vertices'\n", cv[c].st.color);
            if (c == ncv - 1) {
                char xl[200];
                snprintf(xl, sizeof xl, "estimated %s (%s)", q, angle ? "radians" : "1/length");
                fprintf(fp, "set xlabel ");
                fig_quote(fp, xl);
                fprintf(fp, " noenhanced\nset format x '%%g'\n");
            } else {
                fprintf(fp, "unset xlabel\nset format x ''\n");
            }
            fprintf(fp, "$H%d << EOD\n", c);
            for (size_t i = 0; i < t->nr; i++)
                if (same_curve(&t->r[i], &cv[c]) && isfinite(t->r[i].v[0]) && isfinite(t->r[i].v[1])) {
                    size_t j = 0;
                    while (j < i && !(t->r[j].est == t->r[i].est && t->r[j].nrm == t->r[i].nrm &&
                                      t->r[j].v[0] == t->r[i].v[0]))
                        j++;
                    if (j == i)
                        fprintf(fp, "%.9g %.9g %.9g\n", t->r[i].v[0], t->r[i].v[1], sum[i]);
                }
            fprintf(fp, "EOD\n");
            fprintf(fp, "plot $H%d using (($1+$2)/2):3:($2-$1) with boxes lc rgb '%s' notitle\n", c, cv[c].st.color);
        }
        fprintf(fp, "unset title\nunset label\n");
        footer(fp, foot);
        legend(fp, cv, ncv, 900 / W, LEGW / W, 0, 0, 0, NULL);
        fprintf(fp, "unset multiplot\nunset output\nreset\n");
    }
    free(sum);
    free(cv);
    return HX_OK;
}

/* ---- the command ---------------------------------------------------------------- */

int plot_table_fp(FILE *in, const char *name, const char *fig, const plot_opts *o)
{
    char pdf[OUT_PATH_MAX];
    if (fig_pdf_path("plot", fig, pdf, sizeof pdf))
        return HX_EINVAL;
    ptable t = {0};
    int hist = 0, rc = read_table(in, name, o, &t, &hist);
    if (rc) {
        ptable_free(&t);
        return rc;
    }
    out_file op = {0}, od = {0};
    if (out_open(&op, fig)) {
        ptable_free(&t);
        return HX_EIO;
    }
    if (out_open(&od, pdf)) {
        out_abort(&op);
        ptable_free(&t);
        return HX_EIO;
    }
    if (op.kind != OUT_TEMP || od.kind != OUT_TEMP) {
        out_abort(&op);
        out_abort(&od);
        ptable_free(&t);
        HX_ERROR(HX_EINVAL, "plot: -o '%s': figures go to regular files (not standard output or a device)", fig);
    }
    char spath[OUT_PATH_MAX] = "/tmp/harness-plot-XXXXXX";
    FILE *fp = NULL;
    if (o->script) {
        snprintf(spath, sizeof spath, "%s", o->script);
        fp = fopen(spath, "w");
    } else {
        int fd = mkstemp(spath);
        fp = fd >= 0 ? fdopen(fd, "w") : NULL;
    }
    if (!fp) {
        HX_REPORT(HX_EIO, "plot: cannot write the gnuplot program %s: %s", spath, strerror(errno));
        rc = HX_EIO;
    } else {
        char foot[800];
        fig_footer(name, t.comment, foot, sizeof foot);
        fprintf(fp, "# gnuplot program written by harness plot from %s\n", name);
        rc = hist ? emit_hist(fp, &t, o, op.tmp, od.tmp, foot) : emit_results(fp, &t, o, op.tmp, od.tmp, foot);
        if (fclose(fp) != 0 && !rc) {
            HX_REPORT(HX_EIO, "plot: cannot write the gnuplot program %s: %s", spath, strerror(errno));
            rc = HX_EIO;
        }
        if (!rc)
            rc = fig_gnuplot(spath, "plot");
        if (!o->script)
            unlink(spath);
    }
    rc = fig_finish(rc, &op, &od, "plot", fig);
    ptable_free(&t);
    return rc;
}

static const char plot_help[] =
    "usage: harness plot TABLE [--stat rms|median|p99|max|all] [--x COLUMN] [--by COLUMNS]\n"
    "                    [--layout NAME] [--title TEXT] [--script FILE] -o FIG.png\n"
    "Draw a result table (or a histogram table) with gnuplot: FIG.png and the vector\n"
    "FIG.pdf next to it.  One log-log panel per quantity, surface, rho, sampler and\n"
    "noise of the table (those that vary), one curve per estimator and normal source,\n"
    "pooled rows as lines and single seeds as points, slope-1 and slope-2 reference\n"
    "lines, one legend, non-finite counts at the points where they occur; the style\n"
    "of an estimator is the same in every figure (harness/figure.h).\n"
    "  --stat     the statistic drawn (default rms); all: four panels per key\n"
    "  --x        the column on the x axis (default h; e.g. sigma)\n"
    "  --by       more columns whose values split curves (comma separated)\n"
    "  --layout   a study's plot key: convergence (= --stat all), panels (= rms),\n"
    "             panels-sigma (= --x sigma), histogram (drawn from a histogram table)\n"
    "  --title    the figure's title (default: the table's name)\n"
    "  --script   keep the gnuplot program in FILE (to edit a figure by hand)\n"
    "  -o         the PNG (required; must end in .png)\n";

int cmd_plot(int argc, char **argv)
{
    static const struct option opts[] = {{"stat", required_argument, 0, 's'},  {"x", required_argument, 0, 'X'},
                                         {"by", required_argument, 0, 'b'},    {"layout", required_argument, 0, 'l'},
                                         {"title", required_argument, 0, 't'}, {"script", required_argument, 0, 'S'},
                                         {"output", required_argument, 0, 'o'}, {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    plot_opts o = {0};
    const char *fig = NULL, *layout = NULL;
    int c;
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:", opts, NULL)) != -1) {
        switch (c) {
        case 's': o.stat = optarg; break;
        case 'X': o.x = optarg; break;
        case 'b': o.by = optarg; break;
        case 'l': layout = optarg; break;
        case 't': o.title = optarg; break;
        case 'S': o.script = optarg; break;
        case 'o': fig = optarg; break;
        case 'h': fputs(plot_help, stdout); return 0;
        case ':':
            fprintf(stderr, "harness: plot: option '%s' needs a value; see 'harness plot --help'\n", argv[optind - 1]);
            return 2;
        default:
            fprintf(stderr, "harness: plot: unknown option '%s'; see 'harness plot --help'\n", argv[optind - 1]);
            return 2;
        }
    }
    if (optind != argc - 1 || !fig) {
        fprintf(stderr, "harness: plot: give one TABLE and -o FIG.png; see 'harness plot --help'\n");
        return 2;
    }
    if (layout) {
        if (strcmp(layout, "convergence") == 0) {
            if (!o.stat)
                o.stat = "all";
        } else if (strcmp(layout, "panels-sigma") == 0) {
            if (!o.x)
                o.x = "sigma";
        } else if (strcmp(layout, "panels") != 0 && strcmp(layout, "histogram") != 0) {
            fprintf(stderr, "harness: plot: --layout '%s': valid: convergence panels panels-sigma histogram\n", layout);
            return 2;
        }
    }
    if (o.stat && strcmp(o.stat, "all") != 0 && strcmp(o.stat, "rms") != 0 && strcmp(o.stat, "median") != 0 &&
        strcmp(o.stat, "p99") != 0 && strcmp(o.stat, "max") != 0) {
        fprintf(stderr, "harness: plot: --stat '%s': valid: rms median p99 max all\n", o.stat);
        return 2;
    }
    const char *table = argv[optind];
    if (out_refuse_input("plot", "figure", fig, "table", table))
        return 1;
    if (!o.title)
        o.title = table;
    FILE *in = fopen(table, "r");
    if (!in) {
        HX_REPORT(HX_EIO, "plot: cannot open %s: %s", table, strerror(errno));
        return 1;
    }
    int rc = plot_table_fp(in, table, fig, &o);
    fclose(in);
    return rc ? 1 : 0;
}
