/* cmd_plan.c: harness plan -- make's view of the studies, from the harness's own
 * parser (run_parse), never from sed.
 *
 *   harness plan [-o FRAGMENT] [--results DIR] [--no-stamps] [--quiet] EXP...
 *   harness plan --name SPEC...
 *
 * For each study file it writes, to FRAGMENT (a make fragment; default standard
 * output, written atomically), per study STUDY (the file's base name):
 *   PLAN_EXPS += STUDY           and the lists PLAN_CELLS PLAN_TABLES PLAN_SIDES
 *                                PLAN_FIGURES PLAN_MESHFIGS PLAN_LONGTABS
 *                                PLAN_DUMPCELLS PLAN_STAMPS of all studies
 *   STUDY.exp STUDY.cells STUDY.table STUDY.angle (key angle_bins: TABLE-angle.tsv,
 *   else empty) STUDY.side (layout summary: TABLE-long.tsv,
 *   histogram: TABLE-stats.tsv) STUDY.longtab (the table of long rows, for
 *   "harness orders") STUDY.plot STUDY.figure STUDY.title (shell-quoted)
 *   STUDY.dump STUDY.dumpcell (the cells of the key dump's specs) STUDY.dumpvtx
 *   (their dumps) STUDY.dumpmesh (the mesh drawn, 1-based) STUDY.meshinfo
 *   (TABLE-mesh.tsv: that mesh's surface, sampler, h, vertices ..., for the
 *   report's caption) STUDY.meshfig STUDY.meshtitle STUDY.stamps
 * and the rules: one per cell, with its spec (target-specific CELL_ONLY, shell-
 * quoted; CELL_EXP, CELL_STUDY) and its exact prerequisites
 *     DIR/cells/STUDY/STEM.cell: DIR/cells/STUDY/STEM.key $(B)/estimators/EST.o
 *         [$(B)/estimators/NORMAL.o]  $(B)/surfaces/SURF.o ...
 *         $(B)/harness/samplers/SAMPLER.o ...  $(NUMERIC_CORE) | $(BIN)/harness
 *             $(cell_cmd)
 * (NORMAL when the normal source is an estimator; NUMERIC_CORE, cell_cmd,
 * table_cmd, figure_cmd, dump_cmd, meshfig_cmd and GP_LIB are the Makefile's); the table
 * (grouped with its side and angle tables) on the cells and
 * DIR/cells/STUDY/table.stamp; the
 * figure on the table, scripts/PLOT.gp, $(GP_LIB) and DIR/cells/STUDY/figure.stamp;
 * each dump (STEM.cell.vtx, dump_cmd, of mesh STUDY.dumpmesh) on its cell; the
 * mesh table (meshinfo_cmd) on the first dump cell; the mesh figure (one panel
 * per dump, meshfig_cmd) on the dumps, the mesh table, scripts/meshcolor.gp and
 * figure.stamp.
 *
 * Stamps (unless --no-stamps): small text files, each rewritten only when its
 * content changes, so its modification time moves only then and make reruns
 * exactly what a change of the study affects.
 *   STEM.key      of a cell: the keys that shape its meshes and numbers, as the
 *                 parser read them (values normalised: a comment, a comma for a
 *                 space or 0.30 for 0.3 changes nothing): the spec as written and
 *                 as resolved (estimator@normal source, so normals counts), the
 *                 surfaces with every shape parameter (params), the samplers with
 *                 every parameter (the sampler keys: diagonal, aspect, ...), the
 *                 sizes (h or grid), rho, seeds, noise, sigma, noise_power,
 *                 quantities, umbilic, histogram (estimates are stored only for
 *                 it) and the store format version (store.h).  Not title,
 *                 plot, layout, measure, angle_bins, dump, threads or the other
 *                 specs: a cell is a per-vertex store, and those are computed
 *                 from it.
 *   table.stamp   layout, measure, histogram, angle_bins, the list of specs (a
 *                 removed spec rebuilds the table) and the tables' column header
 *                 (run_header, table.c)
 *   figure.stamp  plot, title and dump (the vertex dump is "harness dump" of
 *                 the dump spec's cell: DIR/cells/STUDY/STEM.cell.vtx)
 * A key of the parser's table that this file does not know yet (added after it)
 * goes into every stamp of its study as written, so it can only rerun too much.
 *
 * Cell file names (STEM): a spec is written into a file name that is safe for make
 * and any file system: the bytes a-z 0-9 _ @ are kept, '.' and '-' too except as
 * the first byte, every other byte (capitals, '+' itself, ( ) , = | : ...) becomes
 * '+' and two lowercase hex digits ("jet(degree=4)@normal_max" ->
 * "jet+28degree+3d4+29@normal_max").  The mapping is one to one; a name longer
 * than 120 bytes is cut (at a whole character, at most 100 bytes) and ends with
 * "+h" and the 16 hex digits of the spec's 64-bit FNV-1a hash ('h' is no hex
 * digit, so no short name looks like it).  The spec itself is in STEM.key and in
 * the cell's rows; "harness run --only" takes the spec text, "harness plan --name
 * SPEC" prints the stem.  Study-level stamps end in ".stamp", which no cell file
 * does.
 *
 * A study name and file path must be make-safe ([A-Za-z0-9_.+-] and '/').       */
