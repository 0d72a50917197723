# Reduced thin 3D incline: relative difference of the mean velocity and of the bulk
# packing fraction from the finest setting of each series, against wall time,
# from the CSV that granseg-validate writes (columns: series, setting,
# wall_seconds, velocity_error, packing_error, velocity_resolution,
# packing_resolution: 2 sqrt(2) x the run-to-run spread of the default setting;
# series 1 steps per contact, 2 collision time, 3 domain, 4 averaging time).
# The finest setting of a series (difference 0) is not drawn on the log scale.
#   gnuplot -e "datafile='convergence_flow.csv'; outbase='convergence_flow'" report/convergence_flow.gp
if (!exists("datafile")) datafile = 'convergence_flow.csv'
if (!exists("outbase")) outbase = 'convergence_flow'
set datafile separator ','
stats datafile skip 1 using 6 nooutput
resolution_v = STATS_max
stats datafile skip 1 using 7 nooutput
resolution_p = STATS_max
pos(v) = v > 0 ? v : 1/0
do for [format in "png svg"] {
  if (format eq "png") {
    set terminal pngcairo size 1200,520 enhanced font 'DejaVu Sans,13' linewidth 1.5
  } else {
    set terminal svg size 1200,520 enhanced font 'DejaVu Sans,13' linewidth 1.5 background rgb 'white'
  }
  set output outbase.'.'.format
  set multiplot layout 1,2 title 'Reduced thin 3D incline (study bed, h = 0.112 m, 23 deg): difference from the finest setting'
  set logscale xy
  set grid
  set format y '10^{%L}'
  set xlabel 'wall time of the run [s]'
  set key bottom right box opaque font ',11'
  set ylabel 'mean velocity: relative difference'
  plot datafile skip 1 using ($1 == 1 ? $3 : 1/0):(pos($4)) title 'steps per contact 10, 20, 50' with linespoints pt 7 lc rgb '#d62728', \
       datafile skip 1 using ($1 == 2 ? $3 : 1/0):(pos($4)) title 't_c 4e-4 .. 1e-4 s' with linespoints pt 5 lc rgb '#1f77b4', \
       datafile skip 1 using ($1 == 3 ? $3 : 1/0):(pos($4)) title 'domain (narrower beds)' with linespoints pt 9 lc rgb '#2ca02c', \
       datafile skip 1 using ($1 == 4 ? $3 : 1/0):(pos($4)) title 'averaging time' with linespoints pt 13 lc rgb '#9467bd', \
       resolution_v title 'resolution (run-to-run noise)' with lines dt 2 lc rgb '#777777'
  set ylabel 'bulk packing fraction: relative difference'
  plot datafile skip 1 using ($1 == 1 ? $3 : 1/0):(pos($5)) title 'steps per contact' with linespoints pt 7 lc rgb '#d62728', \
       datafile skip 1 using ($1 == 2 ? $3 : 1/0):(pos($5)) title 'collision time' with linespoints pt 5 lc rgb '#1f77b4', \
       datafile skip 1 using ($1 == 3 ? $3 : 1/0):(pos($5)) title 'domain' with linespoints pt 9 lc rgb '#2ca02c', \
       resolution_p title 'resolution (run-to-run noise)' with lines dt 2 lc rgb '#777777'
  unset multiplot
  set output
}
