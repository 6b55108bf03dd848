gendaylit -ang 40 20 -W 600 150 -s
