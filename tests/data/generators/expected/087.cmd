gendaylit 6 21
