gendaylit 3 21 10 -L 50000 20000
