gendaylit 3 21 10 -P 3 .2
