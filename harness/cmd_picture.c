/* cmd_picture.c: "harness picture", a triangle mesh shaded and coloured by one
 * value per vertex, drawn by gnuplot 5.4 (pm3d faces with lighting, depth sorted)
 * to FIG.png and the vector FIG.pdf, written through out.h.
 *
 *   harness picture MESH.ply --color PROP [--truth PROP] [--view ROT_X,ROT_Z]
 *                   [--clip P] [--title TEXT] [--script FILE] -o FIG.png
 *   harness picture DUMP.vtx [...] -o FIG.png
 *
 * MESH.ply is any PLY mesh with per-vertex scalar properties (harness eval writes
 * PREFIX_Q, harness export the truth H K k1 k2 ...): the colour is PROP, or with
 * --truth the error PROP - TRUTH.  DUMP.vtx is a study's vertex dump (key dump:
 * per face its corners "x y z error interior", as a, b, c, c); there the colour is
 * the error at interior vertices.  Colour scale:
 *   - errors and values of both signs: a diverging palette (blue - white - red)
 *     symmetric about 0, limited at the P-th percentile of |value| (default 99),
 *   - values of one sign: a sequential palette from the (100 - P)-th to the P-th
 *     percentile,
 * values beyond the limits take the end colours, and the colour bar (with numbers)
 * says so.  A face with a corner without a finite value (a boundary vertex of a
 * dump, a NaN estimate) is grey, and the subtitle counts those vertices.  A face
 * gets the mean of its corners' values.  The view is gnuplot's "set view ROT_X,
 * ROT_Z" (default 55,35) with equal axes.                                          */
#include "cmds.h"
#include "figure.h"

#include "hx.h"
#include "mesh.h"
#include "meshio.h"
#include "num.h"
#include "out.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The picture's input: triangles with a value per corner. */
typedef struct {
    double *x;        /* 9 per face: corners a b c */
    double *v;        /* 3 per face */
    size_t nf;
    size_t nvert;     /* vertices of the mesh (or corners of the dump) */
    size_t novalue;   /* vertices without a finite value */
    char what[256];   /* what the colour is */
    char label[256];  /* a dump's spec ("" for a PLY) */
    char meshd[256];  /* a dump's mesh: "torus rho 0 h 0.1 seed 1" ("" for a PLY) */
    char unit[32];    /* the error's unit ("" when not known) */
} picture;

/* The unit of quantity q's error (docs/metrics.md): curvatures 1/length, K
 * 1/length^2, the direction and the normal radians.                             */
static const char *quantity_unit(const char *q)
{
    if (strcmp(q, "K") == 0)
        return "1/length^2";
    if (strcmp(q, "theta") == 0 || strcmp(q, "normal") == 0)
        return "rad";
    if (strcmp(q, "H") == 0 || strcmp(q, "k1") == 0 || strcmp(q, "k2") == 0)
        return "1/length";
    return "";
}

static void picture_free(picture *p)
{
    free(p->x);
    free(p->v);
    memset(p, 0, sizeof *p);
}

static int ends_with(const char *s, const char *suf)
{
    size_t n = strlen(s), k = strlen(suf);
    return n >= k && strcasecmp(s + n - k, suf) == 0;
}

/* A study's vertex dump: header "# ...: x y z error_Q interior ...", then per face
 * four lines (a b c c) of "x y z error interior", blank lines between.           */
