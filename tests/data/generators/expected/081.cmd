gendaylit 6 21 12 -W -5 50
