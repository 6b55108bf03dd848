gendaylit 6 21 12 -W 800 100 -a 23.44 -o 0 -m 0
