#!/usr/bin/env python3
"""Make the ray files of the oracle scenes, deterministically (stdlib only).

For each scene two files are written next to its scene.rad:
  primary.rays     camera rays, one per line "ox oy oz dx dy dz": a grid of
                   pixel positions through the scene's perspective view.vf
                   (the view formula of rpict -vtv, pixel (i, j) sampled at a
                   fixed sub-pixel offset so that no ray runs exactly along a
                   polygon edge of the axis-aligned scenes);
  irradiance.rays  rtrace -I records "px py pz nx ny nz": grids of points
                   on surfaces, each with that surface's normal.

Usage: python3 tests/oracle/make_rays.py [--check]
  --check   regenerate in memory and fail if any file on disk differs.
Run from anywhere; paths are relative to this file.
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SCENES = os.path.join(REPO, "radiance-scenes")

# Sub-pixel offset of each sample (fractions of a pixel): irrational-ish
# values keep rays off the symmetric edges of the scenes.
OFF_X, OFF_Y = 0.3819660, 0.6180340


def patch(origin, u, v, normal, nu, nv):
    """A grid of nu x nv points on the parallelogram origin + s*u + t*v."""
    return (origin, u, v, normal, nu, nv)


# Per scene: grid size of primary rays, and surface patches for -I points.
CONFIG = {
    "room": {
        "grid": (16, 12),
        "patches": [
            patch((0.1, 0.1, 0), (3.8, 0, 0), (0, 4.8, 0), (0, 0, 1), 8, 8),   # floor
            patch((0.1, 4.999, 0.1), (3.8, 0, 0), (0, 0, 2.5), (0, -1, 0), 6, 4),  # north wall
            patch((0.001, 0.2, 0.2), (0, 4.6, 0), (0, 0, 2.3), (1, 0, 0), 6, 4),   # west wall
            patch((1.05, 1.0, 1.3), (1.0, 0, 0), (0, 1.0, 0), (0, 0, 1), 4, 4),   # work plane
        ],
    },
    "outdoor": {
        "grid": (16, 12),
        "patches": [
            patch((-6, -3, 0), (12, 0, 0), (0, 8.9, 0), (0, 0, 1), 10, 8),      # ground
            patch((-3.9, 5.999, 0.1), (7.8, 0, 0), (0, 0, 2.0), (0, -1, 0), 6, 3),  # wall face
            patch((-1.95, 2.05, 1.5), (1.4, 0, 0), (0, 1.4, 0), (0, 0, 1), 3, 3),  # block top
            patch((-0.5, 2.05, 0.05), (0, 1.4, 0), (0, 0, 1.4), (1, 0, 0), 3, 3),  # block east
        ],
    },
    "glow_illum": {
        "grid": (16, 12),
        "patches": [
            patch((0.1, 0.1, 0), (2.8, 0, 0), (0, 2.8, 0), (0, 0, 1), 9, 9),     # floor
            patch((1.25, 1.05, 0.75), (0.9, 0, 0), (0, 0.9, 0), (0, 0, 1), 3, 3),  # table
            patch((2.999, 0.1, 0.1), (0, 2.8, 0), (0, 0, 2.3), (-1, 0, 0), 6, 4),  # east wall
            patch((0.1, 2.999, 0.1), (2.8, 0, 0), (0, 0, 2.3), (0, -1, 0), 6, 4),  # north wall
        ],
    },
    "mirror_seam": {
        "grid": (16, 12),
        "patches": [
            patch((0.1, 0.1, 0), (3.8, 0, 0), (0, 3.8, 0), (0, 0, 1), 9, 9),     # floor
            patch((0.006, 1.1, 0.7), (0, 1.8, 0), (0, 0, 1.4), (1, 0, 0), 5, 5),   # on the mirror
            patch((1.25, 2.999, 0.25), (1.5, 0, 0), (0, 0, 1.5), (0, -1, 0), 5, 5),  # screen front
            patch((3.999, 0.1, 0.1), (0, 3.8, 0), (0, 0, 2.8), (-1, 0, 0), 4, 4),  # east wall
        ],
    },
    "curved_backfaces": {
        "grid": (16, 12),
        "patches": [
            patch((-4, -4, 0), (8, 0, 0), (0, 8, 0), (0, 0, 1), 9, 9),           # floor
            patch((-1.15, 0.299, 0.15), (0.9, 0, 0), (0, 0, 0.9), (0, -1, 0), 3, 3),  # screen
            patch((0.15, 0.201, 0.15), (0.8, 0, 0), (0, 0, 0.9), (0, 1, 0), 3, 3),   # screen_back's front
            patch((-2.6, 1.4, 0.01), (0.8, 0, 0), (0, 1.6, 0), (0, 0, 1), 3, 4),  # inside the tube
        ],
    },
    "ashik": {
        "grid": (16, 12),
        "patches": [
            patch((-2.9, -2.9, 0), (5.8, 0, 0), (0, 5.8, 0), (0, 0, 1), 9, 9),   # the tiles
            patch((-2.9, -2.9, 0), (5.8, 0, 0), (0, 5.8, 0), (0, 0, -1), 4, 4),  # their undersides
        ],
    },
    "meshes": {
        "grid": (20, 15),
        "patches": [
            patch((-2.9, -2.9, 0), (5.8, 0, 0), (0, 5.8, 0), (0, 0, 1), 10, 10),     # floor, with the meshes' shadows
            patch((-2.9, 2.999, 0.05), (5.8, 0, 0), (0, 0, 2.4), (0, -1, 0), 6, 4),  # back wall
        ],
    },
    # Radiance's Cornell box (../shared/radiance-tests/cornell_box): the view
    # is that of its cornell.vf; the rays are ours.
    "cornell": {
        "dir": os.path.join(HERE, "cornell"),
        "view": "-vtv -vp 0.49 0 0 -vd -1 0 0 -vu 0 0 1 -vh 80 -vv 80",
        "grid": (16, 16),
        "patches": [
            patch((-0.45, -0.45, -0.5), (0.9, 0, 0), (0, 0.9, 0), (0, 0, 1), 8, 8),   # floor
            patch((-0.499, -0.45, -0.45), (0, 0.9, 0), (0, 0, 0.9), (1, 0, 0), 6, 6),  # back wall
        ],
    },
}


def parse_view(words):
    view = {"vp": (0.0, 0.0, 0.0), "vd": (0.0, 1.0, 0.0), "vu": (0.0, 0.0, 1.0),
            "vh": 45.0, "vv": 45.0, "vt": "v"}
    i = 0
    while i < len(words):
        w = words[i]
        if w.startswith("-vt"):
            view["vt"] = w[3:]
            i += 1
        elif w in ("-vp", "-vd", "-vu"):
            view[w[1:]] = tuple(float(x) for x in words[i + 1:i + 4])
            i += 4
        elif w in ("-vh", "-vv"):
            view[w[1:]] = float(words[i + 1])
            i += 2
        else:
            i += 1
    if view["vt"] != "v":
        raise SystemExit("make_rays.py: only perspective (-vtv) views are supported")
    return view


def sub(a, b): return tuple(x - y for x, y in zip(a, b))
def add(a, b): return tuple(x + y for x, y in zip(a, b))
def mul(a, s): return tuple(x * s for x in a)
def cross(a, b): return (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
def unit(a):
    n = math.sqrt(sum(x * x for x in a))
    return tuple(x / n for x in a)


def fmt(values):
    return " ".join("%.7g" % v for v in values)


def primary_rays(view, nx, ny):
    d = unit(view["vd"])
    h = unit(cross(d, unit(view["vu"])))
    v = cross(h, d)
    hn = 2 * math.tan(math.radians(view["vh"]) / 2)
    vn = 2 * math.tan(math.radians(view["vv"]) / 2)
    lines = []
    for j in range(ny - 1, -1, -1):          # top scanline first, as rpict
        for i in range(nx):
            x = (i + OFF_X) / nx - 0.5
            y = (j + OFF_Y) / ny - 0.5
            w = add(d, add(mul(h, x * hn), mul(v, y * vn)))
            lines.append(fmt(view["vp"] + unit(w)))
    return lines


def irradiance_points(patches):
    lines = []
    for origin, u, v, normal, nu, nv in patches:
        for b in range(nv):
            for a in range(nu):
                s = (a + 0.5) / nu
                t = (b + 0.5) / nv
                p = add(origin, add(mul(u, s), mul(v, t)))
                lines.append(fmt(p + unit(normal)))
    return lines


def outputs():
    for name, cfg in CONFIG.items():
        sdir = cfg.get("dir", os.path.join(SCENES, name))
        if "view" in cfg:
            words = cfg["view"].split()
        else:
            with open(os.path.join(sdir, "view.vf")) as f:
                words = f.read().split()
        view = parse_view(words)
        prim = primary_rays(view, *cfg["grid"])
        irr = irradiance_points(cfg["patches"])
        yield os.path.join(sdir, "primary.rays"), "\n".join(prim) + "\n"
        yield os.path.join(sdir, "irradiance.rays"), "\n".join(irr) + "\n"


def main():
    check = "--check" in sys.argv[1:]
    bad = 0
    for path, text in outputs():
        if check:
            try:
                with open(path) as f:
                    old = f.read()
            except OSError:
                old = None
            if old != text:
                print("differs: " + os.path.relpath(path, REPO))
                bad += 1
        else:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(text)
            print("wrote %s (%d rays)" % (os.path.relpath(path, REPO), text.count("\n")))
    if bad:
        sys.exit(1)


if __name__ == "__main__":
    main()
