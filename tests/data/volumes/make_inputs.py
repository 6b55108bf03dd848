#!/usr/bin/env python3
"""Writes the OBJ inputs of the volume cases (tests/volumes.rs):
mesh/blob.obj, a lumpy closed surface of revolution with vertex normals,
texture coordinates and two materials (usemtl red / blue), as quads;
instance/cube.obj, a unit box without normals or (u, v).
--check: exit 1 if the committed file differs from what this writes."""
import math, os, sys

def blob():
    n, m = 24, 16
    out = []
    vs, vn, vt = [], [], []
    for i in range(n + 1):
        th = math.pi * i / n
        for j in range(m):
            ph = 2 * math.pi * j / m
            r = 1 + 0.1 * math.cos(3 * ph)
            vs.append((r * math.sin(th) * math.cos(ph), r * math.sin(th) * math.sin(ph), math.cos(th)))
            vn.append((math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)))
            vt.append((j / m, i / n))
    out += ['v %.6f %.6f %.6f' % v for v in vs]
    out += ['vn %.6f %.6f %.6f' % v for v in vn]
    out += ['vt %.6f %.6f' % v for v in vt]
    for i in range(n):
        out.append('usemtl ' + ('red' if i < n // 2 else 'blue'))
        for j in range(m):
            a, b = i * m + j + 1, i * m + (j + 1) % m + 1
            c, d = (i + 1) * m + (j + 1) % m + 1, (i + 1) * m + j + 1
            out.append('f ' + ' '.join('%d/%d/%d' % (k, k, k) for k in (a, d, c, b)))
    return '\n'.join(out) + '\n'

def cube():
    """A unit box as six quads (two of them as n-gons split by obj2mesh),
    without normals or texture coordinates, with a face given by negative
    indices."""
    v = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    out = ['v %g %g %g' % p for p in v]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3)]
    out += ['f ' + ' '.join(map(str, f)) for f in faces]
    out.append('f -7 -5 -1 -3')  # +x side: 2 4 8 6
    return '\n'.join(out) + '\n'

here = os.path.dirname(os.path.abspath(__file__))
files = {os.path.join(here, 'mesh', 'blob.obj'): blob(), os.path.join(here, 'instance', 'cube.obj'): cube()}
for path, text in files.items():
    if '--check' in sys.argv:
        if open(path).read() != text:
            sys.exit('%s is not what make_inputs.py writes' % path)
    else:
        open(path, 'w').write(text)
