gendaylit 3 21 10 -G 500 100 -O 1
