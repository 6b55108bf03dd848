gensky 3 21 10 -y 1900
