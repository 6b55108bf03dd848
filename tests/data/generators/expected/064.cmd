gendaylit 3 21 10 -P 8 .3 -O 1
