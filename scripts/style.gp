# style.gp: the styles of the harness figures are set in one place,
# harness/cmd_plot.c (fig_style_of, described in harness/figure.h): colour and
# point type by the estimator's slot (its position in the registry as frozen in
# fig_style_names; estimators added later get the next slots, so adding one
# recolours nothing), dash by the normal source (solid: none, dashed: exact, other
# patterns: a normal estimator).  The test group "figures" checks that no two
# curves of a study's figure share colour and dash.  This file is kept for
# scripts that load it (bench.gp does not) and sets gnuplot's line types to the
# first slots of that palette.
set linetype 1  lc rgb "#8c564b" pt 6
set linetype 2  lc rgb "#bd9e39" pt 4
set linetype 3  lc rgb "#d62728" pt 8
set linetype 4  lc rgb "#ff7f0e" pt 12
set linetype 5  lc rgb "#9467bd" pt 10
set linetype 6  lc rgb "#17becf" pt 1
set linetype 7  lc rgb "#7b4173" pt 2
set linetype 8  lc rgb "#637939" pt 14
set linetype cycle 8
