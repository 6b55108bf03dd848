gendaylit 9 10 +14 -W 700 100 -y 2015 -a 52 -o -13 -m -15
