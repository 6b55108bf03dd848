gendaylit 6 21 12 -W 2000 100