#include "cmds.h"

#include "dump.h"
#include "hx.h"
#include "out.h"
#include "run.h"
#include "store.h"

#include <errno.h>
#include <getopt.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { STEM_MAX = 120, STEM_CUT = 100 };

static const char plan_help[] =
    "usage: harness plan [-o FRAGMENT] [--results DIR] [--no-stamps] [--quiet] EXP...\n"
    "       harness plan --name SPEC...\n"
    "Write make's plan of the studies (a make fragment; the Makefile includes it as\n"
    "$(B)/plan.mk): per study its cells, each cell's file, spec and exact\n"
    "prerequisites, its table, side table, figure, dump and title, with rules for\n"
    "all of them; and per cell a key stamp DIR/cells/STUDY/SPEC.key holding the\n"
    "study keys that shape its numbers (plus table.stamp and figure.stamp per\n"
    "study), each rewritten only when its content changes.  harness/cmd_plan.c\n"
    "documents the fragment, the stamps and the cell file names.\n"
    "  -o FRAGMENT    the make fragment (default: standard output), written atomically\n"
    "  --results DIR  where tables, figures and cells go (default results)\n"
    "  --no-stamps    write the fragment only\n"
    "  --quiet        no summary line on stderr\n"
    "  --name SPEC... print the cell file name (without .cell) of each spec\n";

/* ---- small helpers ----------------------------------------------------------------- */

static int plan_usage(const char *fmt, const char *arg)
{
    char msg[300];
    snprintf(msg, sizeof msg, fmt, arg);
    HX_REPORT(HX_EINVAL, "plan: %s; see 'harness plan --help'", msg);
    return 2;
}

/* The cell file stem of spec (rule above); out has room for STEM_MAX + 1 bytes. */
static void cell_stem(const char *spec, char *out)
{
    size_t n = 0, cut = 0;
    int over = 0;
    for (const unsigned char *p = (const unsigned char *) spec; *p; p++) {
        char unit[4];
        int keep = (*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '_' || *p == '@' ||
                   ((*p == '.' || *p == '-') && p != (const unsigned char *) spec);
        if (keep) {
            unit[0] = (char) *p;
            unit[1] = '\0';
        } else {
            snprintf(unit, sizeof unit, "+%02x", *p);
        }
        size_t u = strlen(unit);
        if (n + u <= STEM_CUT)
            cut = n + u;
        if (n + u > STEM_MAX) {
            over = 1;
            break;
        }
        memcpy(out + n, unit, u);
        n += u;
    }
    if (over) {
        snprintf(out + cut, STEM_MAX + 1 - cut, "+h%016llx", hx_hash64(spec));
        return;
    }
    out[n] = '\0';
}

/* Shortest text that reads back as v. */
static void fmt_num(double v, char *buf, size_t cap)
{
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, cap, "%.*g", p, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* s as a make variable value: '$' doubled, '#' escaped. */
static void put_make(FILE *fp, const char *s)
{
    for (; *s; s++) {
        if (*s == '$')
            fputs("$$", fp);
        else if (*s == '#')
            fputs("\\#", fp);
        else
            fputc(*s, fp);
    }
}

/* s as one shell word in single quotes, then as a make value. */
static void put_shell(FILE *fp, const char *s)
{
    fputc('\'', fp);
    for (; *s; s++) {
        char one[2] = {*s, '\0'};
        put_make(fp, *s == '\'' ? "'\\''" : one);
    }
    fputc('\'', fp);
}

/* Make-safe name or path: [A-Za-z0-9_.+-/], not empty, no leading '-'. */
static int make_safe(const char *s)
{
    if (!*s || *s == '-')
        return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              strchr("_.+-/", *s)))
            return 0;
    return 1;
}

