gensky 2 29 11.5 -a 0 -o 0 -m 0 -y 2024
