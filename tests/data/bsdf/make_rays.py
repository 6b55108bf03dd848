"""View rays and -I points of tests/bsdf.rs (fixed seed)."""
import math
import random

random.seed(7)
sun = (-0.6, 0.3, 0.74)
n = math.sqrt(sum(c * c for c in sun))
sun = tuple(c / n for c in sun)
lines = []


def add(o, d):
    n = math.sqrt(sum(c * c for c in d))
    lines.append("%g %g %g %.6f %.6f %.6f" % (o + tuple(c / n for c in d)))


# From inside, through the window toward the sun and around it.
for dy in (-0.15, -0.05, 0, 0.05, 0.15):
    for dz in (-0.15, -0.05, 0, 0.05, 0.15):
        add((1.0, 0.2, 0.6), (sun[0], sun[1] + dy, sun[2] + dz))
# From inside, a fan of directions across the window.
for k in range(40):
    y = random.uniform(-1.9, 1.9)
    z = random.uniform(0.55, 2.45)
    o = (random.uniform(0.5, 4), random.uniform(-2.5, 2.5), random.uniform(0.3, 2.2))
    add(o, (0 - o[0], y - o[1], z - o[2]))
# From outside, toward the window's back.
for k in range(25):
    y = random.uniform(-1.9, 1.9)
    z = random.uniform(0.55, 2.45)
    o = (random.uniform(-4, -0.5), random.uniform(-2.5, 2.5), random.uniform(0.3, 3))
    add(o, (0 - o[0], y - o[1], z - o[2]))
open("view.rays", "w").write("\n".join(lines) + "\n")

pts = []
# On the floor, facing up.
for k in range(30):
    pts.append("%.3f %.3f 0.001 0 0 1" % (random.uniform(0.3, 5.5), random.uniform(-2.8, 2.8)))
# Just inside the window, facing into the room and out through it.
for k in range(10):
    pts.append("0.001 %.3f %.3f 1 0 0" % (random.uniform(-1.9, 1.9), random.uniform(0.6, 2.4)))
    pts.append("0.001 %.3f %.3f -1 0 0" % (random.uniform(-1.9, 1.9), random.uniform(0.6, 2.4)))
# Facing the window from the room.
for k in range(10):
    pts.append("%.3f %.3f %.3f -1 0 0" % (random.uniform(0.5, 4), random.uniform(-1.5, 1.5), random.uniform(0.8, 2)))
open("points.rays", "w").write("\n".join(pts) + "\n")
