#!/usr/bin/env bash
# tools/wall/wall-plots.sh DIR - PNG plots of a `zk wall --out DIR` run (gnuplot),
# every one drawn from the run's data (its cycles, rows, budget, track values):
#   track_hist.png     optimized track positions, whole wall and foam group
#   distance_hist.png  |t - x| of the lay group in the rows after follow_from_row
#                      (study.csv says which; not drawn when the job has none)
#   cycles.png         per-cycle loss and time, baseline against optimized;
#                      infeasible cycles marked (shaded, x), never drawn as values
#   slice.png          the loss over two groups (zk wall --slice), if present
#   progress.png       one cycle's optimization (zk wall --progress), if present
#   clearance.png      least clearance per cycle, baseline against optimized with
#                      and without criterion 6 (zk wall --obstacles), if present;
#                      below 0 (inside an obstacle) shaded
#   pareto.png         every weight vector's five objectives as parallel axes and
#                      time against conditioning and clearance (or limit distance);
#                      dominated points faint, the default weights' point marked
#                      (zk wall --pareto), if present
# Prints each PNG drawn; a plot whose data are missing is named on stderr.
# Exit 1 when gnuplot is missing or a plot whose data exist fails.
set -eu
D=${1:?usage: wall-plots.sh DIR}
[ -d "$D" ] || { echo "wall-plots: $D is not a directory" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "wall-plots: gnuplot is missing (tools/scripts/install-deps.sh)" >&2; exit 1; }
C=$D/cycles.csv
S=$D/study.csv
fail=0
# study.csv's value of key $1 (empty without the file or the key)
sv() { [ -f "$S" ] && awk -F, -v k="$1" '$1 == k {print $2}' "$S" || true; }
skip() { echo "wall-plots: $1 not drawn: $2" >&2; rm -f "$D/$1"; }
# draw NAME: gnuplot's script on stdin into DIR/NAME; an error or an empty
# file fails the run (no stale or 0-byte picture stays)
draw() {
    rm -f "$D/$1"
    if gnuplot 2> "$D/.gp_err" && [ -s "$D/$1" ]; then
        echo "$D/$1"
    else
        echo "wall-plots: $1 failed: $(grep -v '^ *$' "$D/.gp_err" | tail -3)" >&2
        rm -f "$D/$1"
        fail=1
    fi
}
# a count axis: steps of 1 up to 10, gnuplot's own above
count_tics() { [ "${1:-0}" -le 10 ] && echo "set ytics 1" || echo "set ytics autofreq"; }
INF=1e9 # ZK_INFEASIBLE_LOSS: a loss at or above it is a path without an admissible point

if [ -f "$C" ]; then
# the job's own extent: its cycles and rows, the budget (study.csv, else the data)
N=$(sv cycles); [ -n "$N" ] || N=$(awk -F, 'NR > 1 && $1 > n {n = $1} END {print n + 0}' "$C")
E=$(sv max_feval); [ -n "$E" ] || E=$(awk -F, 'NR > 1 && $14 > e {e = $14} END {print e + 0}' "$C")
F=$(sv follow_from_row); DF=$(sv distance_row_first); DL=$(sv distance_row_last)
awk -F, 'NR > 1 && $6 == "optimized" {print $7}' "$C" > "$D/.t_all"
awk -F, 'NR > 1 && $6 == "optimized" && $5 == "foam" {print $7}' "$C" > "$D/.t_foam"
awk -F, -v a="${DF:-0}" -v b="${DL:-0}" 'NR > 1 && $6 == "optimized" && $5 == "lay" && $2 >= a && $2 <= b && a > 0 {
         d = $7 - $4; if (d < 0) d = -d; print d}' "$C" > "$D/.dist"
# per cycle: k, loss and time baseline/optimized (NaN when infeasible), infeasible flags
awk -F, -v inf=$INF 'NR > 1 && $5 == "pick" {b = $6 == "baseline"; l[$1, b] = $13; t[$1, b] = $8; if ($1 > n) n = $1}
         END {for (k = 1; k <= n; k++) if ((k, 0) in l) {
             ib = l[k, 1] >= inf; io = l[k, 0] >= inf
             print k, ib ? "nan" : l[k, 1], io ? "nan" : l[k, 0], ib ? "nan" : t[k, 1], io ? "nan" : t[k, 0], ib, io}}' \
    "$C" > "$D/.cycles"
