gensky 7 1 +12 -a 10 -s -y 2010
