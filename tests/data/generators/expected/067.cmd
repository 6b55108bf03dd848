gendaylit 3 21 10 -E 2000
