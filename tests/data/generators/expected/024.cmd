gensky 6 21 +12 -a 23.44 -c