static int read_dump(const char *path, picture *p)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "picture: cannot open %s: %s", path, strerror(errno));
    char *line = NULL;
    size_t cap = 0, n = 0, acap = 0;
    long ln = 0;
    int rc = HX_OK, k = 0;
    double cx[12], cv[4];
    snprintf(p->what, sizeof p->what, "error");
    while (getline(&line, &cap, fp) > 0 && !rc) {
        ln++;
        if (line[0] == '#') {
            const char *e = strstr(line, "error_");
            if (e) {
                char q[32];
                if (sscanf(e + 6, "%31s", q) == 1) {
                    snprintf(p->what, sizeof p->what, "error of %s (estimate - truth)", q);
                    snprintf(p->unit, sizeof p->unit, "%s", quantity_unit(q));
                }
            }
            /* "# STUDY LABEL SURFACE ...": the spec is the second word */
            char st[256], lab[256], md[256];
            if (ln == 1 && sscanf(line, "# %255s %255s %255[^:]", st, lab, md) == 3) {
                snprintf(p->label, sizeof p->label, "%s", lab);
                snprintf(p->meshd, sizeof p->meshd, "%s", md);
            }
            continue;
        }
        if (strspn(line, " \t\r\n") == strlen(line))
            continue;
        char *f[5], *sv = NULL;
        int nfld = 0;
        for (char *w = strtok_r(line, " \t\r\n", &sv); w && nfld < 5; w = strtok_r(NULL, " \t\r\n", &sv))
            f[nfld++] = w;
        if (nfld != 5) {
            HX_REPORT(HX_EINVAL, "picture: %s:%ld: expected 'x y z error interior'", path, ln);
            rc = HX_EINVAL;
            break;
        }
        for (int j = 0; j < 3 && !rc; j++)
            if (num_double_q(f[j], -HUGE_VAL, HUGE_VAL, &cx[3 * k + j]) && strcmp(f[j], "0") != 0) {
                HX_REPORT(HX_EINVAL, "picture: %s:%ld: '%s' is not a coordinate", path, ln, f[j]);
                rc = HX_EINVAL;
            }
        double e;
        if (!rc && num_double_q(f[3], -HUGE_VAL, HUGE_VAL, &e))
            e = (double) NAN;  /* nan: the estimator is undefined there */
        cv[k] = strcmp(f[4], "1") == 0 ? e : (double) NAN;
        if (++k == 4) {
            k = 0;
            if (n == acap) {
                acap = acap ? 2 * acap : 4096;
                double *nx = realloc(p->x, acap * 9 * sizeof *nx), *nv = nx ? realloc(p->v, acap * 3 * sizeof *nv) : NULL;
                if (nx)
                    p->x = nx;
                if (!nx || !nv) {
                    rc = HX_ENOMEM;
                    HX_REPORT(rc, "picture: out of memory reading %s", path);
                    break;
                }
                p->v = nv;
            }
            memcpy(p->x + 9 * n, cx, 9 * sizeof *cx);
            memcpy(p->v + 3 * n, cv, 3 * sizeof *cv);
            n++;
        }
    }
    free(line);
    fclose(fp);
    if (!rc && (n == 0 || k != 0)) {
        HX_REPORT(HX_EINVAL, "picture: %s: %s", path, n == 0 ? "no faces" : "the last face is incomplete");
        rc = HX_EINVAL;
    }
    p->nf = n;
    p->nvert = 3 * n;
    for (size_t i = 0; i < 3 * n; i++)
        p->novalue += !isfinite(p->v[i]);
    return rc;
}

static int read_ply(const char *path, const char *color, const char *truth, picture *p)
{
    const char *names[2] = {color, truth};
    double *vals[2] = {NULL, NULL};
    mesh *m = NULL;
    int nn = truth ? 2 : 1;
    if (meshio_read_vprops(path, &m, nn, names, vals))
        return HX_EINVAL;
    for (int k = 0; k < nn; k++)
        if (!vals[k]) {
            free(vals[0]);
            free(vals[1]);
            mesh_free(m);
            HX_ERROR(HX_EINVAL, "picture: %s has no vertex property '%s' (eval writes PREFIX_Q, export H K k1 k2)",
                     path, names[k]);
        }
    p->nf = m->nf;
    p->nvert = m->nv;
    p->x = hx_alloc(9 * m->nf, sizeof *p->x, "picture");
    p->v = hx_alloc(3 * m->nf, sizeof *p->v, "picture");
    int rc = p->x && p->v ? HX_OK : HX_ENOMEM;
    for (size_t f = 0; f < m->nf && !rc; f++)
        for (int c = 0; c < 3; c++) {
            size_t i = (size_t) m->f[3 * f + c];
            memcpy(p->x + 9 * f + 3 * c, m->x + 3 * i, 3 * sizeof(double));
            p->v[3 * f + c] = truth ? vals[0][i] - vals[1][i] : vals[0][i];
        }
    for (size_t i = 0; i < m->nv && !rc; i++)
        p->novalue += !isfinite(truth ? vals[0][i] - vals[1][i] : vals[0][i]);
    if (truth)
        snprintf(p->what, sizeof p->what, "error %s - %s", color, truth);
    else
        snprintf(p->what, sizeof p->what, "%s", color);
    free(vals[0]);
    free(vals[1]);
    mesh_free(m);
    return rc;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return x < y ? -1 : x > y;
}

