genbox red box 1 2 3 -b .1 -i
