gensky -ang 45 30 +i -r 1e6
