gendaylit 6 21 2 -W 800 100