/* snprintf into a path buffer; HX_EINVAL when it does not fit. */
static int pathf(char *buf, size_t cap, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int pathf(char *buf, size_t cap, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, cap, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t) n >= cap)
        HX_ERROR(HX_EINVAL, "plan: path too long: %s...", buf);
    return HX_OK;
}

static int mkdir_p(const char *path)
{
    char buf[OUT_PATH_MAX];
    if (strlen(path) >= sizeof buf)
        HX_ERROR(HX_EINVAL, "plan: directory name too long: %s", path);
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                HX_ERROR(HX_EIO, "plan: cannot create directory %s: %s", buf, strerror(errno));
            *p = c;
            if (!c)
                break;
        }
    }
    return HX_OK;
}

/* Write text to path unless the file already holds exactly text; *changed counts
 * the files written.                                                              */
static int write_if_changed(const char *path, const char *text, size_t len, int *changed)
{
    FILE *fp = fopen(path, "rb");
    char *buf = fp ? malloc(len + 1) : NULL;
    if (fp) {
        size_t got = buf ? fread(buf, 1, len + 1, fp) : 0;
        int same = buf && got == len && memcmp(buf, text, len) == 0;
        fclose(fp);
        free(buf);
        if (same)
            return HX_OK;
    }
    out_file o;
    if (out_open(&o, path))
        return HX_EIO;
    if (fwrite(text, 1, len, o.fp) != len) {
        out_abort(&o);
        HX_ERROR(HX_EIO, "plan: cannot write %s", path);
    }
    if (out_commit(&o))
        return HX_EIO;
    (*changed)++;
    return HX_OK;
}

/* ---- what the stamps hold ------------------------------------------------------------ */

/* Every key of the parser's table (study_parse.c), known here; sampler keys are the
 * registered samplers' parameters.                                               */
static const char *const known_keys[] = {
    "surface", "params",      "sampler", "h",          "grid",    "rho",        "noise",
    "sigma",   "noise_power", "seeds",   "estimators", "normals", "quantities", "umbilic",
    "threads", "histogram",   "dump",    "layout",     "plot",    "title",      "measure",
    "angle_bins", NULL};

static int known_key(const char *k)
{
    for (int i = 0; known_keys[i]; i++)
        if (strcmp(known_keys[i], k) == 0)
            return 1;
    for (int s = 0; samp_registry[s]; s++)
        if (hx_param_index(samp_registry[s]->params, samp_registry[s]->nparam, k) >= 0)
            return 1;
    return 0;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r')
        s++;
    char *e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n'))
        *--e = '\0';
    return s;
}

/* The lines of keys this file does not know, "raw KEY = VALUE" (the file parsed
 * already, so every line is a comment, blank, or key = value).                   */
static int unknown_keys(const char *path, FILE *out)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "plan: cannot read %s: %s", path, strerror(errno));
    char line[4200];
    while (fgets(line, sizeof line, fp)) {
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *eq = strchr(line, '=');
        if (!eq)
            continue;
        *eq = '\0';
        char *k = trim(line), *v = trim(eq + 1);
        if (!known_key(k))
            fprintf(out, "raw %s = %s\n", k, v);
    }
    fclose(fp);
    return HX_OK;
}

static void put_list(FILE *fp, const char *key, const double *v, int n)
{
    char b[40];
    fprintf(fp, "%-11s =", key);
    for (int i = 0; i < n; i++) {
        fmt_num(v[i], b, sizeof b);
        fprintf(fp, " %s", b);
    }
    fputc('\n', fp);
}

