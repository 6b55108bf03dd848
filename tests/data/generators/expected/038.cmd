gensky 3 21 12 -q
