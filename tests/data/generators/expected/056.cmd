gendaylit 6 21 12 -W 800 100 -O 1
