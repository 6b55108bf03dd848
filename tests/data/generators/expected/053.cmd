genbox m b 1 1 1 -b 0
