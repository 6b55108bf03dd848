gendaylit 3 21 10 -P 1.1 .15
