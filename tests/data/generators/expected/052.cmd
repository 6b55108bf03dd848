genbox m b 1 1 1 x
