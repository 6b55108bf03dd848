#!/usr/bin/env python3
"""Writes each case's rays.txt (view rays) and irradiance.rays (points
with their surface normals) for tests/virtual_sources.rs."""
import math, os

here = os.path.dirname(os.path.abspath(__file__))

def grid(x0, x1, y0, y1, n):
    for i in range(n):
        for j in range(n):
            yield x0 + (x1 - x0) * (i + 0.5) / n, y0 + (y1 - y0) * (j + 0.5) / n

def views(eye, targets):
    out = []
    for t in targets:
        d = [t[k] - eye[k] for k in range(3)]
        l = math.sqrt(sum(c * c for c in d))
        out.append("%g %g %g %.6f %.6f %.6f" % (*eye, *(c / l for c in d)))
    return out

def write(case, rays, points):
    with open(os.path.join(here, case, "rays.txt"), "w") as f:
        f.write("\n".join(rays) + "\n")
    with open(os.path.join(here, case, "irradiance.rays"), "w") as f:
        f.write("\n".join(points) + "\n")

# lamp and facing: a floor from -4 to 4, mirrors at x = 2 (and -2).
for case in ("lamp", "facing"):
    pts = ["%g %g 0.001 0 0 1" % p for p in grid(-3.5, 3.5, -3.5, 3.5, 7)]
    pts += ["-0.5 %g 1.2 0 0 1" % y for y in (-1, 0, 1)]
    targets = [(x, y, 0) for x, y in grid(-3, 3, -3, 3, 5)] + [(2, y, 1.5) for y in (-1, 0.5, 2)]
    write(case, views((0, -4, 1.5), targets), pts)

# shelf: the ceiling and floor of a 6 x 5 x 3 room, the shelf's top.
pts = ["%g %g 2.999 0 0 -1" % p for p in grid(0.2, 5.8, 0.2, 4.8, 6)]
pts += ["%g %g 0.001 0 0 1" % p for p in grid(0.2, 5.8, 0.2, 4.8, 4)]
pts += ["%g %g 2.101 0 0 1" % p for p in grid(1.1, 4.9, 0.1, 1.1, 2)]
targets = [(x, y, 3) for x, y in grid(0.5, 5.5, 0.5, 4.5, 5)] + [(3, 0.6, 2.1), (2, 0, 2)]
write("shelf", views((3, 4.5, 1.5), targets), pts)

# prism: the ceiling and floor of a 6 x 5 x 3 room, views of the films.
pts = ["%g %g 2.999 0 0 -1" % p for p in grid(0.2, 5.8, 0.2, 4.8, 6)]
pts += ["%g %g 0.001 0 0 1" % p for p in grid(0.2, 5.8, 0.2, 4.8, 4)]
targets = [(x, y, 3) for x, y in grid(0.5, 5.5, 0.5, 4.5, 4)] + [(2, 0, 2), (4, 0, 1.5), (4, 0, 2.5)]
write("prism", views((3, 4.5, 1.5), targets), pts)

# spot: the ceiling above the floor mirror, the floor, the wall mirror's image.
pts = ["%g %g 2.999 0 0 -1" % p for p in grid(-1, 4, -1, 4.5, 7)]
pts += ["%g %g 0.001 0 0 1" % p for p in grid(-1, 3.9, -1, 4.5, 4)]
targets = [(x, y, 3) for x, y in grid(-1, 4, -1, 4, 4)] + [(1.5, 2, 0), (4, 2, 1.5)]
write("spot", views((0, 0, 1.5), targets), pts)
