#!/usr/bin/env python3
"""Block-luminance agreement of two Radiance pictures of the same view.

    project_compare.py PVALUE A BLOCK_A B BLOCK_B

PVALUE is real Radiance's pvalue (it decodes the pictures). Each picture is
cut into square blocks (BLOCK_A pixels of A, BLOCK_B pixels of B: give a
picture of half the resolution half the block, so the blocks cover the same
part of the view), each block's mean brightness is taken, and the relative
difference |a - b| / b of every block pair is reported as its median, 90th
percentile and maximum. Used by benches/project.sh (docs/project-benchmark.md).
"""
import subprocess
import sys


def blocks(pvalue, path, size):
    size_line = subprocess.run([pvalue.replace("pvalue", "getinfo"), "-d", path],
                               capture_output=True, text=True, check=True).stdout.split()
    # "path: -Y H +X W"
    h, w = int(size_line[-3]), int(size_line[-1])
    out = subprocess.run([pvalue, "-h", "-H", "-b", "-d", path],
                         capture_output=True, text=True, check=True).stdout.split()
    v = [float(x) for x in out]
    if len(v) != w * h:
        sys.exit(f"{path}: {len(v)} values for {w}x{h}")
    bw, bh = w // size, h // size
    sums = [0.0] * (bw * bh)
    for y in range(bh * size):
        row = v[y * w:(y + 1) * w]
        base = (y // size) * bw
        for bx in range(bw):
            sums[base + bx] += sum(row[bx * size:(bx + 1) * size])
    return [s / (size * size) for s in sums], (bw, bh)


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    pvalue, a, sa, b, sb = sys.argv[1:]
    ba, da = blocks(pvalue, a, int(sa))
    bb, db = blocks(pvalue, b, int(sb))
    if da != db:
        sys.exit(f"block grids differ: {da} and {db}")
    d = sorted(abs(x - y) / max(y, 1e-30) for x, y in zip(ba, bb))
    print(f"{d[len(d) // 2]:.4f} {d[int(len(d) * 0.9)]:.4f} {d[-1]:.4f}")


if __name__ == "__main__":
    main()