read -r NB NO NV <<< "$(awk '{b += $6; o += $7; v += !$6 || !$7} END {print b + 0, o + 0, v + 0}' "$D/.cycles")"
NT=$(wc -l < "$D/.t_all"); NF=$(wc -l < "$D/.t_foam")
draw track_hist.png <<GP
set terminal pngcairo size 1000,420 font ",11" noenhanced
set style fill solid 0.6 border -1
set offsets graph 0, graph 0, graph 0.08, graph 0
set output "$D/track_hist.png"
set multiplot layout 1,2 title "Optimized track positions: $N cycles, at most $E evaluations each"
bin(x) = 0.1 * floor(x / 0.1) + 0.05
set xlabel "track position t [m]"; set ylabel "count"; set xrange [*:*]; set boxwidth 0.09
set title "every group ($NT track values)"
plot "$D/.t_all" using (bin(\$1)):(1) smooth frequency with boxes lc rgb "#3060a0" title "groups"
set title "foam group ($NF cycles)"
plot "$D/.t_foam" using (bin(\$1)):(1) smooth frequency with boxes lc rgb "#a06030" title "foam"
unset multiplot
GP
if [ -z "$DF" ]; then
    skip distance_hist.png "$S is missing (an older zk wall: the follow-from row is not known)"
elif [ ! -s "$D/.dist" ]; then
    skip distance_hist.png "no row after follow_from_row $F among the rows studied ($(sv row_first)-$(sv row_last))"
else
    ND=$(wc -l < "$D/.dist")
    MC=$(awk '{c[int($1 / 0.05)]++} END {for (k in c) if (c[k] > m) m = c[k]; print m + 0}' "$D/.dist")
    draw distance_hist.png <<GP
set terminal pngcairo size 1000,420 font ",11" noenhanced
set style fill solid 0.6 border -1
set offsets graph 0, graph 0, graph 0.08, graph 0
set output "$D/distance_hist.png"
set title "Distance of the robot from each place: lay group, optimized, rows $DF-$DL ($ND cycles; the baseline follows from row $F)"
set xlabel "|t - x| [m]"; set ylabel "count"; set xrange [0:*]; set boxwidth 0.045; $(count_tics "$MC")
bin2(x) = 0.05 * floor(x / 0.05) + 0.025
plot "$D/.dist" using (bin2(\$1)):(1) smooth frequency with boxes lc rgb "#3060a0" title "|t - x|"
GP
fi
# infeasible cycles: a shaded column and an x at the foot (y2 0..1), their
# loss and time left out (a path without an admissible point has neither)
mark=', "" using 1:($7 > 0 ? 1 : 1/0) axes x1y2 with boxes fs solid 0.25 noborder lc rgb "#e08080" notitle, '
mark+='"" using 1:($6 > 0 ? 0.03 : 1/0) axes x1y2 with points pt 2 ps 1.2 lw 2 lc rgb "#a03030" title "baseline infeasible", '
mark+='"" using 1:($7 > 0 ? 0.08 : 1/0) axes x1y2 with points pt 2 ps 1.2 lw 2 lc rgb "#3060a0" title "optimized infeasible"'
[ $((NB + NO)) -gt 0 ] || mark="" # the key names only what is drawn
nofeas=""; [ "$NV" -gt 0 ] || nofeas='set yrange [0:1]; set label 1 "no cycle with a feasible path" at graph 0.5, 0.5 center'
draw cycles.png <<GP
set terminal pngcairo size 1000,480 font ",11" noenhanced
set output "$D/cycles.png"
set datafile missing "nan"
set multiplot layout 1,2 title "Per brick cycle, baseline rule against the optimizer: $N cycles, at most $E evaluations each; infeasible: $NB baseline, $NO optimized"
set xlabel "cycle"; set xrange [0:$((N + 1))]; set key below horizontal maxrows 2
set y2range [0:1]; unset y2tics; set boxwidth 1
$nofeas
set title "loss"; set ylabel "loss"
plot "$D/.cycles" using 1:2 with linespoints pt 7 ps 0.5 lc rgb "#a03030" title "baseline", \
     "" using 1:3 with linespoints pt 7 ps 0.5 lc rgb "#3060a0" title "optimized"$mark
