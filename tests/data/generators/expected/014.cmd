gensky 9 1 15CET -a 48.1 -o -11.6
