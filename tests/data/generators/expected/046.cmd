genbox red box 1 2 3 -r .1
