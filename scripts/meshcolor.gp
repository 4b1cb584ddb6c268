# meshcolor.gp: a study's mesh figure (key dump) is drawn by "harness picture
# CELL.vtx [CELL.vtx ...]" (harness/cmd_picture.c: shaded faces coloured by the
# error, one panel per dump on one colour scale, colour bar with numbers, grey faces
# where the value is not finite; PNG and PDF), the same path for make reproduce (the
# Makefile's meshfig_cmd) and for any PLY mesh ("harness picture MESH.ply --color
# PROP [--truth PROP]").
# This file stays as the rule's prerequisite and as a by-hand entry point (one dump):
# Usage: gnuplot -c scripts/meshcolor.gp DUMP.vtx OUT.png [OUT.pdf ignored] ["TITLE"]
harness = system("command -v harness >/dev/null && echo harness || echo bin/harness")
title = ARGC >= 4 ? ARG4 : ARG1
# (a title must not contain a single quote here; harness plot itself takes any title)
q(s) = "'" . s . "'"
status = system(harness . " picture " . q(ARG1) . " --title " . q(title) . " -o " . q(ARG2) . "; echo $?")
if (int(status) != 0) { exit status 1 }
