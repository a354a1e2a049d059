# omega against Z, log-log (paper's figure 2b)
# Written by fit-eos --plot; data files are beside this script.
# Render: gnuplot fig2b_omega_z.gp  (makes fig2b_omega_z.png and fig2b_omega_z.svg)
if (!exists("out")) out = "fig2b_omega_z"
set terminal pngcairo size 900,600 enhanced
set output out.'.png'
set key outside right
set grid
set logscale xy
set xlabel 'Z'
set ylabel '{/Symbol w}'
plot 'swm.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'Song et al. 2008', \
     'data.dat' index 0 using 4:6 with points pt 7 lc 1 title 'Ad = 0.05', \
     'data.dat' index 1 using 4:6 with points pt 7 lc 2 title 'Ad = 0.96', \
     'data.dat' index 2 using 4:6 with points pt 7 lc 3 title 'Ad = 2.4', \
     'data.dat' index 3 using 4:6 with points pt 7 lc 4 title 'Ad = 8', \
     'data.dat' index 4 using 4:6 with points pt 7 lc 5 title 'Ad = 16', \
     'data.dat' index 5 using 4:6 with points pt 7 lc 6 title 'Ad = 48', \
     'eos.dat' index 0 using 1:2 with lines dt 2 lc 1 title 'EOS Ad=0.05', \
     'eos.dat' index 1 using 1:2 with lines dt 2 lc 2 title 'EOS Ad=0.96', \
     'eos.dat' index 2 using 1:2 with lines dt 2 lc 3 title 'EOS Ad=2.4', \
     'eos.dat' index 3 using 1:2 with lines dt 2 lc 4 title 'EOS Ad=8', \
     'eos.dat' index 4 using 1:2 with lines dt 2 lc 5 title 'EOS Ad=16', \
     'eos.dat' index 5 using 1:2 with lines dt 2 lc 6 title 'EOS Ad=48'
set terminal svg size 900,600 enhanced
set output out.'.svg'
replot
set output
