gendaylit 6 21 4.2 -W 10 20 -i 60
