#!/usr/bin/env python3
"""Rays of the material cases (rays.txt in each folder): points on the
floor polygons seen from seven directions from above and below, then rays
at the two spheres from several directions, some off-centre.

`rays.py ashik` prints the ashik cases' rays instead: more points and
views on its six tiles, and rays at its six far spheres."""
import math
import sys


def tiles(pts, views):
    for (x, y) in pts:
        for (dx, dy, dz) in views:
            for side in (1, -1):
                n = math.sqrt(dx * dx + dy * dy + dz * dz)
                ox, oy, oz = x + 3 * dx / n, y + 3 * dy / n, side * 3 * dz / n
                print(f"{ox:.6f} {oy:.6f} {oz:.6f} {-dx/n:.6f} {-dy/n:.6f} {-side*dz/n:.6f}")


def spheres(centres, dirs):
    for (cx, cy, cz, offs) in centres:
        for (dx, dy, dz) in dirs:
            n = math.sqrt(dx * dx + dy * dy + dz * dz)
            for off in offs:
                print(f"{cx-4*dx/n+off:.6f} {cy-4*dy/n:.6f} {cz-4*dz/n+off:.6f} {dx/n:.6f} {dy/n:.6f} {dz/n:.6f}")


pts = [(-2, 0), (-2, 1.5), (0, -2), (0.3, -1.5), (0.05, 0.1), (0.5, 0.2), (0, 2), (0.4, 1.6), (2, -1), (2, 1)]
views = [(0.3, -0.5, 1), (-0.6, 0.2, 1), (0, 0.1, 1), (0.9, 0.9, 0.6), (-0.2, -0.9, 0.4), (-0.3, 0.4, 0.8), (-0.4, 0.45, 0.8)]
dirs = [(1, 0, 0), (0, 1, 0.3), (-0.5, -1, 0.2), (0.3, 0.2, 1), (1, 1, -0.5), (0.3, -0.4, -0.8)]
if sys.argv[1:] == ["ashik"]:
    tiles(pts[:9] + [(1.5, -2.5), (2, 1), (2.5, 2.2)], views + [(0.6, -0.8, 0.15)])
    centres = [(300, 0, 1.5, .4), (-300, 0, 1.5, .4), (0, -300, 1.5, .5), (0, 300, 1.5, .5),
               (212, 212, 1.5, .5), (-212, -212, 1.5, .5)]
    spheres([(x, y, z, (0, 0.6 * r, -0.8 * r)) for (x, y, z, r) in centres], dirs[:1] + [(-1, 0, 0)] + dirs[1:])
else:
    tiles(pts, views)
    spheres([(0, 0, 1.5, (0, 0.15, -0.2)), (2, 2, 1.5, (0, 0.15, -0.2))], dirs)
