# Plots of stats.csv (korevo evolve); run again with: gnuplot plots.gp
if (!exists("outfile")) outfile = 'evolution.png'
set datafile separator ','
set terminal pngcairo size 900,1000 font ',10'
set output outfile
set multiplot layout 3,1 title 'korevo evolve: configs/exp-keep.toml, seed 5'
set key left top
set grid
set xlabel 'generation'
set ylabel 'fitness'
set yrange [0:1]
plot 'stats.csv' every ::1 using 1:3 with lines lw 2 title 'best', '' every ::1 using 1:4 with lines lw 2 title 'mean', '' every ::1 using 1:14 with lines lw 1 dt 2 title 'children mean (before survival)', '' every ::1 using 1:($4-$5):($4+$5) with filledcurves fs transparent solid 0.2 noborder title 'mean +- sd'
set autoscale y
set ylabel 'tree depth'
plot 'stats.csv' every ::1 using 1:7 with lines lw 2 title 'mean', '' every ::1 using 1:8 with lines lw 2 title 'max'
set ylabel 'tree size (nodes)'
plot 'stats.csv' every ::1 using 1:9 with lines lw 2 title 'mean', '' every ::1 using 1:10 with lines lw 2 title 'max'
unset multiplot
