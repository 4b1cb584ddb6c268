/* cmds.h: subcommands implemented outside main.c.  Each is called with argv[0] =
 * the subcommand name (argc counts it) and returns the exit status: 0 success,
 * 1 bad input (after one error line), 2 usage error.                            */
#ifndef CMDS_H
#define CMDS_H

/* harness export: sample a surface and write the mesh with its exact truth (cmd_io.c). */
int cmd_export(int argc, char **argv);
/* harness eval: run estimators on a mesh file and write per-vertex results (cmd_eval.c). */
int cmd_eval(int argc, char **argv);
/* harness describe: an estimator's or surface's section of docs/ (cmd_describe.c). */
int cmd_describe(int argc, char **argv);
/* harness plan: make's plan of studies (cells, prerequisites, key stamps; cmd_plan.c). */
int cmd_plan(int argc, char **argv);
/* harness worst: a cell's k worst vertices with their local mesh quality (cmd_worst.c). */
int cmd_worst(int argc, char **argv);
/* harness dump: a cell's vertex dump (CELL.vtx) from its store (cmd_dump.c). */
int cmd_dump(int argc, char **argv);
/* harness plot: a figure (PNG and PDF) of a result or histogram table (cmd_plot.c). */
int cmd_plot(int argc, char **argv);
/* harness picture: a mesh shaded and coloured by a vertex value (cmd_picture.c). */
int cmd_picture(int argc, char **argv);
/* harness report: fill the report templates from the result tables (cmd_report.c). */
int cmd_report(int argc, char **argv);

#endif
