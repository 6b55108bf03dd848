#!/usr/bin/env python3
"""-ab N -I irradiance at default ambient settings, ours and real rtrace's,
against a converged reference (real rtrace -aa 0 -ad REF_AD -as 0).

usage: oracle_compare.py OURS_RTRACE [ab ...]
Prints per scene and bounce count the mean over three point orders of the RMS error (mean channel, relative to
the mean reference irradiance) of
real rtrace and of ours, and of ours at the reference settings (a check of
the unbiased calculation).
"""
import os, subprocess, sys, math, random

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ORACLE = "/root/.cache/radiance-oracle/1.3.1/pyradiance"
REAL = ORACLE + "/bin/rtrace"
OCONV = ORACLE + "/bin/oconv"
REF_AD = int(os.environ.get("REF_AD", "4096"))
# Each point is traced REF_REPEAT times in a row (later repeats continue the
# random sequence, so they are independent) and the results averaged.
REF_REPEAT = int(os.environ.get("REF_REPEAT", "4"))
env = dict(os.environ, RAYPATH=".:" + ORACLE + "/lib")
work = "/tmp/ambient_compare"
os.makedirs(work, exist_ok=True)


def cornell_rays():
    """Points on the Cornell box's floor, back wall and ceiling, normals inward."""
    rays = []
    for i in range(6):
        for j in range(6):
            a, b = -0.42 + 0.168 * i, -0.42 + 0.168 * j
            rays.append((a, b, -0.5, 0, 0, 1))
            rays.append((a, 0.5, b, 0, -1, 0))
            rays.append((a, b, 0.5, 0, 0, -1))
    return "".join("%g %g %g %g %g %g\n" % r for r in rays)


def scenes():
    out = []
    for name in ["room", "outdoor", "glow_illum", "curved_backfaces", "mirror_seam"]:
        d = os.path.join(REPO, "radiance-scenes", name)
        opts = open(os.path.join(d, "rtrace.opt")).read().split() if os.path.exists(os.path.join(d, "rtrace.opt")) else []
        out.append((name, [os.path.join(d, "scene.rad")], open(os.path.join(d, "irradiance.rays")).read(), opts))
    out.append(("cornell", ["/work/shared/radiance-tests/cornell_box/cornell.rad"], cornell_rays(), []))
    return out


def run(prog, args, octree, rays):
    p = subprocess.run([prog, "-h", "-I"] + args + [octree], input=rays, capture_output=True, text=True, env=env, cwd=work)
    if p.returncode != 0:
        raise RuntimeError(prog + " " + " ".join(args) + ": " + p.stderr)
    return [sum(map(float, l.split()[:3])) / 3 for l in p.stdout.splitlines() if l.strip()]


def run_repeated(prog, args, octree, rays, k):
    lines = [l for l in rays.splitlines() if l.strip()]
    vals = run(prog, args, octree, "".join((l + "\n") * k for l in lines))
    return [sum(vals[i * k:(i + 1) * k]) / k for i in range(len(lines))]


def run_orders(prog, args, octree, rays, orders=3):
    """The mean RMS-relative error over several runs that trace the points
    in different orders (forward, reversed, shuffled): each order places
    the cache's records differently and draws different random numbers, so
    the mean is the expected error rather than one run's luck."""
    lines = [l for l in rays.splitlines() if l.strip()]
    perms = [list(range(len(lines))), list(reversed(range(len(lines))))]
    rnd = random.Random(1)
    while len(perms) < orders:
        p = list(range(len(lines)))
        rnd.shuffle(p)
        perms.append(p)
    results = []
    for p in perms[:orders]:
        vals = run(prog, args, octree, "".join(lines[i] + "\n" for i in p))
        out = [0.0] * len(lines)
        for k, i in enumerate(p):
            out[i] = vals[k]
        results.append(out)
    return results


def mean_err(results, ref):
    return sum(rel_rms(r, ref) for r in results) / len(results)


def rel_rms(xs, ref):
    """RMS error over the points, relative to the mean reference value
    (points inside objects, with a reference of 0, would dominate a
    per-point relative error)."""
    e = [(x - r) ** 2 for x, r in zip(xs, ref)]
    return math.sqrt(sum(e) / len(e)) / (sum(ref) / len(ref))


def main():
    ours = sys.argv[1]
    abs_ = [int(a) for a in sys.argv[2:]] or [1, 2]
    print("| scene | -ab | points | real default | ours default | ours at ref. settings |")
    print("|---|---|---|---|---|---|")
    for name, files, rays, opts in scenes():
        octree = os.path.join(work, name + ".oct")
        with open(octree, "wb") as f:
            subprocess.run([OCONV] + files, stdout=f, check=True, env=env, cwd=work)
        for ab in abs_:
            refargs = opts + ["-ab", str(ab), "-aa", "0", "-ad", str(REF_AD), "-as", "0"]
            ref = run_repeated(REAL, refargs, octree, rays, REF_REPEAT)
            real = run_orders(REAL, opts + ["-ab", str(ab)], octree, rays)
            try:
                mine = run_orders(ours, opts + ["-ab", str(ab)], octree, rays)
                mine_ref = run_repeated(ours, refargs, octree, rays, REF_REPEAT)
                m, mr = "%.4f" % mean_err(mine, ref), "%.4f" % rel_rms(mine_ref, ref)
            except RuntimeError as e:
                m = mr = "fails: " + str(e).strip().splitlines()[-1][:60]
            print("| %s | %d | %d | %.4f | %s | %s |" % (name, ab, len(ref), mean_err(real, ref), m, mr), flush=True)


main()
