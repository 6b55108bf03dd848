gendaylit 9 10 14 -W 300 250 -c
