gensky -ang 10 100 -s -t 5
