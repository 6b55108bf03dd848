gensky 3 21 12 +s -a 37.8 -o 122 -m 120
