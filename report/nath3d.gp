# The paper's Fig. nath3d: equilibrium height h of the tracer centre (above
# the sticky plane z = 0) on the thin 3D incline (d = 6 mm, h_max = 0.112 m,
# 23 deg) against d_t/d, from the nath3d.csv that granseg-validate --tier
# paper writes from the results of record (columns: series, size_ratio,
# value, std, x_lo, x_hi, y_lo, y_hi), with the free surface and the paper's
# stated values as boxes (value +- tolerance over the ratios each statement
# covers; reference_data/paper.toml).
# Series: 1 of record, 20d x 20d; 2 of record, 40d x 40d (the paper's two
# domains); 3 not converged (open); 11 maximum at d_t/d 1.5-1.8;
# 12 h ≈ h_max/2 for d_t/d > 6; 13 h ≈ 0.05 m at d_t/d = 8; 14 h between
# 9 and 10.2 d for d_t/d 5-12; 15 inside the flow from d_t/d ≈ 4; 16 h
# saturated near the bottom from d_t/d ≈ 6. A series with no row is left out.
#
#   gnuplot -e "datafile='results/validation/paper/nath3d.csv'; outbase='results/validation/paper/nath3d'" report/nath3d.gp
#
# writes outbase.png and outbase.svg.
if (!exists("datafile")) datafile = 'nath3d.csv'
if (!exists("outbase")) outbase = 'nath3d'

set datafile separator ','
set datafile missing 'nan'

array has[16]
do for [s=1:16] {
  stats datafile skip 1 using (column(1) == s ? 1 : 0) nooutput
  has[s] = (STATS_sum > 0)
}
note = (has[1] + has[2] + has[3] == 0) ? 'no run of record yet: the paper''s values only' : 'results of record'
pick(s) = (column(1) == s ? column(2) : NaN)

array style[16]
array label[16]
style[1] = "yerrorbars pt 4 ps 1.5 lc rgb '#d62728'"; label[1] = "of record, 20d x 20d"
style[2] = "yerrorbars pt 7 ps 1.3 lc rgb '#2ca02c'"; label[2] = "of record, 40d x 40d"
style[3] = "yerrorbars pt 6 ps 1.3 lc rgb '#7f7f7f'"; label[3] = "of record, not converged"
style[11] = "boxxyerror lc rgb '#bcbd22'"; label[11] = "paper: maximum at 1.5-1.8"
style[12] = "boxxyerror lc rgb '#1f77b4'"; label[12] = "paper: h ≈ h_{max}/2 for d_t/d > 6"
style[13] = "boxxyerror lc rgb '#9467bd'"; label[13] = "paper: h ≈ 0.05 m at d_t/d = 8"
style[14] = "boxxyerror lc rgb '#8c564b'"; label[14] = "paper: h from 9 to 10.2 d for 5-12"
style[15] = "boxxyerror lc rgb '#ff7f0e'"; label[15] = "paper: inside the flow from d_t/d ≈ 4"
style[16] = "boxxyerror lc rgb '#17becf'"; label[16] = "paper: h saturated from d_t/d ≈ 6"
cmd = "0.112 with lines dt 2 lc rgb 'black' title 'free surface h_{max} = 0.112 m (paper)'"
do for [s in "15 16 11 12 13 14 1 2 3"] {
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
  set title 'Thin 3D incline (nath3d): h against d_t/d ('.note.')'
  set xlabel 'size ratio d_t/d'
  set ylabel 'h  (m, tracer centre above z = 0)'
  set xrange [0:13]
  set yrange [0:0.13]
  set grid
  set key below maxcols 2 box opaque font ",10" spacing 1.1
  set style fill transparent solid 0.22 noborder
  eval('plot ' . cmd)
  set output
}
