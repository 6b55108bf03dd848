gensky 12 21 8 +i -a 51.5 -o 0 -m 0
