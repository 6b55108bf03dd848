gensky 3 21 12XYZ
