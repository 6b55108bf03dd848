gendaylit -ang 40 20 -P 6 .3
