#!/usr/bin/env python3
"""Golden rays for tests/geometry.rs, traced by real Radiance rtrace.

For each object in shapes.rad: build a one-object octree with oconv, trace
primary rays (random origins around and inside the object, aimed at random
points of its box), then from every primary hit point P (as rtrace computed
it, in double precision) trace rays that start on the surface: continuing
along the ray, in a random direction, and a grazing ray tangent at P.
Writes <name>.golden: '#obj <object line>' then 'ox oy oz dx dy dz L nx ny nz'
with L = 1e10 for a miss.
"""
import math, os, random, struct, subprocess, sys, tempfile

BIN = os.environ.get("RADIANCE_BIN", "/root/.cache/radiance-oracle/1.3.1/pyradiance/bin")
HERE = os.path.dirname(os.path.abspath(__file__))

def unit(v):
    l = math.sqrt(sum(x * x for x in v))
    return [x / l for x in v]

def cross(a, b):
    return [a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0]]

def rtrace(oct, rays, outs):
    inp = "".join("%.17g %.17g %.17g %.17g %.17g %.17g\n" % tuple(o + d) for o, d in rays)
    env = dict(os.environ, RAYPATH=".:" + os.path.join(os.path.dirname(BIN), "lib"))
    out = subprocess.run([BIN + "/rtrace", "-h", "-w", "-ab", "0", "-fad", "-o" + outs, oct],
                         input=inp.encode(), capture_output=True, check=True, env=env).stdout
    n = len(outs) * 3 - (2 if "L" in outs else 0)
    vals = struct.unpack("%dd" % (len(out) // 8), out)
    assert len(vals) == n * len(rays), (len(vals), n, len(rays))
    return [vals[i*n:(i+1)*n] for i in range(len(rays))]

def box(bounds_out):
    lo, hi = [], []
    for line in bounds_out.splitlines():
        f = line.split()
        if len(f) == 6:
            return [float(f[0]), float(f[2]), float(f[4])], [float(f[1]), float(f[3]), float(f[5])]
    raise SystemExit("getbbox failed")

def main():
    lines = [l.strip() for l in open(os.path.join(HERE, "shapes.rad")) if l.strip()]
    for k, line in enumerate(lines):
        name = line.split()[2]
        rng = random.Random(1000 + k)
        with tempfile.TemporaryDirectory() as tmp:
            rad, oct = os.path.join(tmp, "s.rad"), os.path.join(tmp, "s.oct")
            open(rad, "w").write(line + "\n")
            with open(oct, "wb") as f:
                subprocess.run([BIN + "/oconv", "-w", rad], stdout=f, check=True)
            lo, hi = box(subprocess.run([BIN + "/getbbox", "-h", "-w", rad], capture_output=True,
                                        text=True, check=True).stdout)
            ext = [h - l for l, h in zip(lo, hi)]
            big = max(ext)
            pt = lambda s: [l - s * e + rng.random() * (1 + 2 * s) * e for l, e in zip(lo, ext)]
            # origins: the box made at least 0.4 of its largest side thick (flat shapes)
            opt = lambda s: [l + e / 2 - (1 + 2 * s) * f / 2 + rng.random() * (1 + 2 * s) * f
                             for l, e, f in ((l, e, max(e, 0.4 * big)) for l, e in zip(lo, ext))]
            prim = []
            for i in range(80):
                o = opt(1.5 if i % 3 else 0.2)
                d = [a - b for a, b in zip(pt(0.1), o)]
                if sum(x * x for x in d) < 1e-12:
                    continue
                prim.append((o, unit(d)))
            res = rtrace(oct, prim, "LNp")
            rays = list(prim)
            for (o, d), r in zip(prim, res):
                if r[0] >= 1e9:
                    continue
                p, n = list(r[4:7]), list(r[1:4])
                rays.append((p, d))  # continue through the surface
                rays.append((p, unit([rng.gauss(0, 1) for _ in range(3)])))  # leave in any direction
                t = unit(cross(n, unit([rng.gauss(0, 1) for _ in range(3)])))
                rays.append(([a - 2 * b for a, b in zip(p, t)], t))  # graze tangent at p
            out = rtrace(oct, rays, "LN")
        with open(os.path.join(HERE, name + ".golden"), "w") as f:
            f.write("#obj " + line + "\n")
            for (o, d), r in zip(rays, out):
                f.write(" ".join("%.17g" % x for x in (o + d + list(r))) + "\n")
        print(name, len(rays), "rays", sum(1 for r in out if r[0] < 1e9), "hits", file=sys.stderr)

main()
