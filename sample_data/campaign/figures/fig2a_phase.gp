# phase diagram phi against Z with EOS lines and limits (paper's figure 2a)
# Written by fit-eos --plot; data files are beside this script.
# Render: gnuplot fig2a_phase.gp  (makes fig2a_phase.png and fig2a_phase.svg)
if (!exists("out")) out = "fig2a_phase"
set terminal pngcairo size 900,600 enhanced
set output out.'.png'
set key outside right
set grid
set xlabel 'Z'
set ylabel '{/Symbol f}'
plot 'swm.dat' using 1:3 with lines lw 2 lc rgb 'black' title 'Song et al. 2008', \
     'data.dat' index 0 using 4:2 with points pt 7 lc 1 title 'Ad = 0.05', \
     'data.dat' index 1 using 4:2 with points pt 7 lc 2 title 'Ad = 0.96', \
     'data.dat' index 2 using 4:2 with points pt 7 lc 3 title 'Ad = 2.4', \
     'data.dat' index 3 using 4:2 with points pt 7 lc 4 title 'Ad = 8', \
     'data.dat' index 4 using 4:2 with points pt 7 lc 5 title 'Ad = 16', \
     'data.dat' index 5 using 4:2 with points pt 7 lc 6 title 'Ad = 48', \
     'eos.dat' index 0 using 1:3 with lines dt 2 lc 1 title 'EOS Ad=0.05', \
     'eos.dat' index 1 using 1:3 with lines dt 2 lc 2 title 'EOS Ad=0.96', \
     'eos.dat' index 2 using 1:3 with lines dt 2 lc 3 title 'EOS Ad=2.4', \
     'eos.dat' index 3 using 1:3 with lines dt 2 lc 4 title 'EOS Ad=8', \
     'eos.dat' index 4 using 1:3 with lines dt 2 lc 5 title 'EOS Ad=16', \
     'eos.dat' index 5 using 1:3 with lines dt 2 lc 6 title 'EOS Ad=48', \
     'states.dat' using 2:3:1 with labels point pt 4 ps 2 offset 1.5,0.8 notitle
set terminal svg size 900,600 enhanced
set output out.'.svg'
replot
set output