static const char picture_help[] =
    "usage: harness picture MESH.ply --color PROP [--truth PROP] [--view ROT_X,ROT_Z]\n"
    "                       [--clip P] [--title TEXT] [--script FILE] -o FIG.png\n"
    "       harness picture DUMP.vtx [DUMP.vtx ...] [options] -o FIG.png\n"
    "Draw a mesh shaded and coloured by a vertex property (gnuplot; FIG.png and the\n"
    "vector FIG.pdf), with a colour bar with numbers.  PROP is a scalar vertex\n"
    "property of the PLY (eval writes PREFIX_Q, e.g. jet3_H; export writes the\n"
    "truth H K k1 k2); with --truth the colour is the error PROP - TRUTH.  A study's\n"
    "vertex dump (.vtx, key dump) is coloured by its error.  Faces with a vertex\n"
    "without a finite value are grey.  Several inputs (at most 4) are drawn side by\n"
    "side from the same view on one colour scale (one colour bar, limits from all\n"
    "panels' values), each panel titled by its spec (a dump's) or file name.\n"
    "  --view     gnuplot view angles in degrees (default 55,35)\n"
    "  --clip     colour limits at the P-th percentile of |value| (default 99; 100:\n"
    "             the full range)\n"
    "  --title    the title (default: the file's name)\n"
    "  --script   keep the gnuplot program in FILE\n";

enum { PIC_MAX = 4 };

/* One panel's data blocks $T<k> (coloured faces, values clamped to [lo, hi]) and
 * $G<k> (grey faces); returns the number of grey faces.                         */
static size_t write_blocks(FILE *fp, const picture *p, int k, double lo, double hi)
{
    fprintf(fp, "$T%d << EOD\n", k);
    size_t ngrey = 0;
    for (size_t f = 0; f < p->nf; f++) {
        const double *v = p->v + 3 * f;
        if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2])) {
            ngrey++;
            continue;
        }
        const double *x = p->x + 9 * f;
        double m = (v[0] + v[1] + v[2]) / 3.0;
        m = m > hi ? hi : m < lo ? lo : m;
        fprintf(fp, "%.7g %.7g %.7g %.7g\n%.7g %.7g %.7g %.7g\n\n%.7g %.7g %.7g %.7g\n%.7g %.7g %.7g %.7g\n\n\n",
                x[0], x[1], x[2], m, x[3], x[4], x[5], m, x[6], x[7], x[8], m, x[6], x[7], x[8], m);
    }
    fprintf(fp, "EOD\n$G%d << EOD\n", k);
    for (size_t f = 0; f < p->nf; f++) {
        const double *v = p->v + 3 * f, *x = p->x + 9 * f;
        if (isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]))
            continue;
        fprintf(fp, "%.7g %.7g %.7g 0\n%.7g %.7g %.7g 0\n\n%.7g %.7g %.7g 0\n%.7g %.7g %.7g 0\n\n\n", x[0], x[1],
                x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[6], x[7], x[8]);
    }
    fprintf(fp, "EOD\n");
    return ngrey;
}

