gendaylit 6 21 12 -W 0 0
