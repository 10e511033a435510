set terminal pngcairo size 1280,1440 noenhanced font ',9'
set output 'work-precision.png'
set multiplot layout 3,2
set logscale xy
set format x '1e%T'
set format y '%g'
set grid
set xlabel 'max_t |trunk position - finest run| [m]'
set ylabel 'CPU time [s], median'
set key below font ',8' maxrows 3
set xtics 100
set title 'pd/sampled-1kHz/1s'
plot 'work-precision.dat' index 0 using 1:2 with linespoints dt 1 lc 1 pt 1 title 'project rk-merson', 'work-precision.dat' index 1 using 1:2 with linespoints dt 1 lc 2 pt 2 title 'project rk-merson-fixed', 'work-precision.dat' index 2 using 1:2 with linespoints dt 1 lc 3 pt 3 title 'project rk3', 'work-precision.dat' index 3 using 1:2 with linespoints dt 1 lc 4 pt 4 title 'project semi-explicit-euler2', 'work-precision.dat' index 4 using 1:2 with linespoints dt 1 lc 5 pt 5 title 'project semi-explicit-euler', 'work-precision.dat' index 5 using 1:2 with linespoints dt 1 lc 6 pt 6 title 'project cpodes', 'work-precision.dat' index 6 using 1:2 with linespoints dt 2 lc 7 pt 7 title 'mujoco mujoco-euler', 'work-precision.dat' index 7 using 1:2 with linespoints dt 2 lc 8 pt 8 title 'mujoco mujoco-implicit', 'work-precision.dat' index 8 using 1:2 with linespoints dt 2 lc 9 pt 9 title 'mujoco mujoco-rk4'
set title 'pd/continuous/1s'
plot 'work-precision.dat' index 9 using 1:2 with linespoints dt 1 lc 1 pt 1 title 'project rk-merson', 'work-precision.dat' index 10 using 1:2 with linespoints dt 1 lc 3 pt 3 title 'project rk3', 'work-precision.dat' index 11 using 1:2 with linespoints dt 1 lc 6 pt 6 title 'project cpodes'
set title 'eq22/sampled-1kHz/1s'
plot 'work-precision.dat' index 12 using 1:2 with linespoints dt 1 lc 1 pt 1 title 'project rk-merson', 'work-precision.dat' index 13 using 1:2 with linespoints dt 1 lc 2 pt 2 title 'project rk-merson-fixed', 'work-precision.dat' index 14 using 1:2 with linespoints dt 1 lc 3 pt 3 title 'project rk3', 'work-precision.dat' index 15 using 1:2 with linespoints dt 1 lc 4 pt 4 title 'project semi-explicit-euler2', 'work-precision.dat' index 16 using 1:2 with linespoints dt 1 lc 5 pt 5 title 'project semi-explicit-euler', 'work-precision.dat' index 17 using 1:2 with linespoints dt 1 lc 6 pt 6 title 'project cpodes', 'work-precision.dat' index 18 using 1:2 with linespoints dt 2 lc 7 pt 7 title 'mujoco mujoco-euler', 'work-precision.dat' index 19 using 1:2 with linespoints dt 2 lc 8 pt 8 title 'mujoco mujoco-implicit', 'work-precision.dat' index 20 using 1:2 with linespoints dt 2 lc 9 pt 9 title 'mujoco mujoco-rk4'
set title 'eq22/continuous/1s'
plot 'work-precision.dat' index 21 using 1:2 with linespoints dt 1 lc 6 pt 6 title 'project cpodes'
set title 'eq22/sampled-1kHz/0.1s'
plot 'work-precision.dat' index 22 using 1:2 with linespoints dt 1 lc 1 pt 1 title 'project rk-merson', 'work-precision.dat' index 23 using 1:2 with linespoints dt 1 lc 2 pt 2 title 'project rk-merson-fixed', 'work-precision.dat' index 24 using 1:2 with linespoints dt 1 lc 3 pt 3 title 'project rk3', 'work-precision.dat' index 25 using 1:2 with linespoints dt 1 lc 4 pt 4 title 'project semi-explicit-euler2', 'work-precision.dat' index 26 using 1:2 with linespoints dt 1 lc 5 pt 5 title 'project semi-explicit-euler', 'work-precision.dat' index 27 using 1:2 with linespoints dt 1 lc 6 pt 6 title 'project cpodes', 'work-precision.dat' index 28 using 1:2 with linespoints dt 2 lc 7 pt 7 title 'mujoco mujoco-euler', 'work-precision.dat' index 29 using 1:2 with linespoints dt 2 lc 8 pt 8 title 'mujoco mujoco-implicit', 'work-precision.dat' index 30 using 1:2 with linespoints dt 2 lc 9 pt 9 title 'mujoco mujoco-rk4'
unset multiplot