int cmd_picture(int argc, char **argv)
{
    static const struct option opts[] = {{"color", required_argument, 0, 'c'}, {"truth", required_argument, 0, 'T'},
                                         {"view", required_argument, 0, 'v'},  {"clip", required_argument, 0, 'C'},
                                         {"title", required_argument, 0, 't'}, {"script", required_argument, 0, 'S'},
                                         {"output", required_argument, 0, 'o'}, {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *color = NULL, *truth = NULL, *view = "55,35", *title = NULL, *script = NULL, *fig = NULL;
    double clip = 99.0;
    int c;
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:", opts, NULL)) != -1) {
        switch (c) {
        case 'c': color = optarg; break;
        case 'T': truth = optarg; break;
        case 'v': view = optarg; break;
        case 'C':
            if (num_double("picture: --clip", optarg, 50.0, 100.0, &clip))
                return 1;
            break;
        case 't': title = optarg; break;
        case 'S': script = optarg; break;
        case 'o': fig = optarg; break;
        case 'h': fputs(picture_help, stdout); return 0;
        case ':':
            fprintf(stderr, "harness: picture: option '%s' needs a value; see 'harness picture --help'\n",
                    argv[optind - 1]);
            return 2;
        default:
            fprintf(stderr, "harness: picture: unknown option '%s'; see 'harness picture --help'\n", argv[optind - 1]);
            return 2;
        }
    }
    int np = argc - optind;
    if (np < 1 || !fig) {
        fprintf(stderr, "harness: picture: give one MESH.ply (or DUMP.vtx) and -o FIG.png; see 'harness picture --help'\n");
        return 2;
    }
    if (np > PIC_MAX) {
        HX_REPORT(HX_EINVAL, "picture: %d inputs; at most %d panels", np, PIC_MAX);
        return 2;
    }
    const char *const *in = (const char *const *) argv + optind;
    int ndump = 0;
    for (int k = 0; k < np; k++)
        ndump += ends_with(in[k], ".vtx");
    if (ndump < np && !color) {
        fprintf(stderr, "harness: picture: --color PROP is required for a mesh file\n");
        return 2;
    }
    double rx, rz;
    {
        char a[64], *comma;
        snprintf(a, sizeof a, "%s", view);
        comma = strchr(a, ',');
        if (!comma) {
            fprintf(stderr, "harness: picture: --view '%s': give ROT_X,ROT_Z in degrees, e.g. 55,35\n", view);
            return 2;
        }
        *comma = '\0';
        if (num_double("picture: --view rot_x", a, 0.0, 180.0, &rx) ||
            num_double("picture: --view rot_z", comma + 1, 0.0, 360.0, &rz))
            return 1;
    }
    char pdf[OUT_PATH_MAX];
    if (fig_pdf_path("picture", fig, pdf, sizeof pdf))
        return 1;
    for (int k = 0; k < np; k++)
        if (out_refuse_input("picture", "figure", fig, "mesh", in[k]))
            return 1;
    picture p[PIC_MAX];
    memset(p, 0, sizeof p);
    int rc = HX_OK;
    size_t nall = 0;
    for (int k = 0; k < np && !rc; k++) {
        rc = ends_with(in[k], ".vtx") ? read_dump(in[k], &p[k]) : read_ply(in[k], color, truth, &p[k]);
        nall += 3 * p[k].nf;
    }
    /* Colour limits from the finite values of every panel: one scale. */
    double *a = rc ? NULL : hx_alloc(nall + 1, sizeof *a, "picture");
    if (!a) {
        for (int k = 0; k < np; k++)
            picture_free(&p[k]);
        return 1;
    }
    size_t na = 0, neg = 0, pos = 0;
    for (int k = 0; k < np; k++)
        for (size_t i = 0; i < 3 * p[k].nf; i++)
            if (isfinite(p[k].v[i])) {
                a[na++] = p[k].v[i];
                neg += p[k].v[i] < 0;
                pos += p[k].v[i] > 0;
            }
    int diverging = ndump || truth || (neg && pos);
    double lo = 0, hi = 1;
    if (na) {
        if (diverging) {
            for (size_t i = 0; i < na; i++)
                a[i] = fabs(a[i]);
            qsort(a, na, sizeof *a, cmp_d);
            hi = a[(size_t) fmin((double) (na - 1), floor(clip / 100.0 * (double) (na - 1) + 0.5))];
            hi = hi > 0 ? hi : 1;
            lo = -hi;
        } else {
            qsort(a, na, sizeof *a, cmp_d);
            lo = a[(size_t) floor((100.0 - clip) / 100.0 * (double) (na - 1) + 0.5)];
            hi = a[(size_t) floor(clip / 100.0 * (double) (na - 1) + 0.5)];
            if (!(hi > lo))
                hi = lo + (lo != 0 ? fabs(lo) * 1e-6 : 1.0);
        }
    }
    free(a);
    out_file op = {0}, od = {0};
    if (out_open(&op, fig) || out_open(&od, pdf) || op.kind != OUT_TEMP || od.kind != OUT_TEMP) {
        if (op.kind && od.kind && (op.kind != OUT_TEMP || od.kind != OUT_TEMP))
            HX_REPORT(HX_EINVAL, "picture: -o '%s': figures go to regular files", fig);
        out_abort(&op);
        out_abort(&od);
        for (int k = 0; k < np; k++)
            picture_free(&p[k]);
        return 1;
    }
    char spath[OUT_PATH_MAX] = "/tmp/harness-picture-XXXXXX";
    FILE *fp = NULL;
    if (script) {
        snprintf(spath, sizeof spath, "%s", script);
        fp = fopen(spath, "w");
    } else {
        int fd = mkstemp(spath);
        fp = fd >= 0 ? fdopen(fd, "w") : NULL;
    }
    if (!fp) {
        HX_REPORT(HX_EIO, "picture: cannot write the gnuplot program %s: %s", spath, strerror(errno));
        rc = HX_EIO;
    } else {
        /* The colour bar's label: what the colour is (the first panel's, with its
         * unit; the panels of one figure show one quantity), how it is limited. */
        char foot[800], cbl[800], what[320], src[600];
        snprintf(src, sizeof src, "%s%s", in[0], np > 1 ? " ..." : "");
        fig_footer(src, NULL, foot, sizeof foot);
        snprintf(what, sizeof what, "%s%s%s%s", p[0].what, p[0].unit[0] ? " [" : "", p[0].unit,
                 p[0].unit[0] ? "]" : "");
        char note[400];
        snprintf(cbl, sizeof cbl, "%s", what);
        if (clip < 100.0)
            snprintf(note, sizeof note, "colour limits at the %g%s percentile of %s%s; beyond them the end colours",
                     clip, "th", diverging ? "|value|" : "values", np > 1 ? " of all panels" : "");
        else
            snprintf(note, sizeof note, "colour limits: the full range%s", np > 1 ? " of all panels" : "");
        fprintf(fp, "# gnuplot program written by harness picture from %s\n", src);
        size_t ngrey[PIC_MAX];
        for (int k = 0; k < np; k++)
            ngrey[k] = write_blocks(fp, &p[k], k, lo, hi);
        /* One panel: 1100 x 850 px; n panels side by side, 650 px each plus the bar. */
        int wpx = np == 1 ? 1100 : 650 * np + 200, hpx = np == 1 ? 850 : 700;
        double bar = np == 1 ? 0.14 : 200.0 / wpx, pw = (1.0 - bar) / np;
        for (int out = 0; out < 2; out++) {
            if (out == 0)
                fprintf(fp, "set terminal pngcairo enhanced size %d,%d font 'DejaVu Sans,10'\nset output ", wpx, hpx);
            else
                fprintf(fp, "set terminal pdfcairo enhanced size %.2fin,%.2fin font 'DejaVu Sans,7'\nset output ",
                        wpx / 142.9, hpx / 142.9);
            fig_quote(fp, out == 0 ? op.tmp : od.tmp);
            fprintf(fp, "\nset view %g,%g,%g\nset view equal xyz\nunset border\nunset xtics\nunset ytics\nunset ztics\n"
                        "set cbtics format '%%.2g'\nunset key\n",
                    rx, rz, np == 1 ? 1.0 : 1.35);
            if (diverging)
                fprintf(fp, "set palette defined (0 '#2166ac', 0.25 '#92c5de', 0.5 '#f7f7f7', 0.75 '#f4a582', 1 '#b2182b')\n");
            else
                fprintf(fp, "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n");
            fprintf(fp, "set cbrange [%.9g:%.9g]\nset cblabel ", lo, hi);
            fig_quote(fp, cbl);
            fprintf(fp, " noenhanced offset %d,0\nset pm3d depthorder lighting primary 0.45 specular 0.15\n", np == 1 ? 0 : 2);
            size_t nfmax = 0;
            for (int k = 0; k < np; k++)
                nfmax = p[k].nf > nfmax ? p[k].nf : nfmax;
            if (nfmax <= (size_t) (np == 1 ? 20000 : 3000))
                fprintf(fp, "set pm3d border lc rgb '%s' lw %s\n", np == 1 ? "#555555" : "#aaaaaa",
                        np == 1 ? "0.25" : "0.15");
            else
                fprintf(fp, "set pm3d noborder\n");
            fprintf(fp, "set label 2 ");
            fig_quote(fp, foot);
            fprintf(fp, " at screen 0.005,0.012 left font ',7' textcolor rgb '#666666' noenhanced\nset label 3 ");
            fig_quote(fp, note);
            fprintf(fp, " at screen 0.995,0.012 right font ',8' noenhanced\n");
            int same = p[0].meshd[0] != '\0';
            for (int k = 1; k < np; k++)
                same &= strcmp(p[k].meshd, p[0].meshd) == 0;
            char mt[800];
            snprintf(mt, sizeof mt, "%s%s%s", title ? title : in[0], same ? "\nmesh: " : "", same ? p[0].meshd : "");
            fprintf(fp, "set multiplot title ");
            fig_quote(fp, mt);
            fprintf(fp, " noenhanced font ',13'\n");
            for (int k = 0; k < np; k++) {
                char sub[400], pt[1400];
                snprintf(sub, sizeof sub, "%zu faces, %zu of %zu %s without a finite value (grey faces)", p[k].nf,
                         p[k].novalue, p[k].nvert, ends_with(in[k], ".vtx") ? "face corners" : "vertices");
                if (np == 1)
                    snprintf(pt, sizeof pt, "%s%scolour: %s; %s", p[k].label, p[k].label[0] ? ": " : "", what, sub);
                else
                    snprintf(pt, sizeof pt, "%s: %s\n%s", p[k].label[0] ? p[k].label : in[k], p[k].what, sub);
                fprintf(fp, "set origin %.4f,0.02\nset size %.4f,%.4f\nset title ", pw * k, pw,
                        np == 1 ? 0.90 : 0.86);
                fig_quote(fp, pt);
                fprintf(fp, " noenhanced font ',%d'\n", np == 1 ? 9 : 11);
                if (k == np - 1)
                    fprintf(fp, "set colorbox vertical user origin %.4f,0.2 size %.4f,0.6\n", 1.0 - bar + 0.02,
                            0.025 * (np == 1 ? 1.0 : 1100.0 / wpx));
                else
                    fprintf(fp, "unset colorbox\n");
                fprintf(fp, "splot $T%d using 1:2:3:4 with pm3d notitle", k);
                if (ngrey[k])
                    fprintf(fp, ", $G%d using 1:2:3 with pm3d fillcolor rgb '#b0b0b0' notitle", k);
                fprintf(fp, "\nunset label 2\nunset label 3\n");
            }
            fprintf(fp, "unset multiplot\nunset output\n");
        }
        if (fclose(fp) != 0) {
            HX_REPORT(HX_EIO, "picture: cannot write the gnuplot program %s: %s", spath, strerror(errno));
            rc = HX_EIO;
        }
        if (!rc)
            rc = fig_gnuplot(spath, "picture");
        if (!script)
            unlink(spath);
    }
    rc = fig_finish(rc, &op, &od, "picture", fig);
    for (int k = 0; k < np; k++)
        picture_free(&p[k]);
    return rc ? 1 : 0;
}