/* The key stamp of spec i of x (see the header). */
static void cell_stamp(const run_exp *x, int i, const char *cell, const char *raw, FILE *fp)
{
    char b[40];
    fprintf(fp,
            "# key stamp of %s (harness plan, from %s):\n"
            "# the keys that shape the cell's numbers; make reruns it when this file changes.\n",
            cell, x->path);
    fprintf(fp, "%-11s = %s\n%-11s = %s\n", "spec", x->spec_text[i], "estimator", x->spec[i].label);
    for (int s = 0; s < x->nsurf; s++) {
        fprintf(fp, "%-11s = %s", "surface", x->surf[s]->name);
        for (int k = 0; k < x->surf[s]->npar; k++) {
            fmt_num(x->par[s][k], b, sizeof b);
            fprintf(fp, " %s=%s", x->surf[s]->par_names[k], b);
        }
        fputc('\n', fp);
    }
    for (int m = 0; m < x->nsamp; m++) {
        const sampler *sm = x->samplers[m];
        fprintf(fp, "%-11s = %s", "sampler", sm->name);
        for (int k = 0; k < sm->nparam; k++) {
            char v[64];
            if (sm->params[k].type == HX_PARAM_ENUM)
                hx_param_format(&sm->params[k], x->samp_p[m][k], v, sizeof v);
            else
                fmt_num(x->samp_p[m][k], v, sizeof v);
            fprintf(fp, " %s=%s", sm->params[k].name, v);
        }
        fputc('\n', fp);
    }
    fprintf(fp, "%-11s =", "size");
    for (int s = 0; s < x->nsize; s++) {
        if (x->nu[s]) {
            fprintf(fp, " %dx%d", x->nu[s], x->nv[s]);
        } else {
            fmt_num(x->h[s], b, sizeof b);
            fprintf(fp, " h=%s", b);
        }
    }
    fputc('\n', fp);
    put_list(fp, "rho", x->rho, x->nrho);
    fprintf(fp, "%-11s =", "seeds");
    for (int s = 0; s < x->nseed; s++)
        fprintf(fp, " %lu", x->seed[s]);
    fprintf(fp, "\n%-11s = %s\n", "noise", samp_noise_name(x->noise));
    put_list(fp, "sigma", x->sigma, x->nsigma);
    put_list(fp, "noise_power", x->power, x->npower);
    fprintf(fp, "%-11s =", "quantities");
    if (!x->quantities)
        fputs(" all", fp);
    for (int q = 0; q < Q_COUNT; q++)
        if (x->quantities & (1u << q))
            fprintf(fp, " %s", run_quantity_name(q));
    fmt_num(x->umbilic, b, sizeof b);
    fprintf(fp, "\n%-11s = %s\n", "umbilic", b);
    if (x->hist_bins) {   /* estimates are stored for histograms */
        char lo[40], hi[40];
        fmt_num(x->hist_lo, lo, sizeof lo);
        fmt_num(x->hist_hi, hi, sizeof hi);
        fprintf(fp, "%-11s = %s %s %d\n", "histogram", lo, hi, x->hist_bins);
    } else {
        fprintf(fp, "%-11s = none\n", "histogram");
    }
    fprintf(fp, "%-11s = %u", "store", STORE_VERSION);
    fprintf(fp, "\n%s", raw);
}

/* ---- one study --------------------------------------------------------------------- */

typedef struct {
    const char *results;
    int stamps;
    int changed; /* stamps rewritten */
    int ncell;
} plan_ctx;

/* Text of a memstream (NUL-terminated), or NULL after a report. */
static char *mem_text(FILE *fp, char **buf)
{
    if (fflush(fp) != 0 || ferror(fp)) {
        fclose(fp);
        free(*buf);
        *buf = NULL;
        HX_REPORT(HX_ENOMEM, "plan: out of memory");
        return NULL;
    }
    fclose(fp);
    return *buf;
}

static int stamp(plan_ctx *pc, const char *path, void (*fill)(FILE *, const void *, const char *),
                 const void *arg, const char *raw)
{
    if (!pc->stamps)
        return HX_OK;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp)
        HX_ERROR(HX_ENOMEM, "plan: out of memory");
    fill(fp, arg, raw);
    if (!mem_text(fp, &buf))
        return HX_ENOMEM;
    int rc = write_if_changed(path, buf, len, &pc->changed);
    free(buf);
    return rc;
}

typedef struct {
    const run_exp *x;
    int i;
    const char *cell;
} cell_arg;

static void fill_cell(FILE *fp, const void *arg, const char *raw)
{
    const cell_arg *a = arg;
    cell_stamp(a->x, a->i, a->cell, raw, fp);
}

