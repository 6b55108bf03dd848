gensky 6 21 12:30EST -a 40 -o 74 -y 2020
