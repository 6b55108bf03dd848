gensky 7 4 14NZST -a -36.8 -o -174.8
