set terminal pngcairo size 1200,1200
set output 'eval/online_cd_l1_seed1/grid.png'
set multiplot layout 4,3
set size ratio -1
unset key
set xrange [-0.6:0.6]
set yrange [-0.35:0.35]
set title 'input (side view)'
plot 'eval/online_cd_l1_seed1/grid_0_0.dat' using 1:2 with dots lc rgb 'red'
set title 'completion (side view)'
plot 'eval/online_cd_l1_seed1/grid_0_1.dat' using 1:2 with dots lc rgb 'blue'
set title 'ground truth (side view)'
plot 'eval/online_cd_l1_seed1/grid_0_2.dat' using 1:2 with dots lc rgb 'black'
set title 'input (side view)'
plot 'eval/online_cd_l1_seed1/grid_1_0.dat' using 1:2 with dots lc rgb 'red'
set title 'completion (side view)'
plot 'eval/online_cd_l1_seed1/grid_1_1.dat' using 1:2 with dots lc rgb 'blue'
set title 'ground truth (side view)'
plot 'eval/online_cd_l1_seed1/grid_1_2.dat' using 1:2 with dots lc rgb 'black'
set title 'input (side view)'
plot 'eval/online_cd_l1_seed1/grid_2_0.dat' using 1:2 with dots lc rgb 'red'
set title 'completion (side view)'
plot 'eval/online_cd_l1_seed1/grid_2_1.dat' using 1:2 with dots lc rgb 'blue'
set title 'ground truth (side view)'
plot 'eval/online_cd_l1_seed1/grid_2_2.dat' using 1:2 with dots lc rgb 'black'
set title 'input (side view)'
plot 'eval/online_cd_l1_seed1/grid_3_0.dat' using 1:2 with dots lc rgb 'red'
set title 'completion (side view)'
plot 'eval/online_cd_l1_seed1/grid_3_1.dat' using 1:2 with dots lc rgb 'blue'
set title 'ground truth (side view)'
plot 'eval/online_cd_l1_seed1/grid_3_2.dat' using 1:2 with dots lc rgb 'black'
unset multiplot
