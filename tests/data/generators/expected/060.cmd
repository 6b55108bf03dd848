gendaylit 3 21 10 -L 80000 15000 -a 45 -o 10 -m 15
