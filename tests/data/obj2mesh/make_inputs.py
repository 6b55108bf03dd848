#!/usr/bin/env python3
"""Write the OBJ and material inputs of the obj2mesh/obj2rad golden tests.

Our own inputs (nothing is copied from Radiance). Run from this directory;
regenerate.sh then records real obj2mesh's outputs for them."""
import gzip
import math

def write(name, text):
      with open(name, "w", newline="") as f:
          f.write(text)

# Triangles with positions only, and a comment, group and object lines.
write("plain.obj", """# plain triangles
o thing
g part1
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0.5 0.5 1
f 1 2 3
f 1 3 4
f 1 2 5
f 2 3 5
f 3 4 5
f 4 1 5
""")

# Normals and texture coordinates: a bent (smoothed) strip, a flat one,
# triangles whose normals all point the other way (flat and bent), a
# triangle with uvs only on two corners, v//vn and v/vt forms.
lines = ["# normals and uvs"]
for j in range(4):
      for i in range(6):
          x, y = i * 0.5, j * 0.5
          z = 0.2 * math.sin(x) * math.cos(y)
          lines.append("v %.6f %.6f %.6f" % (x, y, z))
          lines.append("vt %.4f %.4f" % (x / 2.5, y / 1.5))
          nx, ny = -0.2 * math.cos(x) * math.cos(y), 0.2 * math.sin(x) * math.sin(y)
          n = math.sqrt(nx * nx + ny * ny + 1)
          lines.append("vn %.6f %.6f %.6f" % (nx / n, ny / n, 1 / n))
def idx(i, j):
      return j * 6 + i + 1
for j in range(3):
      for i in range(5):
          a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
          if j == 0:
              lines.append("f %d/%d/%d %d/%d/%d %d/%d/%d" % (a, a, a, b, b, b, c, c, c))
              lines.append("f %d/%d/%d %d/%d/%d %d/%d/%d" % (a, a, a, c, c, c, d, d, d))
          elif j == 1:
              lines.append("f %d//%d %d//%d %d//%d %d//%d" % (a, a, b, b, c, c, d, d))
          else:
              lines.append("f %d/%d %d/%d %d/%d" % (a, a, b, b, c, c))
              lines.append("f %d %d/%d %d/%d" % (a, c, c, d, d))
# flat normals, and reversed ones
lines += ["v 5 0 0", "v 6 0 0", "v 6 1 0", "v 5 1 0",
            "vn 0 0 1", "vn 0 0 -1", "vn 0.1 0 -1", "vn 0 0 3"]
lines.append("f -4//-1 -3//-4 -2//-4")
lines.append("f -4//-3 -3//-3 -2//-3")
lines.append("f -4//-3 -2//-2 -1//-3")
lines.append("f -3/1/-3 -2/2/-3 -1/3/-3")
write("smooth.obj", "\n".join(lines) + "\n")

# Quads, n-gons (convex, concave, clockwise), a self-intersecting bowtie,
# colinear corners, a face with a repeated vertex, a degenerate face.
write("ngons.obj", """v 0 0 0
v 2 0 0
v 2 1 0
v 0 1 0
v 3 0 0
v 4 0 0.5
v 4.5 1 1
v 3.5 2 1
v 2.5 1 0.5
v 0 0 2
v 2 0 2
v 2 2 2
v 1 1 2
v 0 2 2
v 5 5 0
v 6 6 0
v 5 6 0
v 6 5 0
v 0 0 5
v 1 0 5
v 2 0 5
v 2 1 5
v 0 1 5
f 1 2 3 4
f 5 6 7 8 9
f 10 11 12 13 14
f 14 13 12 11 10
f 15 16 17 18
f 19 20 21 22 23
f 1 2 2 3
f 1 2 20 21
f 19 20 21
""")

# Materials by usemtl and group names, void, and a face before any.
write("mats.mat", """void plastic red
0
0
5 .8 .1 .1 0 0

void plastic green
0
0
5 .1 .8 .1 0 0

void metal blue
0
0
5 .1 .1 .8 .5 0

red plastic unused
0
0
5 .5 .5 .5 0 0

void plastic part2
0
0
5 .3 .3 .3 0 0
""")
mlines = []
for j in range(12):
      for i in range(12):
          mlines.append("v %d %d %g" % (i, j, ((i * 7 + j * 3) % 5) * 0.1))
