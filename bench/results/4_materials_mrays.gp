set terminal pngcairo size 900,480 font "sans,10"
set output "4_materials_mrays.png"
set title "Mray/s vs materials (192x108, 8 spp, 2 thr)" noenhanced
set ylabel "Mray/s" noenhanced
set key outside right top noenhanced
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
set xlabel "materials (builtin:materials-N)"
set datafile missing "NaN"
set offsets graph 0.04, graph 0.04, 0, 0
set yrange [0:*]
set logscale x 2
set xtics ("1" 1, "2" 2, "4" 4, "8" 8, "16" 16, "32" 32, "64" 64, "128" 128, "256" 256)
plot "4_materials_mrays.dat" index 0 using 1:2:3:4 with yerrorlines lw 2 title "single + scalar", "4_materials_mrays.dat" index 1 using 1:2:3:4 with yerrorlines lw 2 title "packet + SIMD", "4_materials_mrays.dat" index 2 using 1:2:3:4 with yerrorlines lw 2 title "stream"
