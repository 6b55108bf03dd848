gensky 12 21 3 -c -a 45 -o 90 -m 90
