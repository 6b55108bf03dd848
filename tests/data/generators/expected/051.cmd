genbox m b 1 0 1
