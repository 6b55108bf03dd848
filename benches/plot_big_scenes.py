#!/usr/bin/env python3
"""Draw the CSV of benches/big_scenes.sh: build time (oconv, and obj2mesh
for the OBJ scenes), trace rate (rtrace rays/s) and peak memory (the larger
of oconv's and rtrace's) against N, real Radiance against ours, log-log.

  plot_big_scenes.py big_scenes.csv out.png

Uses matplotlib when it can be imported; otherwise draws the PNG itself
(stdlib only: zlib for the PNG, a 3x5 pixel font for the labels)."""
import csv
import math
import struct
import sys
import zlib

PANELS = [
    ("build time (s)", "seconds", lambda step: step in ("oconv", "obj2mesh")),
    ("trace rate (rays/s)", "rays_per_s", lambda step: step == "rtrace"),
    ("peak memory (MB)", "peak_mb", lambda step: step in ("oconv", "rtrace")),
]
COLOURS = {"real": (200, 60, 40), "ours": (30, 90, 200)}


def series(rows):
    """Per panel: {(tool, kind, step): [(N, value)]}; memory takes, per N,
    the larger of the two steps."""
    out = []
    for _, col, want in PANELS:
        s = {}
        for r in rows:
            if not want(r["step"]) or not r[col] or float(r[col]) <= 0:
                continue  # missing, or too small for a log axis
            step = "peak" if col == "peak_mb" else r["step"]
            key = (r["tool"], r["kind"], step)
            s.setdefault(key, {})
            n, v = int(r["N"]), float(r[col])
            s[key][n] = max(v, s[key].get(n, 0.0))
        out.append({k: sorted(v.items()) for k, v in s.items() if v})
    return out


def label(key):
    tool, kind, step = key
    return f"{tool} {kind}" + ("" if step in ("peak", "rtrace") else f" {step}")


def with_matplotlib(data, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, (title, _, _), s in zip(axes, PANELS, data):
        for key, pts in sorted(s.items()):
            style = "-" if key[1] == "polygons" else "--"
            marker = "o" if key[2] != "obj2mesh" else "s"
            c = [x / 255 for x in COLOURS.get(key[0], (0, 0, 0))]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, marker=marker, color=c, label=label(key))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("triangles N")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=100)


# A 3x5 font: each glyph five rows of three bits, top row first.
FONT = {
    "0": "111101101101111", "1": "010110010010111", "2": "111001111100111", "3": "111001111001111",
    "4": "101101111001001", "5": "111100111001111", "6": "111100111101111", "7": "111001010010010",
    "8": "111101111101111", "9": "111101111001111", ".": "000000000000010", " ": "000000000000000",
    "(": "010100100100010", ")": "010001001001010", "/": "001001010100100", "-": "000000111000000",
    "a": "000011101101011", "b": "100110101101110", "c": "000011100100011", "d": "001011101101011",
    "e": "000111111100011", "f": "011100110100100", "g": "011101011001110", "h": "100110101101101",
    "i": "010000010010010", "j": "001000001001110", "k": "100101110101101", "l": "010010010010010",
    "m": "000111111101101", "n": "000110101101101", "o": "000010101101010", "p": "000110101110100",
    "q": "000011101011001", "r": "000011100100100", "s": "000011110011110", "t": "010111010010011",
    "u": "000101101101011", "v": "000101101101010", "w": "000101101111111", "x": "000101010101101",
    "y": "000101011001110", "z": "000111011110111", "M": "101111111101101", "B": "110101110101110",
    "N": "101111111111101", "O": "111101101101111", "J": "001001001101111",
}


