gensky 1 15 10JST -a 35.7 -o -139.7
