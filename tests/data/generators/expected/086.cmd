gendaylit 6 21 12 -Q
