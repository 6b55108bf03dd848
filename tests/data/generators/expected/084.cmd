gendaylit 13 21 12 -W 800 100
