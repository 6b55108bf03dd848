gensky -ang 30 -60 +s -R 500
