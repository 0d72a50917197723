# Measured restitution against the input e, 2D disks and 3D spheres, from the
# CSV that granseg-validate writes (columns: input_e, measured_2d,
# measured_3d, deviation_2d, deviation_3d, tolerance).
# Top: measured e against input e with the identity line.
# Bottom: measured - input (x 1e3) with the tolerance band.
#
#   gnuplot -e "datafile='results/validation/restitution.csv'; outbase='results/validation/restitution'" report/restitution.gp
#
# writes outbase.png and outbase.svg.
if (!exists("datafile")) datafile = 'restitution.csv'
if (!exists("outbase")) outbase = 'restitution'

set datafile separator ','
set datafile missing 'nan'

# Bottom panel range: the tolerance band with a margin, widened to show any
# point outside it.
stats datafile skip 1 using (abs($6)) nooutput
span = 1.4 * STATS_max
stats datafile skip 1 using (abs($4)) nooutput
if (1.15 * STATS_max > span) span = 1.15 * STATS_max
stats datafile skip 1 using (abs($5)) nooutput
if (1.15 * STATS_max > span) span = 1.15 * STATS_max

do for [format in "png svg"] {
  if (format eq "png") {
    set terminal pngcairo size 900,900 enhanced font 'DejaVu Sans,13' linewidth 1.5
  } else {
    set terminal svg size 900,900 enhanced font 'DejaVu Sans,13' linewidth 1.5 background rgb 'white'
  }
  set output outbase.'.'.format
  set multiplot layout 2,1 title 'Binary collision, linear spring-dashpot, t_c/dt = 50, worst of 8 start phases'

  set xrange [0:1.05]
  set yrange [0:1.05]
  set size ratio 0
  set xlabel 'input restitution e'
  set ylabel 'measured restitution'
  set grid
  set key top left box opaque
  plot x title 'identity: measured = input' with lines lc rgb '#777777' dt 2, \
       datafile skip 1 using 1:2 title '2D disks' with points pt 6 ps 2.2 lw 2 lc rgb '#1f77b4', \
       datafile skip 1 using 1:3 title '3D spheres' with points pt 2 ps 1.8 lw 2 lc rgb '#d62728'

  set yrange [-span*1e3:span*1e3]
  set ylabel 'measured - input  (x 10^{-3})'
  set key top center horizontal box opaque
  plot datafile skip 1 using 1:($6*1e3) title 'tolerance' with lines lc rgb '#2ca02c' dt 2, \
       datafile skip 1 using 1:(-$6*1e3) notitle with lines lc rgb '#2ca02c' dt 2, \
       0 notitle with lines lc rgb '#777777', \
       datafile skip 1 using 1:($4*1e3) title '2D disks' with linespoints pt 6 ps 2.2 lw 2 lc rgb '#1f77b4', \
       datafile skip 1 using 1:($5*1e3) title '3D spheres' with linespoints pt 2 ps 1.8 lw 2 lc rgb '#d62728'

  unset multiplot
  set output
}
