#!/usr/bin/env python3
"""Writes the ray files of tests/mist.rs (run by regenerate.sh).

boxes_view.rays  a view of the three mist boxes of boxes.rad from the
                 front and above, and horizontal rays through all three
                 that leave the scene
boxes_irr.rays   -I points on the ground under and beside the boxes
room_view.rays   rays from a view point in the room outside the box of
                 mist, over the east wall (through the spotlight's beam),
                 then rays from a point inside the box of mist; each ray is
                 repeated `REPEAT` times (the scattering is Monte Carlo:
                 the test compares means)
room_dirs.rays   the directions of room_view.rays, each once
room_irr.rays    -I points on the floor of the room, inside and outside the
                 box of mist
glass_view.rays  rays through glass.rad's dielectric ball and interface slab

With --check it writes nothing and fails if a ray file differs from what it
would write.
"""
import io
import math
import os
import sys

CHECK = "--check" in sys.argv[1:]
os.chdir(os.path.dirname(os.path.abspath(__file__)))
STALE = []


class Out(io.StringIO):
    """A ray file being written (or, with --check, compared)."""

    def __init__(self, name):
        super().__init__()
        self.name = name

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if CHECK:
            with open(self.name) as f:
                if f.read() != self.getvalue():
                    STALE.append(self.name)
        else:
            with open(self.name, "w") as f:
                f.write(self.getvalue())

REPEAT = 16


def unit(x, y, z):
    n = math.sqrt(x * x + y * y + z * z)
    return x / n, y / n, z / n


def ray(o, t):
    d = unit(t[0] - o[0], t[1] - o[1], t[2] - o[2])
    return "%g %g %g %.6f %.6f %.6f" % (o + d)


with Out("boxes_view.rays") as f:
    eye = (0, -8, 3)
    for j in range(6):
        for i in range(17):
            print(ray(eye, (-4 + i * 0.5, -1.25 + j * 0.5, 0)), file=f)
    for k in range(9):
        print("-6 %g %g 1 0 0" % (-0.8 + k * 0.2, 0.2 + k * 0.2), file=f)

with Out("boxes_irr.rays") as f:
    for y in (-0.5, 0.5):
        for i in range(17):
            print("%g %g 0 0 0 1" % (-4 + i * 0.5, y), file=f)

room = []
eye = (-2.8, -1.8, 1.6)
for j in range(10):
    for i in range(15):
        room.append(ray(eye, (3, -1.9 + i * 3.8 / 14, 0.1 + j * 2.8 / 9)))
inside = (1.8, 1.0, 1.2)
for j in range(5):
    for i in range(10):
        room.append(ray(inside, (-3, -1.9 + i * 3.8 / 9, 0.1 + j * 2.8 / 4)))
with Out("room_view.rays") as f:
    for r in room:
        for _ in range(REPEAT):
            print(r, file=f)
with Out("room_dirs.rays") as f:
    for r in room:
        print(r, file=f)

with Out("room_irr.rays") as f:
    for y in (-1, 0.6):
        for i in range(23):
            print("%g %g 0 0 0 1" % (-2.75 + i * 0.25, y), file=f)

with Out("glass_view.rays") as f:
    for j in range(7):
        for i in range(9):
            print(ray((0, -3.5, 1.5), (-0.8 + i * 0.2, 0, 0.2 + j * 0.2)), file=f)
    for i in range(9):
        print("%g 0.3 4 0 0 -1" % (-1.6 + i * 0.4), file=f)

if STALE:
    sys.exit("rays.py: not what it writes: " + ", ".join(STALE))
