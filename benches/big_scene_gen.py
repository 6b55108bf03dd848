#!/usr/bin/env python3
"""Big test scenes for benches/big_scenes.sh (stdlib only, deterministic).

A displaced grid of exactly N triangles over [0,100] x [0,100] (z a sum of
smooth bumps, at most 2.5 high), lit by a sun, written as

  --rad FILE   Radiance polygons: a sun, a grey plastic, N `polygon`s
  --obj FILE   the same triangles as a Wavefront OBJ (shared vertices, no
               materials: the mesh takes its object's modifier)
  --mesh-rad FILE MESHFILE
               the sun, the plastic and one `mesh` object of MESHFILE
  --rays FILE  100000 (--nrays) rays from 20 above the grid down at it,
               every one hitting it

Usage: big_scene_gen.py N [--rad F] [--obj F] [--mesh-rad F MESH] [--rays F]
"""
import argparse
import math
import random

HEADER = """# benches/big_scene_gen.py: a displaced grid of {n} triangles under a sun
void light sunlight
0
0
3 1e5 1e5 9.5e4

sunlight source sun
0
0
4 0.3 0.4 0.85 0.5

void plastic grey
0
0
5 .5 .5 .5 .02 .05
"""


def height(x, y):
    return 1.5 * math.sin(x * 0.3) * math.cos(y * 0.25) + 0.5 * math.sin(x * 1.7 + y * 1.3) + 0.5


def grid(n):
    """Cells per side, and the vertex coordinates, row by row."""
    k = max(1, math.ceil(math.sqrt(n / 2)))
    h = 100.0 / k
    verts = [(i * h, j * h, height(i * h, j * h)) for j in range(k + 1) for i in range(k + 1)]
    return k, verts


def triangles(n, k):
    """Vertex indices (0-based) of the first n triangles, two per cell."""
    done = 0
    for j in range(k):
        for i in range(k):
            a = j * (k + 1) + i
            b, c, d = a + 1, a + k + 2, a + k + 1
            for tri in ((a, b, c), (a, c, d)):
                if done == n:
                    return
                yield tri
                done += 1


def write_rad(path, n, k, verts):
    with open(path, "w") as f:
        f.write(HEADER.format(n=n))
        for t, tri in enumerate(triangles(n, k)):
            p = " ".join("%.6g %.6g %.6g" % verts[v] for v in tri)
            f.write(f"\ngrey polygon t{t}\n0\n0\n9 {p}\n")


def write_obj(path, n, k, verts):
    with open(path, "w") as f:
        f.write(f"# benches/big_scene_gen.py: a displaced grid of {n} triangles\n")
        f.write("".join("v %.6g %.6g %.6g\n" % v for v in verts))
        f.write("".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for (a, b, c) in triangles(n, k)))


def write_mesh_rad(path, n, mesh):
    with open(path, "w") as f:
        f.write(HEADER.format(n=n))
        f.write(f"\ngrey mesh grid\n1 {mesh}\n0\n0\n")


def write_rays(path, nrays):
    rnd = random.Random(12345)
    with open(path, "w") as f:
        for _ in range(nrays):
            ox, oy = rnd.uniform(5, 95), rnd.uniform(5, 95)
            tx, ty = ox + rnd.uniform(-4, 4), oy + rnd.uniform(-4, 4)
            d = (tx - ox, ty - oy, -20.0)
            m = math.sqrt(sum(c * c for c in d))
            f.write("%.6f %.6f 20 %.6f %.6f %.6f\n" % (ox, oy, d[0] / m, d[1] / m, d[2] / m))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("n", type=int, help="number of triangles")
    ap.add_argument("--rad")
    ap.add_argument("--obj")
    ap.add_argument("--mesh-rad", nargs=2, metavar=("FILE", "MESH"))
    ap.add_argument("--rays")
    ap.add_argument("--nrays", type=int, default=100000)
    a = ap.parse_args()
    if a.rad or a.obj:
        k, verts = grid(a.n)
        if a.rad:
            write_rad(a.rad, a.n, k, verts)
        if a.obj:
            write_obj(a.obj, a.n, k, verts)
    if a.mesh_rad:
        write_mesh_rad(a.mesh_rad[0], a.n, a.mesh_rad[1])
    if a.rays:
        write_rays(a.rays, a.nrays)


if __name__ == "__main__":
    main()