static void fill_table(FILE *fp, const void *arg, const char *raw)
{
    const run_exp *x = arg;
    static const char *const layouts[] = {"long", "summary", "histogram"};
    fprintf(fp, "# table stamp of %s (harness plan): the table is rebuilt when this changes.\n", x->path);
    fprintf(fp, "layout = %s\nmeasure = %s\nspecs  =", layouts[x->layout], run_measure_name(x->measure));
    for (int i = 0; i < x->nspec; i++)
        fprintf(fp, " %s", x->spec_text[i]);
    char b[40];
    if (x->hist_bins) {
        char lo[40], hi[40];
        fmt_num(x->hist_lo, lo, sizeof lo);
        fmt_num(x->hist_hi, hi, sizeof hi);
        fprintf(fp, "\nhistogram = %s %s %d", lo, hi, x->hist_bins);
    }
    if (x->angle_bins) {
        char lo[40];
        fmt_num(x->angle_lo, lo, sizeof lo);
        fmt_num(x->angle_hi, b, sizeof b);
        fprintf(fp, "\nangle_bins = %s %s %d", lo, b, x->angle_bins);
    }
    fprintf(fp, "\ncolumns = ");
    for (const char *h = run_header; *h; h++)
        fputc(*h == '\t' ? ' ' : *h, fp);
    fprintf(fp, "\n%s", raw);
}

static void fill_figure(FILE *fp, const void *arg, const char *raw)
{
    const run_exp *x = arg;
    fprintf(fp, "# figure stamp of %s (harness plan): the figures are redrawn when this changes.\n", x->path);
    fprintf(fp, "plot  = %s\ntitle = %s\ndump  = %s\n%s", x->plot, x->title, x->dump, raw);
}

