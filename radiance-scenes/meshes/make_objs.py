#!/usr/bin/env python3
"""Writes the OBJ models of this scene (our own), deterministically:
  vase.obj  a vase of revolution with vertex normals and texture
            coordinates, its body and its rim in two materials (usemtl
            glaze, rim), as quads;
  gem.obj   a faceted gem without normals or texture coordinates: an
            octagonal crown of quads and triangles meeting a pointed
            pavilion, some faces given as n-gons, no usemtl.
make.sh turns them into .rtm files with our obj2mesh.
--check: exit 1 if a committed file differs from what this writes."""
import math, os, sys

def vase(n=32, m=20):
    def radius(t):  # profile: foot, belly, neck, lip
        return 0.25 + 0.35 * math.sin(math.pi * t) ** 1.5 + 0.1 * t * t
    out, vs, vn, vt = [], [], [], []
    for i in range(m + 1):
        t = i / m
        r, z = radius(t), 1.2 * t
        dr = (radius(min(1, t + 1e-4)) - radius(max(0, t - 1e-4))) / (2e-4 if 0 < t < 1 else 1e-4)
        for j in range(n):
            a = 2 * math.pi * j / n
            vs.append((r * math.cos(a), r * math.sin(a), z))
            nz = -dr / 1.2
            k = 1 / math.sqrt(1 + nz * nz)
            vn.append((k * math.cos(a), k * math.sin(a), k * nz))
            vt.append((j / n, t))
    out += ['v %.6f %.6f %.6f' % v for v in vs]
    out += ['vn %.6f %.6f %.6f' % v for v in vn]
    out += ['vt %.6f %.6f' % v for v in vt]
    for i in range(m):
        out.append('usemtl ' + ('rim' if i >= m - 2 else 'glaze'))
        for j in range(n):
            a, b = i * n + j + 1, i * n + (j + 1) % n + 1
            c, d = (i + 1) * n + (j + 1) % n + 1, (i + 1) * n + j + 1
            out.append('f ' + ' '.join('%d/%d/%d' % (k, k, k) for k in (a, b, c, d)))
    return '\n'.join(out) + '\n'

def gem(k=8):
    out = ['v 0 0 -0.6']                       # 1: the pavilion's point
    for i in range(k):                          # 2..k+1: the girdle
        a = 2 * math.pi * i / k
        out.append('v %.6f %.6f 0' % (0.5 * math.cos(a), 0.5 * math.sin(a)))
    for i in range(k):                          # k+2..2k+1: the table's rim
        a = 2 * math.pi * (i + 0.5) / k
        out.append('v %.6f %.6f 0.25' % (0.3 * math.cos(a), 0.3 * math.sin(a)))
    for i in range(k):                          # pavilion: triangles to the point
        out.append('f 1 %d %d' % (2 + (i + 1) % k, 2 + i))
    for i in range(k):                          # crown: girdle edge to table rim
        out.append('f %d %d %d' % (2 + i, 2 + (i + 1) % k, k + 2 + i))
        out.append('f %d %d %d' % (k + 2 + i, 2 + (i + 1) % k, k + 2 + (i + 1) % k))
    out.append('f ' + ' '.join(str(k + 2 + i) for i in range(k)))  # the table, one n-gon
    return '\n'.join(out) + '\n'

here = os.path.dirname(os.path.abspath(__file__))
files = {'vase.obj': vase(), 'gem.obj': gem()}
for name, text in files.items():
    path = os.path.join(here, name)
    if '--check' in sys.argv:
        if open(path).read() != text:
            sys.exit('%s is not what make_objs.py writes' % path)
    else:
        open(path, 'w').write(text)