set title "time criterion"; set ylabel "time [s]"
plot "$D/.cycles" using 1:4 with linespoints pt 7 ps 0.5 lc rgb "#a03030" title "baseline", \
     "" using 1:5 with linespoints pt 7 ps 0.5 lc rgb "#3060a0" title "optimized"$mark
unset multiplot
GP
fi

if [ -f "$D/slice.csv" ]; then
    g=$(head -1 "$D/slice.csv")
    k=$(sv slice_cycle); k=${k:+cycle $k: }
    draw slice.png <<GP
set terminal pngcairo size 780,660 font ",11" noenhanced
set output "$D/slice.png"
set datafile separator ","
set title "${k}the loss over groups $(echo "$g" | cut -d, -f1 | tr -d t) and $(echo "$g" | cut -d, -f2 | tr -d t)'s track values, the other groups at the optimum\n(+ in a ring: the optimizer's answer; grey: infeasible, no admissible path)"
set xlabel "$(echo "$g" | cut -d, -f1) [m]"; set ylabel "$(echo "$g" | cut -d, -f2) [m]"
set xrange [$(awk -F, 'NR > 1 && NF == 3 {if (!n++ || $1 < a) a = $1; if ($1 > b) b = $1} END {print a ":" b}' "$D/slice.csv")]
set yrange [$(awk -F, 'NR > 1 && NF == 3 {if (!n++ || $2 < a) a = $2; if ($2 > b) b = $2} END {print a ":" b}' "$D/slice.csv")]
set object 1 rectangle from graph 0, 0 to graph 1, 1 behind fc rgb "#a0a0a0" fs solid noborder
set cblabel "loss"; set view map; set pm3d map; set palette rgb 33,13,10
splot "$D/slice.csv" using 1:2:3 skip 1 with pm3d notitle, \
      "$D/slice_best.csv" using 1:2:(0) skip 1 with points pt 6 ps 2.6 lw 3 lc rgb "black" notitle, \
      "$D/slice_best.csv" using 1:2:(0) skip 1 with points pt 1 ps 2.6 lw 2 lc rgb "black" notitle
GP
fi

if [ -f "$D/progress.csv" ]; then
    n=$(head -1 "$D/progress.csv" | tr ',' '\n' | grep -c '^t[0-9]')
    k=$(sv progress_cycle); k=${k:+Cycle $k}; k=${k:-One cycle}
    ne=$(($(wc -l < "$D/progress.csv") - 1))
    ni=$(awk -F, -v c=$((n + 2)) 'NR > 1 && $c !~ /^[0-9.eE+-]+$/ {i++} END {print i + 0}' "$D/progress.csv")
    draw progress.png <<GP
set terminal pngcairo size 1000,440 font ",11" noenhanced
set output "$D/progress.png"
set datafile separator ","
set multiplot layout 1,2 title "$k's optimization: $ne evaluations ($ni without an admissible path, marked x)"
set xlabel "evaluation"; set key outside right; set xrange [0:$((ne + 1))]
set title "track values"; set ylabel "t [m]"
plot for [g=1:$n] "$D/progress.csv" using 1:(column(g + 1)) skip 1 with linespoints pt 7 ps 0.4 title sprintf("group %d", g - 1)
set title "loss and criteria"; set ylabel "value"; set logscale y
set y2range [0:1]; unset y2tics
ok(x) = x == x && x > 0 ? x : 1/0
plot "$D/progress.csv" using 1:(ok(column($((n + 2))))) skip 1 with linespoints pt 7 ps 0.4 lw 2 title "loss", \
     for [j=0:4] "" using 1:(ok(column($n + 3 + j))) skip 1 with lines title word("time cond_t cond_r limits track", j + 1), \
     "" using 1:(strstrt(strcol($((n + 2))), "nan") > 0 ? 0.03 : 1/0) skip 1 axes x1y2 with points pt 2 ps 1.2 lw 2 lc rgb "#a03030" title "infeasible"
unset multiplot
GP
fi

