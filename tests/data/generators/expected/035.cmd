gensky 13 1 12
