# bench_peers.gp: the speed-accuracy front of make bench-peers (scripts/peers/bench_peers.py):
# time per vertex (one thread, median of the runs; log) against the RMS error (log) on
# the perturbed exp graph, one point per method, panels H (left) and K (right).  Ours
# are filled circles, the peers open symbols by library (CGAL squares, VTK triangles,
# MeshLab diamonds); each point is labelled with its method, at the place
# bench_peers.py chose (columns align, lx, ly) so that labels avoid the points and
# each other.  Lower left is better on both counts.
# Usage: gnuplot -c scripts/peers/bench_peers.gp FRONT.tsv OUT.png OUT.pdf "TITLE" "RANGES"
# FRONT.tsv: quantity who label ns rms align lx ly (who = ours | peer);
# RANGES: "xlo xhi ylo_H yhi_H ylo_K yhi_K", log10 of the axis ends (bench_peers.py).
data = ARG1
set datafile separator "\t"
set logscale xy
set format x "%g"
set format y "10^{%L}"
set xlabel "ns per vertex (one thread, median of the runs)"
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set key outside bottom center horizontal
set bmargin 5.5
set xrange [10 ** real(word(ARG5, 1)):10 ** real(word(ARG5, 2))]
lib(s) = s[1:4] eq "cgal" ? 1 : s[1:3] eq "vtk" ? 2 : s[1:7] eq "meshlab" ? 3 : 0
lc_of(who, s) = who eq "ours" ? 0x1f77b4 : lib(s) == 1 ? 0xd62728 : lib(s) == 2 ? 0x2ca02c : 0x9467bd
sel(q, who, want) = (strcol(1) eq q && strcol(2) eq who && (want == 0 || lib(strcol(3)) == want))
lab(q, a) = strcol(1) eq q && strcol(6) eq a
do for [out = 2:3] {
    if (out == 2) { set terminal pngcairo size 1600,760 font "DejaVu Sans,10" enhanced; set output ARG2 }
    if (out == 3) { set terminal pdfcairo size 13in,6.2in font "DejaVu Sans,8" enhanced; set output ARG3 }
    set multiplot layout 1,2 title ARG4 noenhanced
    do for [p = 1:2] {
        q = p == 1 ? "H" : "K"
        set yrange [10 ** real(word(ARG5, 2 * p + 1)):10 ** real(word(ARG5, 2 * p + 2))]
        set title "RMS error of " . q . " (each method's complete-support vertices)" noenhanced
        set ylabel "RMS error of " . q
        plot data using (sel(q, "ours", 0) ? $4 : NaN):5 with points pt 7 ps 1.6 lc rgb "#1f77b4" title "ours", \
             data using (sel(q, "peer", 1) ? $4 : NaN):5 with points pt 4 ps 1.8 lw 2 lc rgb "#d62728" title "CGAL 5.5", \
             data using (sel(q, "peer", 2) ? $4 : NaN):5 with points pt 8 ps 1.8 lw 2 lc rgb "#2ca02c" title "VTK 9.1", \
             data using (sel(q, "peer", 3) ? $4 : NaN):5 with points pt 12 ps 1.8 lw 2 lc rgb "#9467bd" title "MeshLab 2020.09", \
             data using (lab(q, "left") ? $7 : NaN):8:3:(lc_of(strcol(2), strcol(3))) \
                  with labels left tc rgb variable noenhanced notitle, \
             data using (lab(q, "right") ? $7 : NaN):8:3:(lc_of(strcol(2), strcol(3))) \
                  with labels right tc rgb variable noenhanced notitle, \
             data using (lab(q, "center") ? $7 : NaN):8:3:(lc_of(strcol(2), strcol(3))) \
                  with labels center tc rgb variable noenhanced notitle
    }
    unset multiplot
}
