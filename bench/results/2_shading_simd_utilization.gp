set terminal pngcairo size 1100,480 font "sans,10"
set output "2_shading_simd_utilization.png"
set title "Shading SIMD utilization" noenhanced
set ylabel "active lanes / executed lanes (%)" noenhanced
set key top left noenhanced
set grid ytics
set linetype 1 lc rgb "#1f77b4" lw 1.5 pt 1
set linetype 2 lc rgb "#ff7f0e" lw 1.5 pt 2
set linetype 3 lc rgb "#2ca02c" lw 1.5 pt 3
set linetype 4 lc rgb "#d62728" lw 1.5 pt 4
set linetype 5 lc rgb "#9467bd" lw 1.5 pt 5
set linetype 6 lc rgb "#8c564b" lw 1.5 pt 6
set linetype 7 lc rgb "#e377c2" lw 1.5 pt 7
set linetype 8 lc rgb "#7f7f7f" lw 1.5 pt 1
set linetype 9 lc rgb "#bcbd22" lw 1.5 pt 2
set linetype 10 lc rgb "#17becf" lw 1.5 pt 3
set linetype 11 lc rgb "#393b79" lw 1.5 pt 4
set linetype 12 lc rgb "#e7ba52" lw 1.5 pt 5
set linetype 13 lc rgb "#843c39" lw 1.5 pt 6
set linetype 14 lc rgb "#5254a3" lw 1.5 pt 7
set linetype cycle 14
set style data histograms
set style histogram errorbars gap 2 lw 1
set style fill solid 0.8 border -1
set xtics rotate by -35 noenhanced
set yrange [0:*]
set bars front
set datafile missing 'NaN'
set key autotitle columnhead
plot "2_shading_simd_utilization.dat" using 2:3:4:xtic(1) title "packet + SIMD", "2_shading_simd_utilization.dat" using 5:6:7:xtic(1) title "stream"
