gensky 3 21 10 -a 40 -o 200