def mi(i, j):
      return j * 12 + i + 1
names = ["usemtl red", "usemtl green", "usemtl blue", "g part2", "usemtl green"]
k = 0
for j in range(11):
      for i in range(11):
          if (i + j) % 7 == 0:
              mlines.append(names[k % len(names)])
              if names[k % len(names)] == "g part2":
                  mlines.append("usemtl")
              k += 1
          mlines.append("f %d %d %d %d" % (mi(i, j), mi(i + 1, j), mi(i + 1, j + 1), mi(i, j + 1)))
write("mats.obj", "usemtl red\n" + "\n".join(mlines) + "\n")
write("voidmix.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl red\nf 1 2 3\nusemtl void\nf 1 3 4\n")
write("undefined.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl nosuch\nf 1 2 3\n")

# Negative (relative) indices throughout.
nl = []
for q in range(5):
      nl += ["v %d 0 0" % q, "v %d 1 0" % q, "v %d 1 1" % q, "vt 0 0", "vt 1 0", "vt 1 1", "vn 0 -1 1"]
      nl.append("f -3/-3/-1 -2/-2/-1 -1/-1/-1")
      nl.append("f -1 -2 -3")
write("negative.obj", "\n".join(nl) + "\n")

# Degenerate triangles (zero area, colinear with normals), unknown
# statements, CRLF line ends and a continued line.
write("degenerate.obj", "v 0 0 0\r\nv 1 0 0\r\nv 2 0 0\r\nv 1 1 0\r\nvn 0 0 1\r\n"
        "mtllib x.mtl\r\ns 1\r\nf 1 2 3\r\nf 1//1 2//1 3//1\r\nf 1 2 \\\r\n 4\r\nf 2 2 4\r\nusemap pic\r\nf 1 2 4 3\r\n")

# Errors: an index out of range, a bad vertex, too few vertices, a zero
# normal, a bad face.
write("err_range.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\n\nf 1 2 3\nf 1 2 4\n")
write("err_vertex.obj", "v 0 0 0\nv 1 0 x\n")
write("err_few.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n")
write("err_normal.obj", "v 0 0 0\nvn 0 0 0\n")
write("err_face.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 7\n")

# Bumpy tori with normals and uvs: big (2·180·140 = 50400 triangles, so
# that many patches and joiners occur) and medium (4800, for the -n and -r
# variants), written gzipped.
def torus(name, N, M):
    bl = []
    R, r = 3.0, 1.0
    for j in range(M):
        for i in range(N):
            u, v = 2 * math.pi * i / N, 2 * math.pi * j / M
            rr = r + 0.05 * math.sin(7 * u) * math.cos(5 * v)
            x = (R + rr * math.cos(v)) * math.cos(u)
            y = (R + rr * math.cos(v)) * math.sin(u)
            z = rr * math.sin(v)
            bl.append("v %.6f %.6f %.6f" % (x, y, z))
            bl.append("vn %.5f %.5f %.5f" % (math.cos(v) * math.cos(u), math.cos(v) * math.sin(u), math.sin(v)))
            bl.append("vt %.5f %.5f" % (i / N, j / M))
    def bi(i, j):
        return (j % M) * N + (i % N) + 1
    for j in range(M):
        for i in range(N):
            a, b, c, d = bi(i, j), bi(i + 1, j), bi(i + 1, j + 1), bi(i, j + 1)
            bl.append("f %d/%d/%d %d/%d/%d %d/%d/%d" % (a, a, a, b, b, b, c, c, c))
            bl.append("f %d/%d/%d %d/%d/%d %d/%d/%d" % (a, a, a, c, c, c, d, d, d))
    with open(name + ".gz", "wb") as raw:
        with gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="") as f:
            f.write(("\n".join(bl) + "\n").encode())

torus("big.obj", 180, 140)
torus("medium.obj", 60, 40)
