genbox m b 1 1
