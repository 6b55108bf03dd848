gensky 3 0 12
