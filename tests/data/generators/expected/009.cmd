gensky 12 21 20 +s -a 60 -o -10 -m -15
