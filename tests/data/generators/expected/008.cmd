gensky 12 21 20 -s