if [ -f "$D/clearance.csv" ]; then
    # one column per series: baseline (run b's; c's is the same path),
    # optimized with criterion 6 (b), without it (c), without obstacles (a)
    awk -F, 'NR > 1 {if ($3 == "b") {bb[$1] = $4; ob[$1] = $5} else if ($3 == "c") oc[$1] = $5; else oa[$1] = $5; n = $1 > n ? $1 : n}
             END {for (k = 1; k <= n; k++) if (k in ob) print k, bb[k], ob[k], oc[k], oa[k]}' "$D/clearance.csv" > "$D/.clr"
    NC=$(awk '$1 > n {n = $1} END {print n + 0}' "$D/.clr")
    # the range holds 0 and every value; below 0 the arm is inside an obstacle
    read -r LO HI NN <<< "$(awk '{for (j = 2; j <= 5; j++) if ($j ~ /^-?[0-9]/) {v = $j + 0; if (!s++ || v < lo) lo = v; if (s == 1 || v > hi) hi = v}
        if ($2 + 0 <= 0 || $3 + 0 <= 0) c++}
        END {if (lo > 0) lo = 0; if (hi < 0) hi = 0; p = (hi - lo) * 0.06 + 1e-3; print lo - (lo < 0 ? p : 0), hi + p, c + 0}' "$D/.clr")"
    draw clearance.png <<GP
set terminal pngcairo size 1100,480 font ",11" noenhanced
set output "$D/clearance.png"
set title "Least clearance per brick cycle against the job's obstacles: $NC cycles\n$NN with the baseline or the optimized path (criterion 6) at or below 0 m"
set xlabel "cycle"; set ylabel "least clearance [m]"; set key outside right
$([ "$NN" -gt 0 ] || awk -v l="$LO" 'BEGIN {exit !(l < 0)}' && echo 'set label 2 "below 0: inside an obstacle" at graph 0.01, first '"$LO"' offset 0, 0.8 front tc rgb "#a03030"')
set datafile missing "nan"
set xrange [0:$((NC + 1))]; set yrange [$LO:$HI]
set object 1 rectangle from graph 0, first $LO to graph 1, first 0 behind fc rgb "#f4c8c8" fs solid noborder
plot "$D/.clr" using 1:2 with linespoints pt 7 ps 0.5 lc rgb "#a03030" title "baseline", \
     "" using 1:3 with linespoints pt 7 ps 0.5 lc rgb "#3060a0" title "optimized, criterion 6", \
     "" using 1:4 with linespoints pt 6 ps 0.5 lc rgb "#30a060" title "optimized, weight 0", \
     "" using 1:5 with lines dt 2 lc rgb "#808080" title "optimized without obstacles", \
     0 with lines lc rgb "black" title "contact (0 m)"
GP
fi

if [ -f "$D/pareto.csv" ]; then
    P=$D/pareto.csv
    read -r NP NK NI CL DW <<< "$(awk -F, 'NR > 1 {n++; k += $10; i += $12; if ($9 ~ /^-?[0-9]/) c = 1; if ($11) d = $1 "/" $2 "/" $3 "/" $4}
        END {print n + 0, k + 0, i + 0, c + 0, d == "" ? "-" : d}' "$P")"
    NC=$(sv cycles); E=$(sv max_feval)
    m=5; what="clearance"; [ "$CL" = 1 ] || { m=4; what="limit distance"; }
    # parallel coordinates drawn by hand (gnuplot's parallelaxes takes one
    # line width): each objective scaled to 0..1 over the points, the
    # maximized ones turned over so that lower is better on every axis;
    # one polyline per point in .par_{d,n,0} (dominated, non-dominated, the
    # default), the axes' ticks as gnuplot commands in .par_axes
    rm -f "$D/.par_d" "$D/.par_n" "$D/.par_0" "$D/.par_axes"
    awk -F, -v m=$m -v D="$D" '
        NR > 1 && !$12 {n++; for (j = 1; j <= m; j++) v[n, j] = $(4 + j) + 0; nd[n] = $10; df[n] = $11}
        END {
            split("total time [s]|worst cond_t|worst cond_r|least limit distance|least clearance [m]", name, "|")
            for (j = 1; j <= m; j++) {
                lo[j] = hi[j] = v[1, j]
                for (i = 2; i <= n; i++) {if (v[i, j] < lo[j]) lo[j] = v[i, j]; if (v[i, j] > hi[j]) hi[j] = v[i, j]}
                if (hi[j] - lo[j] < 1e-9 * (1 + (lo[j] < 0 ? -lo[j] : lo[j]))) {p = 0.05 * (lo[j] < 0 ? -lo[j] : lo[j]) + 1e-3; lo[j] -= p; hi[j] += p}
                up = j >= 4 # maximized: the best at the bottom
                printf "set arrow from %d, 0 to %d, 1 nohead lw 1.5 lc rgb \"black\" front\n", j, j > D "/.par_axes"
                for (k = 0; k <= 4; k++) {
                    val = up ? hi[j] - k / 4 * (hi[j] - lo[j]) : lo[j] + k / 4 * (hi[j] - lo[j])
                    printf "set label \"%.4g \" at %d, %g right front font \",9\"\n", val, j, k / 4 > D "/.par_axes"
                }
                printf "set label \"%s\\n(%s is better)\" at %d, -0.09 center\n", name[j], up ? "more" : "less", j > D "/.par_axes"
            }
            for (i = 1; i <= n; i++) {
                f = D "/.par_" (df[i] ? "0" : nd[i] ? "n" : "d")
                for (j = 1; j <= m; j++) {
                    y = (v[i, j] - lo[j]) / (hi[j] - lo[j]); if (j >= 4) y = 1 - y
                    print j, y > f
                }
                print "" > f; print "" > f
            }
        }' "$P"
    awk -F, 'NR > 1 && !$12 {print $5, $6, $7, $8, $9, $10, $11}' "$P" > "$D/.par_pts"
    y=$([ "$CL" = 1 ] && echo 5 || echo 4)
    ylab=$([ "$CL" = 1 ] && echo "least clearance [m] (more is better)" || echo "least limit distance (more is better)")
    if [ ! -s "$D/.par_pts" ]; then
        skip pareto.png "every one of the $NP weight vectors has an infeasible cycle"
    else
    par="" 
    for cls in d:"#c8c8c8":1:"dominated" n:"#3060a0":1.5:"non-dominated" 0:"#d02020":3.5:"default weights $DW"; do
        IFS=: read -r f col lw title <<< "$cls"
        [ -s "$D/.par_$f" ] && par+="${par:+, }\"$D/.par_$f\" using 1:2 with lines lw $lw lc rgb \"$col\" title \"$title\""
    done
    draw pareto.png <<GP
