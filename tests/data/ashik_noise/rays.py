#!/usr/bin/env python3
"""Rays of the ashik2 noise case (rays.txt): points on the tiles and, on
each sphere, its centre's line of sight and three points off it, each seen
from four origins in front of the wall."""
import math
tiles = [(-2, -1, 0), (-1.5, 1.5, 0), (-0.5, -0.5, 0), (0.5, -1.5, 0), (1.5, -0.8, 0), (2.2, 0.5, 0),
         (0.8, 2.2, 0), (-2.4, 2.4, 0)]
spheres = [(-1.2, 0.5, 0.6, 0.6), (1.3, 0.8, 0.5, 0.5), (0.2, 1.9, 0.4, 0.4)]
offsets = [(0, 0), (0.6, 0), (-0.5, 0.3), (0.2, -0.6)]
origins = [(0, -5, 2.5), (-3, -4, 1.2), (3, -4, 3.5), (0.5, -2, 4)]
targets = tiles + [(cx + r * a, cy, cz + r * b) for (cx, cy, cz, r) in spheres for (a, b) in offsets]
for (tx, ty, tz) in targets:
    for (ox, oy, oz) in origins:
        dx, dy, dz = tx - ox, ty - oy, tz - oz
        n = math.sqrt(dx * dx + dy * dy + dz * dz)
        print(f"{ox} {oy} {oz} {dx/n:.6f} {dy/n:.6f} {dz/n:.6f}")
