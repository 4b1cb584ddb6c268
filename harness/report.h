/* report.h: the report filler (harness/cmd_report.c): Markdown templates with named
 * placeholders, filled from result tables looked up by column name.  The template
 * language is documented in scripts/report/README.md.
 *
 * Every placeholder must resolve: a missing table, column or row, or a selection
 * that matches more than one row, is one error naming the template file and line,
 * the placeholder as written, and what is missing; nothing is written then.
 * Conditions (% if) are computed from the tables, so a comparative sentence appears
 * only when its condition holds.                                                 */
#ifndef REPORT_H
#define REPORT_H

#include <stdio.h>

/* Fill one template (its text; name labels messages) with tables read relative to
 * the directory results and append the result to out.  A section that declares an
 * optional table that does not exist produces nothing (HX_OK, *skipped = 1 when
 * skipped is not NULL).  HX_OK or the error code after one message.             */
int report_fill_text(const char *name, const char *text, const char *results, FILE *out, int *skipped);

/* Fill every template DIR/NAME.md.in in name order (one section each) into out.
 * *nsec gets the sections written, *nskip those skipped (both may be NULL).     */
int report_fill_dir(const char *dir, const char *results, FILE *out, int *nsec, int *nskip);

/* harness report: fill the templates into a file (see --help). */
int cmd_report(int argc, char **argv);

#endif
