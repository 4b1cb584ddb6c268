/* figure.h: the figures of the harness (cmd_plot.c: "harness plot" and "study
 * --plot"; cmd_picture.c: "harness picture"), drawn by gnuplot 5.4 (pngcairo and
 * pdfcairo terminals) from a program that the harness writes.
 *
 * One style per estimator across all figures.  The colour and the point type of a
 * curve come from the estimator's slot: its position in fig_style_names[] (the
 * registry of estimators/list.h as it stood when the palette was fixed; an
 * estimator registered later gets slot FIG_NFROZEN + its position among the
 * registered estimators missing from that list), so adding an estimator recolours
 * no existing curve.  Colour = fig_palette[slot % FIG_NPALETTE], point type =
 * fig_points[slot % FIG_NPOINTS].  The dash pattern comes from the normal source:
 * solid for estimators that use no normal ("-"), dashed (10,5) for the exact
 * normal, and for "@SOURCE" a dash-dot pattern made from the source's slot (dash
 * length 3 + 3 (slot % 6), 1 + (slot / 6) % 3 dots, gaps 3 or, from slot 18 on,
 * 5 units; at most 8 elements, gnuplot's limit), distinct for slots below 36.  So
 * two curves of one figure share colour and dash only when two of its estimators
 * have slots FIG_NPALETTE apart and the same source; the test group "figures"
 * checks that no figure of experiments/ does.                                     */
#ifndef FIGURE_H
#define FIGURE_H

#include "out.h"

#include <stdio.h>

enum { FIG_NPALETTE = 30, FIG_NPOINTS = 10, FIG_NFROZEN = 27 };

extern const char *const fig_palette[FIG_NPALETTE];      /* "#rrggbb" */
extern const char *const fig_style_names[FIG_NFROZEN];

typedef struct {
    int slot;             /* see above */
    const char *color;    /* "#rrggbb" */
    int pt;               /* gnuplot point type */
    int dash;             /* 0 solid, 1 dashed (exact normal), 2 + slot of the normal source */
    char dt[40];          /* gnuplot dash spec: "solid", "(10,5)", ... */
} fig_style;

/* The slot of estimator name (see above; -1 for a name that is neither in
 * fig_style_names nor registered). */
int fig_slot(const char *name);
/* The style of the curve of estimator est with normal source normals ("-",
 * "exact" or a normal estimator's label, possibly with parameters). */
void fig_style_of(const char *est, const char *normals, fig_style *s);

/* Options of a plot of a result table. */
typedef struct {
    const char *stat;     /* rms median p99 max, or all (four panels per key); NULL: rms */
    const char *x;        /* column on the x axis (default h) */
    const char *by;       /* extra columns (comma separated) that split curves */
    const char *title;    /* figure title; NULL: the table's name */
    const char *script;   /* keep the gnuplot program here (NULL: a temporary) */
} plot_opts;

/* Draw the result or histogram table read from in (name for messages) into fig
 * (a .png path; the vector PDF goes next to it, .png replaced by .pdf), both
 * written through out.h.  HX_OK, or HX_EINVAL / HX_EIO after one error line.  */
int plot_table_fp(FILE *in, const char *name, const char *fig, const plot_opts *o);

/* Run gnuplot on program file script; on failure report "WHAT: gnuplot failed:
 * FIRST LINE OF ITS ERRORS" and return HX_EIO (HX_EINVAL when gnuplot is not
 * installed, naming the package).                                                */
int fig_gnuplot(const char *script, const char *what);
/* End a figure: when rc is HX_OK, check that gnuplot wrote both temporaries of png
 * and pdf (non-empty; else "WHAT: gnuplot wrote no figure to FIG") and commit them
 * together (out_commit_all); otherwise, or on a failure, abort both.  Returns the
 * final code.                                                                    */
int fig_finish(int rc, out_file *png, out_file *pdf, const char *what, const char *fig);
/* Write s as a gnuplot double-quoted string (\\ and \" escaped, a newline as \\n). */
void fig_quote(FILE *fp, const char *s);
/* The PDF path of a .png path into pdf[cap]; HX_EINVAL when fig does not end in
 * .png (message names cmd). */
int fig_pdf_path(const char *cmd, const char *fig, char *pdf, size_t cap);
/* The provenance footer of a figure ("drawn DATE by harness plot from SOURCE",
 * plus the first "# " line of the table when given) into buf[cap]. */
void fig_footer(const char *source, const char *table_comment, char *buf, size_t cap);

#endif
