# Tumbler: relative radial position R_t/R of the tracer against d_t/d, from
# the tumbler_rt.csv that granseg-validate --tier paper writes from the
# results of record (columns: series, size_ratio, value, std, x_lo, x_hi,
# y_lo, y_hi), with the paper's stated values as boxes (value +- tolerance
# over the size ratios each statement covers; reference_data/paper.toml).
# Series: 1 2D simulation of record, 3 mm tracer; 2 2D, another tracer up
# to 6 mm (4.85 mm); 3 3D simulation of record; 4 not converged (open);
# 5 2D, a tracer above 6 mm (9.7 mm, D = 5 d_t);
# 11 2D asymptote ≈ 0.55 (3 mm series); 12 2D largest ratios ≈ 0.5 (4.85 mm);
# 13 2D maximum at d_t/d = 2.5; 14 2D periphery for d_t/d 1.2-3 (3 mm);
# 15 3D experiments' asymptote ≈ 0.35; 16 3D maximum at d_t/d 1.5-2.
# A series with no row is left out of the plot and of the key.
#
#   gnuplot -e "datafile='results/validation/paper/tumbler_rt.csv'; outbase='results/validation/paper/tumbler_rt'" report/tumbler_rt.gp
#
# writes outbase.png and outbase.svg.
if (!exists("datafile")) datafile = 'tumbler_rt.csv'
if (!exists("outbase")) outbase = 'tumbler_rt'

set datafile separator ','
set datafile missing 'nan'

# Which series the file holds.
array has[16]
do for [s=1:16] {
  stats datafile skip 1 using (column(1) == s ? 1 : 0) nooutput
  has[s] = (STATS_sum > 0)
}
note = (has[1] + has[2] + has[3] + has[4] + has[5] == 0) ? 'no run of record yet: the paper''s values only' : 'results of record'
pick(s) = (column(1) == s ? column(2) : NaN)

# The plot command, one clause per series present.
array style[16]
array label[16]
style[1] = "yerrorbars pt 9 ps 1.6 lc rgb '#1f77b4'";  label[1] = "2D of record, 3 mm tracer"
style[2] = "yerrorbars pt 5 ps 1.4 lc rgb '#d62728'";  label[2] = "2D of record, other tracer (4.85 mm)"
style[3] = "yerrorbars pt 7 ps 1.4 lc rgb '#2ca02c'";  label[3] = "3D of record"
style[4] = "yerrorbars pt 6 ps 1.4 lc rgb '#7f7f7f'";  label[4] = "of record, not converged"
style[5] = "yerrorbars pt 13 ps 1.5 lc rgb '#ff7f0e'";  label[5] = "2D of record, 9.7 mm tracer (D = 5 d_t)"
style[11] = "boxxyerror lc rgb '#1f77b4'"; label[11] = "paper 2D: asymptote ≈ 0.55 (3 mm)"
style[12] = "boxxyerror lc rgb '#17becf'"; label[12] = "paper 2D: ≈ 0.5 at the largest ratios"
style[13] = "boxxyerror lc rgb '#9467bd'"; label[13] = "paper 2D: maximum at 2.5"
style[14] = "boxxyerror lc rgb '#8c564b'"; label[14] = "paper 2D: periphery for 1.2-3 (3 mm, ±d/2)"
style[15] = "boxxyerror lc rgb '#2ca02c'"; label[15] = "3D experiments: asymptote ≈ 0.35"
style[16] = "boxxyerror lc rgb '#bcbd22'"; label[16] = "paper 3D: maximum at 1.5-2"
cmd = ''
do for [s in "11 12 13 14 15 16 1 2 3 4 5"] {
  k = int(s)
  if (has[k]) {
    cols = (k > 10) ? '3:5:6:7:8' : '3:4'
    cmd = cmd . (strlen(cmd) ? ', ' : '') . sprintf("datafile skip 1 using (pick(%d)):%s with %s title \"%s\"", k, cols, style[k], label[k])
  }
}

do for [format in "png svg"] {
  if (format eq "png") {
    set terminal pngcairo size 900,800 enhanced font 'DejaVu Sans,12' linewidth 1.5
  } else {
    set terminal svg size 900,800 enhanced font 'DejaVu Sans,12' linewidth 1.5 background rgb 'white'
  }
  set output outbase.'.'.format
  set title 'Tumbler D = 48.5 mm, 15 rpm: R_t/R against d_t/d ('.note.')'
  set xlabel 'size ratio d_t/d'
  set ylabel 'R_t / R'
  set logscale x
  set xrange [1:70]
  set yrange [0:1]
  set grid
  set key below maxcols 2 box opaque font ",10" spacing 1.1
  set style fill transparent solid 0.22 noborder
  eval('plot ' . cmd)
  set output
}
