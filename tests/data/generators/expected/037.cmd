gensky 3 21