class Canvas:
    def __init__(self, w, h):
        self.w, self.h = w, h
        self.px = bytearray(b"\xff" * (w * h * 3))

    def dot(self, x, y, c, r=0):
        for yy in range(y - r, y + r + 1):
            for xx in range(x - r, x + r + 1):
                if 0 <= xx < self.w and 0 <= yy < self.h:
                    i = 3 * (yy * self.w + xx)
                    self.px[i:i + 3] = bytes(c)

    def line(self, x0, y0, x1, y1, c, dashed=False, width=1):
        n = max(abs(x1 - x0), abs(y1 - y0), 1)
        for k in range(n + 1):
            if dashed and (k // 6) % 2:
                continue
            self.dot(round(x0 + (x1 - x0) * k / n), round(y0 + (y1 - y0) * k / n), c, width // 2)

    def text(self, x, y, s, c=(0, 0, 0), scale=2):
        for ch in s:
            g = FONT.get(ch) or FONT.get(ch.lower()) or FONT[" "]
            for k, bit in enumerate(g):
                if bit == "1":
                    for dy in range(scale):
                        for dx in range(scale):
                            self.dot(x + (k % 3) * scale + dx, y + (k // 3) * scale + dy, c)
            x += 4 * scale

    def png(self, path):
        raw = b"".join(b"\x00" + bytes(self.px[3 * self.w * y:3 * self.w * (y + 1)]) for y in range(self.h))

        def chunk(t, d):
            return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)

        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 2, 0, 0, 0))
                    + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def number(v):
    if v >= 1e6:
        return "%gM" % (v / 1e6)
    if v >= 1e3:
        return "%gk" % (v / 1e3)
    return "%g" % v


def own_png(data, png):
    pw, ph, W, H = 400, 300, 1260, 420
    cv = Canvas(W, H)
    for p, ((title, _, _), s) in enumerate(zip(PANELS, data)):
        ox, oy = 20 + p * 420 + 50, 40
        pts = [pt for v in s.values() for pt in v if pt[1] > 0]
        if not pts:
            continue
        lx = (math.floor(math.log10(min(x for x, _ in pts))), math.ceil(math.log10(max(x for x, _ in pts))))
        ly = (math.floor(math.log10(min(y for _, y in pts))), math.ceil(math.log10(max(y for _, y in pts))))
        lx = (lx[0], max(lx[1], lx[0] + 1))
        ly = (ly[0], max(ly[1], ly[0] + 1))
        w, h = pw - 60, ph - 40

        def at(x, y):
            return (ox + round((math.log10(x) - lx[0]) / (lx[1] - lx[0]) * w),
                    oy + h - round((math.log10(y) - ly[0]) / (ly[1] - ly[0]) * h))

        cv.text(ox, 10, title)
        for e in range(lx[0], lx[1] + 1):
            x, _ = at(10 ** e, 10 ** ly[0])
            cv.line(x, oy, x, oy + h, (225, 225, 225))
            cv.text(x - 8, oy + h + 6, number(10 ** e))
        for e in range(ly[0], ly[1] + 1):
            _, y = at(10 ** lx[0], 10 ** e)
            cv.line(ox, y, ox + w, y, (225, 225, 225))
            t = number(10 ** e)
            cv.text(ox - 8 * len(t) - 4, y - 5, t)
        cv.line(ox, oy, ox, oy + h, (0, 0, 0))
        cv.line(ox, oy + h, ox + w, oy + h, (0, 0, 0))
        cv.text(ox + w - 80, oy + h + 20, "triangles N")
        for k, (key, v) in enumerate(sorted(s.items())):
            c = COLOURS.get(key[0], (0, 0, 0))
            dashed = key[1] != "polygons"
            xy = [at(x, y) for x, y in v if y > 0]
            for a, b in zip(xy, xy[1:]):
                cv.line(a[0], a[1], b[0], b[1], c, dashed, 2)
            for x, y in xy:
                cv.dot(x, y, c, 3)
            ly0 = oy + 8 + 14 * k
            cv.line(ox + 10, ly0 + 4, ox + 30, ly0 + 4, c, dashed, 2)
            cv.text(ox + 36, ly0, label(key), c)
    cv.png(png)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_big_scenes.py big_scenes.csv out.png")
    with open(sys.argv[1]) as f:
        rows = list(csv.DictReader(f))
    data = series(rows)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        own_png(data, sys.argv[2])
        print("drew %s with the built-in plotter (no matplotlib)" % sys.argv[2])
        return
    with_matplotlib(data, sys.argv[2])
    print("drew %s with matplotlib" % sys.argv[2])


if __name__ == "__main__":
    main()
