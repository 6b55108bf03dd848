gendaylit 6 21 12 -L 200000 100