set terminal pngcairo size 1100,860 font ",11" noenhanced
set output "$D/pareto.png"
set multiplot title "zk wall --pareto: $NP weight vectors (time/cond/limits/clearance)${NC:+ x $NC cycles}${E:+, at most $E evaluations each}\n$NK non-dominated over all $m objectives$([ "$CL" = 1 ] || echo " (no obstacles: clearance not measured)")$([ "$NI" -gt 0 ] && echo "; $NI left out: a cycle without a feasible path")"
set origin 0, 0.44; set size 1, 0.5
set title "every objective of every weight vector, one line each (every axis: its best value at the bottom)"
set lmargin 10; set bmargin 4
unset xtics; unset ytics; set border 0
set xrange [0.6:$m.4]; set yrange [0:1]
load "$D/.par_axes"
set key outside right top
plot $par
reset
set origin 0, 0; set size 0.5, 0.44
set title "time against conditioning"; set xlabel "total time, optimized [s] (less is better)"; set ylabel "worst cond_t (less is better)"
set key below horizontal
plot "$D/.par_pts" using 1:(\$6 == 0 ? \$2 : 1/0) with points pt 6 ps 0.9 lc rgb "#b0b0b0" title "dominated", \
     "" using 1:(\$6 == 1 ? \$2 : 1/0) with points pt 7 ps 0.9 lc rgb "#3060a0" title "non-dominated", \
     "" using 1:(\$7 == 1 ? \$2 : 1/0) with points pt 6 ps 2.6 lw 3 lc rgb "#d02020" title "default weights"
set origin 0.5, 0; set size 0.5, 0.44
set title "time against $what"; set ylabel "$ylab"
plot "$D/.par_pts" using 1:(\$6 == 0 ? \$$y : 1/0) with points pt 6 ps 0.9 lc rgb "#b0b0b0" title "dominated", \
     "" using 1:(\$6 == 1 ? \$$y : 1/0) with points pt 7 ps 0.9 lc rgb "#3060a0" title "non-dominated", \
     "" using 1:(\$7 == 1 ? \$$y : 1/0) with points pt 6 ps 2.6 lw 3 lc rgb "#d02020" title "default weights"
unset multiplot
GP
    fi
fi
rm -f "$D/.clr" "$D/.par_d" "$D/.par_n" "$D/.par_0" "$D/.par_axes" "$D/.par_pts" "$D/.t_all" "$D/.t_foam" "$D/.dist" "$D/.cycles" "$D/.gp_err"
exit $fail
