set terminal pngcairo size 900,600 noenhanced
set output 'docs/results/scaling/curve.png'
set logscale x 2
set xlabel 'training source meshes'
set ylabel 'test CD-L1 x1e3 (all test views)'
plot 'docs/results/scaling/curve.dat' using 1:2 with linespoints title 'model, mean over seeds'
