gensky -ang 45 30 +s -b 20 -g .5
