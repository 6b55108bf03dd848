gensky -ang 45 30 -u -B 100
