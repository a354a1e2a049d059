# Z against mu_f per Ad (paper's figure 1b)
# Written by fit-eos --plot; data files are beside this script.
# Render: gnuplot fig1b_z_mu.gp  (makes fig1b_z_mu.png and fig1b_z_mu.svg)
if (!exists("out")) out = "fig1b_z_mu"
set terminal pngcairo size 900,600 enhanced
set output out.'.png'
set key outside right
set grid
set logscale x
set format x '10^{%L}'
set xlabel '{/Symbol m}_f'
set ylabel 'Z'
plot 'data.dat' index 0 using 1:4:5 with yerrorbars pt 7 lc 1 title 'Ad = 0.05', \
     'model.dat' index 0 using 1:4 with lines lc 1 notitle, \
     'data.dat' index 1 using 1:4:5 with yerrorbars pt 7 lc 2 title 'Ad = 0.96', \
     'model.dat' index 1 using 1:4 with lines lc 2 notitle, \
     'data.dat' index 2 using 1:4:5 with yerrorbars pt 7 lc 3 title 'Ad = 2.4', \
     'model.dat' index 2 using 1:4 with lines lc 3 notitle, \
     'data.dat' index 3 using 1:4:5 with yerrorbars pt 7 lc 4 title 'Ad = 8', \
     'model.dat' index 3 using 1:4 with lines lc 4 notitle, \
     'data.dat' index 4 using 1:4:5 with yerrorbars pt 7 lc 5 title 'Ad = 16', \
     'model.dat' index 4 using 1:4 with lines lc 5 notitle, \
     'data.dat' index 5 using 1:4:5 with yerrorbars pt 7 lc 6 title 'Ad = 48', \
     'model.dat' index 5 using 1:4 with lines lc 6 notitle
set terminal svg size 900,600 enhanced
set output out.'.svg'
replot
set output
