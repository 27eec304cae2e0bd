# Real-time factor against team size (docs/performance.md, "Team size"), from
# docs/performance_team.csv as scripts/team-size.sh writes it. Run from the repository root:
# gnuplot docs/performance_team.gp
set terminal pngcairo size 1200,460 font "DejaVu Sans,10"
set output "docs/performance_team.png"
set datafile separator ","
set multiplot layout 1,2
set logscale xy
set xtics (3,5,7,11,64)
set xrange [2.6:80]
set yrange [0.5:1000]
set grid
set xlabel "robots per side (64: one team alone)"
set ylabel "real-time factor (simulated s per wall-clock s)"
set key bottom left
rows(v, opp, th) = sprintf("< awk -F, '$1 == \"%s\" && $3 == \"%s\" && $4 == %d' docs/performance_team.csv", v, opp, th)
do for [opp in "no yes"] {
  set title (opp eq "no" ? "without opponents" : "with as many opponents as robots")
  if (opp eq "yes") { set xrange [2.6:14]; set xtics (3,5,7,11); set xlabel "robots per side" }
  plot 200 w l dt 2 lw 1.5 lc rgb "#d62728" t "goal: U at 11 a side (200x)", \
       100 w l dt 2 lw 1.5 lc rgb "#1f77b4" t "goal: T at 11 a side (100x)", \
       (opp eq "no" ? 20 : 1/0) w l dt 4 lw 1.5 lc rgb "#000000" t (opp eq "no" ? "goal: 64 robots (20x)" : ""), \
       rows("T", opp, 1) u 2:6 w lp lw 2 pt 7 lc rgb "#1f77b4" t "T, 1 thread", \
       rows("T", opp, 2) u 2:6 w lp lw 1 pt 6 dt 2 lc rgb "#1f77b4" t "T, 2 threads", \
       rows("U", opp, 1) u 2:6 w lp lw 2 pt 7 lc rgb "#d62728" t "U, 1 thread", \
       rows("U", opp, 2) u 2:6 w lp lw 1 pt 6 dt 2 lc rgb "#d62728" t "U, 2 threads", \
       rows("UK", opp, 1) u 2:6 w lp lw 2 pt 7 lc rgb "#2ca02c" t "UK, 1 thread", \
       rows("UK", opp, 2) u 2:6 w lp lw 1 pt 6 dt 2 lc rgb "#2ca02c" t "UK, 2 threads"
}
unset multiplot
