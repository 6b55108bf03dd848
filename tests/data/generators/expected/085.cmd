gendaylit 6 21 24 -W 800 100
