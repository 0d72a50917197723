# The paper's Figs. planrough and planrenor: relative equilibrium height
# h/h_max of the tracer centre (above the sticky plane z = 0) on the 2D
# incline (d = 6 mm disks, 20 deg) against d_t/d, from the incline2d.csv that
# granseg-validate --tier paper writes from the results of record (columns:
# series, size_ratio, value, std, x_lo, x_hi, y_lo, y_hi; h_max is each
# run's measured free surface), with the paper's stated values as boxes
# (value +- tolerance over the ratios each statement covers;
# reference_data/paper.toml).
# Series: 1, 2, 3 of record at h_max = 0.12, 0.24, 0.36 m; 4 not converged
# (open); 11 maximum at d_t/d 2-3; 12 h ≈ h_max/2 for very large ratios;
# 13 leaves the surface at d_t/d 5-7; 14 saturated from d_t/d 10-15;
# 15 the thinnest flow's h crosses h_max - d_t/2 near 5. A series with no
# row is left out.
#
#   gnuplot -e "datafile='results/validation/paper/incline2d.csv'; outbase='results/validation/paper/incline2d'" report/incline2d.gp
#
# writes outbase.png and outbase.svg.
if (!exists("datafile")) datafile = 'incline2d.csv'
if (!exists("outbase")) outbase = 'incline2d'

set datafile separator ','
set datafile missing 'nan'

array has[15]
do for [s=1:15] {
  stats datafile skip 1 using (column(1) == s ? 1 : 0) nooutput
  has[s] = (STATS_sum > 0)
}
note = (has[1] + has[2] + has[3] + has[4] == 0) ? 'no run of record yet: the paper''s values only' : 'results of record'
pick(s) = (column(1) == s ? column(2) : NaN)

array style[15]
array label[15]
style[1] = "yerrorbars pt 4 ps 1.5 lc rgb '#d62728'"; label[1] = "of record, h_{max} = 0.12 m"
style[2] = "yerrorbars pt 7 ps 1.3 lc rgb '#2ca02c'"; label[2] = "of record, h_{max} = 0.24 m"
style[3] = "yerrorbars pt 5 ps 1.3 lc rgb '#1f77b4'"; label[3] = "of record, h_{max} = 0.36 m"
style[4] = "yerrorbars pt 6 ps 1.3 lc rgb '#7f7f7f'"; label[4] = "of record, not converged"
style[11] = "boxxyerror lc rgb '#bcbd22'"; label[11] = "paper: maximum at 2-3"
style[12] = "boxxyerror lc rgb '#1f77b4'"; label[12] = "paper: h ≈ h_{max}/2 at very large ratios"
style[13] = "boxxyerror lc rgb '#ff7f0e'"; label[13] = "paper: leaves the surface at 5-7"
style[14] = "boxxyerror lc rgb '#17becf'"; label[14] = "paper: saturated from 10-15"
style[15] = "boxxyerror lc rgb '#9467bd'"; label[15] = "paper: h_{max} = 0.12 m crosses the flush line near 5"
# The tracer's top flush with the free surface of the 0.12 m flow: h = h_max - d_t/2.
cmd = "(x <= 40 ? 1 - 0.006 * x / (2 * 0.12) : NaN) with lines dt 2 lc rgb 'black' title 'top flush with the surface, h_{max} = 0.12 m'"
do for [s in "13 14 15 11 12 1 2 3 4"] {
  k = int(s)
  if (has[k]) {
    cols = (k > 10) ? '3:5:6:7:8' : '3:4'
    cmd = cmd . sprintf(", datafile skip 1 using (pick(%d)):%s with %s title \"%s\"", k, cols, style[k], label[k])
  }
}

do for [format in "png svg"] {
  if (format eq "png") {
    set terminal pngcairo size 900,800 enhanced font 'DejaVu Sans,12' linewidth 1.5
  } else {
    set terminal svg size 900,800 enhanced font 'DejaVu Sans,12' linewidth 1.5 background rgb 'white'
  }
  set output outbase.'.'.format
  set title '2D incline: h/h_{max} against d_t/d ('.note.')'
  set xlabel 'size ratio d_t/d'
  set ylabel 'h / h_{max}  (tracer centre above z = 0)'
  set xrange [0:31]
  set yrange [0:1.15]
  set samples 200
  set grid
  set key below maxcols 2 box opaque font ",10" spacing 1.1
  set style fill transparent solid 0.22 noborder
  eval('plot ' . cmd)
  set output
}
