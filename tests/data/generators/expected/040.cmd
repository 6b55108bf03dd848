gensky 3 21 +12EST
