gendaylit 6 21 5.2 -W 10 20 -i 60
