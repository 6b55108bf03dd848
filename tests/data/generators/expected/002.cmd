gensky 6 21 12 -c
