gendaylit 9 10 14 -W 700 100 -C
