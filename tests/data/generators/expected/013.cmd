gensky 9 1 9:15PDT -a 37 -o 122