static int plan_study(plan_ctx *pc, const run_exp *x, FILE *mk)
{
    const char *S = x->name, *R = pc->results;
    char dir[OUT_PATH_MAX], path[OUT_PATH_MAX], cell[OUT_PATH_MAX], table[OUT_PATH_MAX], sidet[OUT_PATH_MAX];
    char anglet[OUT_PATH_MAX];
    static const char *const side[] = {"", "-long", "-stats"};
    if (pathf(dir, sizeof dir, "%s/cells/%s", R, S) || pathf(table, sizeof table, "%s/%s.tsv", R, S) ||
        pathf(sidet, sizeof sidet, "%s/%s%s.tsv", R, S, side[x->layout]) ||
        pathf(anglet, sizeof anglet, "%s/%s-angle.tsv", R, S))
        return HX_EINVAL;
    if (pc->stamps && mkdir_p(dir))
        return HX_EIO;

    char *raw = NULL;
    size_t rawlen = 0;
    FILE *rf = open_memstream(&raw, &rawlen);
    if (!rf)
        HX_ERROR(HX_ENOMEM, "plan: out of memory");
    if (unknown_keys(x->path, rf)) {
        fclose(rf);
        free(raw);
        return HX_EIO;
    }
    if (!mem_text(rf, &raw))
        return HX_ENOMEM;

    int didx[DUMP_MAXSPEC], ndump = 0;
    uint32_t dmesh = 1;
    if (dump_spec_list(x, x->path, didx, &ndump, &dmesh)) {
        free(raw);
        return HX_EINVAL;
    }

    fprintf(mk, "\n# ---- study %s: %s\nPLAN_EXPS += %s\n%s.exp := %s\n%s.cells :=", S, x->path, S, S,
            x->path, S);
    char stems[RUN_MAX][STEM_MAX + 1];
    for (int i = 0; i < x->nspec; i++) {
        cell_stem(x->spec_text[i], stems[i]);
        for (int j = 0; j < i; j++)
            if (strcmp(stems[i], stems[j]) == 0) {
                free(raw);
                HX_ERROR(HX_EINVAL, "plan: %s: specs '%s' and '%s' have the same cell file name %s", x->path,
                         x->spec_text[j], x->spec_text[i], stems[i]);
            }
        fprintf(mk, " %s/%s.cell", dir, stems[i]);
    }
    fprintf(mk, "\n%s.table := %s\n%s.side := %s\n%s.longtab := %s\n", S, table, S, x->layout ? sidet : "", S,
            x->layout ? sidet : table);
    fprintf(mk, "%s.angle := %s\n", S, x->angle_bins ? anglet : "");
    fprintf(mk, "%s.plot := %s\n%s.figure :=", S, x->plot, S);
    if (x->plot[0])
        fprintf(mk, " %s/%s.png", R, S);
    fprintf(mk, "\n%s.title := ", S);
    put_shell(mk, x->title);
    fprintf(mk, "\n%s.dump := ", S);
    put_make(mk, x->dump);
    fprintf(mk, "\n%s.dumpcell :=", S);
    for (int k = 0; k < ndump; k++)
        fprintf(mk, " %s/%s.cell", dir, stems[didx[k]]);
    fprintf(mk, "\n%s.dumpvtx :=", S);
    for (int k = 0; k < ndump; k++)
        fprintf(mk, " %s/%s.cell.vtx", dir, stems[didx[k]]);
    fprintf(mk, "\n%s.dumpmesh := %u\n%s.meshinfo := ", S, dmesh, S);
    if (ndump)
        fprintf(mk, "%s/%s-mesh.tsv", R, S);
    fprintf(mk, "\n%s.meshfig := ", S);
    if (ndump)
        fprintf(mk, "%s/%s-mesh.png", R, S);
    fprintf(mk, "\n%s.meshtitle := ", S);
    if (ndump)
        put_shell(mk, x->title);
    fprintf(mk, "\n%s.stamps :=", S);
    for (int i = 0; i < x->nspec; i++)
        fprintf(mk, " %s/%s.key", dir, stems[i]);
    fprintf(mk, " %s/table.stamp %s/figure.stamp\n", dir, dir);
    fprintf(mk,
            "PLAN_CELLS += $(%s.cells)\nPLAN_TABLES += $(%s.table)\nPLAN_SIDES += $(%s.side) $(%s.angle)\n"
            "PLAN_LONGTABS += $(%s.longtab)\nPLAN_FIGURES += $(%s.figure)\nPLAN_MESHFIGS += $(%s.meshfig)\n"
            "PLAN_DUMPCELLS += $(%s.dumpcell)\nPLAN_STAMPS += $(%s.stamps)\n",
            S, S, S, S, S, S, S, S, S);

    /* The cells. */
    int rc = HX_OK;
    for (int i = 0; i < x->nspec && !rc; i++) {
        const est_spec *sp = &x->spec[i];
        if (pathf(cell, sizeof cell, "%s/%s.cell", dir, stems[i]) ||
            pathf(path, sizeof path, "%s/%s.key", dir, stems[i])) {
            rc = HX_EINVAL;
            break;
        }
        fprintf(mk,
                "%s: private CELL_EXP := %s\n%s: private CELL_STUDY := %s\n%s: private CELL_ONLY := ", cell,
                x->path, cell, S, cell);
        put_shell(mk, x->spec_text[i]);
        fprintf(mk, "\n%s: %s/%s.key $(B)/estimators/%s.o", cell, dir, stems[i], sp->e->name);
        if (sp->normal)
            fprintf(mk, " $(B)/estimators/%s.o", sp->normal->name);
        for (int s = 0; s < x->nsurf; s++)
            fprintf(mk, " $(B)/surfaces/%s.o", x->surf[s]->name);
        for (int m = 0; m < x->nsamp; m++)
            fprintf(mk, " $(B)/harness/samplers/%s.o", x->samplers[m]->name);
        fprintf(mk, " $(NUMERIC_CORE) | $(BIN)/harness\n\t$(cell_cmd)\n");
        cell_arg a = {x, i, cell};
        rc = stamp(pc, path, fill_cell, &a, raw);
        pc->ncell++;
    }

    /* Table (grouped with its side table), figure, mesh figure. */
    if (!rc) {
        fprintf(mk, "%s", table);
        if (x->layout)
            fprintf(mk, " %s", sidet);
        if (x->angle_bins)
            fprintf(mk, " %s", anglet);
        fprintf(mk, "%s", x->layout || x->angle_bins ? " &:" : ":");
        fprintf(mk, " $(%s.cells) %s/table.stamp | $(BIN)/harness\n\t$(call table_cmd,%s)\n", S, dir, S);
        if (x->plot[0])
            fprintf(mk, "%s/%s.png: %s scripts/%s.gp $(GP_LIB) %s/figure.stamp\n\t$(call figure_cmd,%s)\n", R,
                    S, table, x->plot, dir, S);
        for (int k = 0; k < ndump; k++)
            fprintf(mk, "%s/%s.cell.vtx: %s/%s.cell %s/figure.stamp | $(BIN)/harness\n\t$(call dump_cmd,%s)\n",
                    dir, stems[didx[k]], dir, stems[didx[k]], dir, S);
        if (ndump)
            fprintf(mk,
                    "%s/%s-mesh.tsv: %s/%s.cell %s/figure.stamp | $(BIN)/harness\n\t$(call meshinfo_cmd,%s)\n"
                    "%s/%s-mesh.png: $(%s.dumpvtx) %s/%s-mesh.tsv scripts/meshcolor.gp %s/figure.stamp\n"
                    "\t$(call meshfig_cmd,%s)\n",
                    R, S, dir, stems[didx[0]], dir, S, R, S, S, R, S, dir, S);
        rc =
            pathf(path, sizeof path, "%s/table.stamp", dir) ? HX_EINVAL : stamp(pc, path, fill_table, x, raw);
    }
    if (!rc) {
        rc = pathf(path, sizeof path, "%s/figure.stamp", dir) ? HX_EINVAL
                                                              : stamp(pc, path, fill_figure, x, raw);
    }
    free(raw);
    return rc;
}

