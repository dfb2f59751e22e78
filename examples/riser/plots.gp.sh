#!/bin/sh
# The PNG plots of make demo-riser (examples/riser/demo.sh), from the CSV files in OUT.
set -eu
OUT=${1:?usage: plots.gp.sh OUT}
cd "$OUT"
# Measured (Chaplin et al. 2005), for comparison only, the five cases the paper released.
cat >measured.dat <<'M'
# current,dominant_mode_cf,max_cf_d,max_mean_il_d
0.16,2,0.757,1.061
0.31,4,0.779,3.451
0.54,6,0.843,6.689
0.70,7,0.777,8.899
0.95,7,1.074,13.508
M
gnuplot <<'GP'
set datafile separator ","
set terminal pngcairo size 1100,700 font ",11"
set key outside right
set grid

set output "envelopes_cf.png"
set terminal pngcairo size 1200,1100 font ",10"
set multiplot layout 3,3 title "Cross-flow envelope along the riser: half peak-to-peak / D (solid), r.m.s. / D (dashed); current below the dotted line"
set xrange [0:0.3]
set yrange [0:13.12]
set key off
set arrow 1 from graph 0, first 5.94 to graph 1, first 5.94 nohead dt 3 lc rgb "gray30"
do for [c=1:9] {
    set title sprintf("case %d: %s", c, system(sprintf("awk -F, 'NR == %d + 1 { printf \"U %%s m/s, %%s N, mode %%s\", $2, $3, $4 }' summary.csv", c)))
    set xlabel "A_{cf} / D"
    set ylabel "z [m]"
    plot sprintf("envelopes_case%d.csv", c) every ::1 using 3:1 with lines lw 2 lc rgb "#9400d3", \
         sprintf("envelopes_case%d.csv", c) every ::1 using 2:1 with lines dt 2 lw 1.5 lc rgb "#009e73"
}
unset multiplot
set xrange [*:*]
set terminal pngcairo size 1100,700 font ",11"
set key outside right

set output "envelopes_il.png"
set title "In-line: time-mean displacement / D (solid) and r.m.s. about the mean x 10 (dotted)"
set xlabel "x / D"
plot for [c=1:9] sprintf("envelopes_case%d.csv", c) every ::1 using 4:1 with lines lw 2 \
     lc c title sprintf("case %d", c), \
     for [c=1:9] sprintf("envelopes_case%d.csv", c) every ::1 using ($5*10):1 with lines \
     dt 3 lc c notitle
unset arrow 1

set output "mode_freq.png"
set multiplot layout 1,2 title "Predicted dominant cross-flow mode and frequency against current"
set yrange [*:*]
set xlabel "current U [m/s]"
set ylabel "dominant cross-flow mode"
set key inside left top
set title "dominant mode"
set yrange [0:10]
plot "summary.csv" every ::1 using 2:4 with linespoints pt 7 ps 1.5 lw 2 title "predicted", \
     "measured.dat" using 1:2 with points pt 6 ps 2 lw 2 \
     title "measured (5 released cases)"
set title "frequency"
set yrange [0:*]
set ylabel "f [Hz]"
plot "summary.csv" every ::1 using 2:7 with linespoints pt 7 ps 1.5 lw 2 title "f_{cf} predicted", \
     "summary.csv" every ::1 using 2:10 with lines dt 2 lw 2 title "Strouhal 0.19 U / D"
unset multiplot

set output "amplitudes.png"
set multiplot layout 1,2 title "Predicted and measured maxima along the riser"
set yrange [0:*]
set key inside left top
set title "cross-flow: max half peak-to-peak / D"
set ylabel "A_{cf} / D"
plot "summary.csv" every ::1 using 2:5 with linespoints pt 7 ps 1.5 lw 2 title "predicted", \
     "measured.dat" using 1:3 with points pt 6 ps 2 lw 2 \
     title "measured"
set title "in-line: max time-mean displacement / D"
set ylabel "x_{mean} / D"
plot "summary.csv" every ::1 using 2:6 with linespoints pt 7 ps 1.5 lw 2 title "predicted", \
     "measured.dat" using 1:4 with points pt 6 ps 2 lw 2 \
     title "measured"
unset multiplot

set output "spacetime_case9.png"
set title "Case 9 (U 0.95 m/s, 1002 N): cross-flow displacement / D over the last 5 s"
set xlabel "t [s]"
set ylabel "z [m]"
set yrange [0:13.12]
set view map
set pm3d map interpolate 1,1
set palette defined (-1 "blue", 0 "white", 1 "red")
set cbrange [-0.3:0.3]
set cblabel "y / D"
set key off
splot "spacetime_case9.csv" every ::1 using 1:2:3 with pm3d
GP
rm -f measured.dat
