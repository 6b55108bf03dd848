gensky 9 1 15cest -a 48.1 -o -11.6 -m -15
