gensky -ang 60 0 -i -g 0
