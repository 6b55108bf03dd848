gendaylit 3 21 10 -E 500 -O 2
