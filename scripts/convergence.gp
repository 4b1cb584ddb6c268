# convergence.gp: the "convergence" layout of a study's figure (study key plot = convergence).
# The figure is drawn by "harness plot TABLE --layout convergence" (harness/cmd_plot.c:
# styles, ranges, reference lines, legend, non-finite counts; PNG and PDF), the
# same path for make reproduce (the Makefile's figure_cmd) and for a user's table.
# This file stays as the rule's prerequisite and as a by-hand entry point:
# Usage: gnuplot -c scripts/convergence.gp TABLE OUT.png [OUT.pdf ignored: next to OUT.png] ["TITLE"]
harness = system("command -v harness >/dev/null && echo harness || echo bin/harness")
title = ARGC >= 4 ? ARG4 : ARG1
# (a title must not contain a single quote here; harness plot itself takes any title)
q(s) = "'" . s . "'"
status = system(harness . " plot " . q(ARG1) . " --layout convergence --title " . q(title) . " -o " . q(ARG2) . "; echo $?")
if (int(status) != 0) { exit status 1 }
