# Accuracy against cost of the particle counts (docs/performance.md), from
# docs/performance_particles.csv as scripts/particle-curve.sh writes it. Run from the repository
# root: gnuplot docs/performance_particles.gp
set terminal pngcairo size 1200,420 font "DejaVu Sans,10"
set output "docs/performance_particles.png"
set datafile separator ","
set multiplot layout 1,3
set logscale x 2
set xtics (25,50,100,200,400)
set grid
set xlabel "particles"
set ylabel "median error (m); bars: ± half the seeds' range"
set y2label "instructions of a 20 s run of T (10^9)"
set y2tics
set ytics nomirror
set key top right
set title "self localization (pose + twist PF)"
plot "< grep ^pose_twist_pf docs/performance_particles.csv" u 2:4:($5/2) w yerrorlines lw 2 t "self pose", \
     "" u 2:($11/1e9) axes x1y2 w lp dt 2 t "cost"
set title "ball (OOSM-PF)"
plot "< grep ^ball_pf docs/performance_particles.csv" u 2:6:($7/2) w yerrorlines lw 2 t "ball position", \
     "" u 2:($11/1e9) axes x1y2 w lp dt 2 t "cost"
set title "teammates (vision-corrected PF)"
plot "< grep ^teammate_pf docs/performance_particles.csv" u 2:8:($9/2) w yerrorlines lw 2 t "teammate pose", \
     "" u 2:($11/1e9) axes x1y2 w lp dt 2 t "cost"
unset multiplot
