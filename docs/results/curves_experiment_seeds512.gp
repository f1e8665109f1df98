set terminal pngcairo size 900,600 noenhanced
set output 'docs/results/curves_experiment_seeds512.png'
set xlabel 'step'
set ylabel 'validation CD-L1 x1e3'
set key top right
set datafile missing 'NaN'
plot 'docs/results/curves_experiment_seeds512.dat' using 1:2 with linespoints title 'cd_l1', 'docs/results/curves_experiment_seeds512.dat' using 1:3 with linespoints title 'hyper_cd', 'docs/results/curves_experiment_seeds512.dat' using 1:4 with linespoints title 'info_cd', 'docs/results/curves_experiment_seeds512.dat' using 1:5 with linespoints title 'landau', 'docs/results/curves_experiment_seeds512.dat' using 1:6 with linespoints title 'weibull_k_1.7_lambda_4.5'
