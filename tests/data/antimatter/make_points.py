#!/usr/bin/env python3
"""Writes the -I point files of tests/antimatter.rs: rows of
`x y z nx ny nz` on surfaces of the scenes (make_scenes.py)."""
import os

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "rays")
os.makedirs(HERE, exist_ok=True)


def grid(x0, x1, y0, y1, z, n, normal=(0, 0, 1)):
    rows = []
    for i in range(n):
        for j in range(n):
            x = x0 + (x1 - x0) * (i + 0.5) / n
            y = y0 + (y1 - y0) * (j + 0.5) / n
            rows.append(f"{x:.6g} {y:.6g} {z:.6g} {normal[0]} {normal[1]} {normal[2]}")
    return rows


POINTS = {
    # The box top around both holes, and the floor beside the box.
    "hole_points": grid(-1, 1, -1, 1, 1.0001, 16) + grid(-3, 3, -3, -1.1, -1.1999, 12),
    # The floor under the plate (lit through the hole) and beyond it.
    "plate_points": grid(-2.5, 2.5, -2.5, 2.5, 0.0001, 32),
    # The floor under the plate of the area light.
    "area_points": grid(-1.5, 2, -1.5, 1.5, 0.0001, 24),
}

for name, rows in POINTS.items():
    with open(os.path.join(HERE, f"{name}.txt"), "w") as f:
        f.write("\n".join(rows) + "\n")