/* ---- the command ------------------------------------------------------------------- */

int cmd_plan(int argc, char **argv)
{
    static const struct option opts[] = {{"output", required_argument, 0, 'o'},
                                         {"results", required_argument, 0, 'r'},
                                         {"no-stamps", no_argument, 0, 'n'},
                                         {"name", no_argument, 0, 'N'},
                                         {"quiet", no_argument, 0, 'q'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *output = "-";
    plan_ctx pc = {"results", 1, 0, 0};
    int names = 0, quiet = 0, c;
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:qh", opts, NULL)) != -1) {
        switch (c) {
        case 'o': output = optarg; break;
        case 'r': pc.results = optarg; break;
        case 'n': pc.stamps = 0; break;
        case 'N': names = 1; break;
        case 'q': quiet = 1; break;
        case 'h': fputs(plan_help, stdout); return 0;
        case ':': return plan_usage("option '%s' needs a value", argv[optind - 1]);
        default: return plan_usage("unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind >= argc)
        return plan_usage("%s", names ? "give at least one spec" : "give at least one experiment file");
    if (names) {
        for (int i = optind; i < argc; i++) {
            char stem[STEM_MAX + 1];
            cell_stem(argv[i], stem);
            printf("%s\n", stem);
        }
        return 0;
    }
    if (!make_safe(pc.results))
        return plan_usage("--results: '%s' is not a make-safe directory name [A-Za-z0-9_.+-/]", pc.results);

    /* Every study parsed (and checked) before anything is written. */
    int n = argc - optind;
    run_exp *xs = calloc((size_t) n, sizeof *xs);
    if (!xs) {
        HX_REPORT(HX_ENOMEM, "plan: out of memory");
        return 1;
    }
    int rc = 0;
    for (int i = 0; i < n && !rc; i++) {
        const char *p = argv[optind + i];
        if (!make_safe(p)) {
            HX_REPORT(HX_EINVAL, "plan: '%s' is not a make-safe file name [A-Za-z0-9_.+-/]", p);
            rc = 1;
        } else if (run_parse(p, &xs[i])) {
            rc = 1;
        } else {
            for (int j = 0; j < i && !rc; j++)
                if (strcmp(xs[j].name, xs[i].name) == 0) {
                    HX_REPORT(HX_EINVAL, "plan: %s and %s are both study '%s'", xs[j].path, p, xs[i].name);
                    rc = 1;
                }
        }
    }
    out_file o;
    if (!rc && out_refuse_input("plan", "-o", output, "the experiment file", argv[optind]))
        rc = 1;
    if (!rc && out_open(&o, output))
        rc = 1;
    if (!rc) {
        fprintf(o.fp,
                "# plan.mk: make's plan of the studies, written by 'harness plan' (harness/cmd_plan.c)\n"
                "# from the harness's own parser; the Makefile includes it.  Do not edit.\n"
                "PLAN_EXPS :=\nPLAN_CELLS :=\nPLAN_TABLES :=\nPLAN_SIDES :=\nPLAN_LONGTABS :=\n"
                "PLAN_FIGURES :=\nPLAN_MESHFIGS :=\nPLAN_DUMPCELLS :=\nPLAN_STAMPS :=\n");
        for (int i = 0; i < n && !rc; i++)
            if (plan_study(&pc, &xs[i], o.fp))
                rc = 1;
        if (rc)
            out_abort(&o);
        else if (out_commit(&o))
            rc = 1;
    }
    if (!rc && !quiet)
        fprintf(stderr, "plan: %d stud%s, %d cells, %d stamp%s rewritten%s\n", n, n == 1 ? "y" : "ies",
                pc.ncell, pc.changed, pc.changed == 1 ? "" : "s", pc.stamps ? "" : " (--no-stamps)");
    free(xs);
    return rc;
}
