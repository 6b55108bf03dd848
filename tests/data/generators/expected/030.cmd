gensky -ang -5 0 +s
