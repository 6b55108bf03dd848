#!/usr/bin/env python3
"""Writes the text-pattern cases of tests/pattern_goldens.rs: for each of
tests/data/pattern/text_{colortext,brighttext,mixtext}/ its scene.rad,
rays.txt, opts and text files. Real rtrace's answers are then recorded by
tests/data/pattern/regenerate.sh (with this folder on RAYPATH, so that
scenes find blocky.fnt there).

Each block of text lies on its own polygon in the plane z = 0 (mixtext's
over a floor), lit by a source straight above. Rays come down from z = 1
onto (1) points scattered over the block and its margins, and, for blocks
spaced uniformly (where a character's cell is known without Radiance's
spacing rules), (2) points a fraction of a font unit either side of glyph
edges, on oblique (chamfer) edges and beside vertices, where the inside
test's rounding rules decide.

Usage: python3 tests/data/text/make_cases.py [--check]
  rewrites the case folders' inputs; --check instead fails if any differs.
"""

import os
import random
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the repository
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_font import write_or_check  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "..", "pattern")
FONT = "blocky.fnt"


def read_font(path):
    words = []
    for line in open(path):
        words += line.split("#")[0].split()
    vals = list(map(int, words))
    glyphs, i = {}, 0
    while i < len(vals):
        code, n = vals[i], vals[i + 1]
        glyphs[code] = [(vals[i + 2 + 2 * k], vals[i + 3 + 2 * k]) for k in range(n)]
        i += 2 + 2 * n
    wsum = count = 0
    for v in glyphs.values():
        xs = [128] + [p[0] for p in v]
        ys = [128] + [p[1] for p in v]
        if max(xs) > min(xs) and max(ys) > min(ys):
            wsum += max(xs) - min(xs)
            count += 1
    return glyphs, wsum // count


GLYPHS, MEAN_WIDTH = read_font(os.path.join(HERE, FONT))


class Block:
    """One text object: type, name, modifiers, text, vectors, values."""

    def __init__(self, otype, name, lines, r, d, values, spacing=None, textfile=None,
                 mods=("void", "void"), material=None, z=0.0, chars=None, modifier="void"):
        # material "direct": the surface's modifier is the text object
        # itself (mixtext of materials); else a plastic above it.
        if textfile is None:
            # Words in the scene: Radiance joins them with single spaces.
            lines = [" ".join(lines[0].split())]
        self.otype, self.name, self.lines = otype, name, lines
        self.r, self.d, self.values, self.spacing = r, d, values, spacing
        self.textfile, self.mods, self.material, self.z = textfile, mods, material, z
        self.chars = chars or max(len(l) for l in lines)
        self.modifier = modifier
        self.origin = None

    def extent(self):
        """Width in R steps and height in D steps to cover with rays: a
        character is a cell (one R step) when spaced uniformly, 255 / mean
        width steps with spacing 0 given, about one step otherwise."""
        if self.spacing is None:
            per_char = 1.0
        elif self.spacing == 0:
            per_char = 255.0 / MEAN_WIDTH
        else:
            per_char = 1.3 if self.spacing < 0 else 1.0
        return self.chars * per_char, len(self.lines)

    def point(self, u, v):
        o, r, d = self.origin, self.r, self.d
        return tuple(o[k] + u * r[k] + v * d[k] for k in range(3))

    def objects(self):
        s = []
        if self.otype == "mixtext":
            s += list(self.mods)
        s.append(FONT)
        if self.textfile:
            s.append(self.textfile)
        else:
            s += ["."] + self.lines[0].split()
        reals = list(self.origin) + list(self.r) + list(self.d) + list(self.values)
        if self.spacing is not None:
            reals.append(self.spacing)
        out = [f"{self.modifier} {self.otype} {self.name}",
               f"{len(s)} " + " ".join(s),
               "0",
               f"{len(reals)} " + " ".join(f"{x:g}" for x in reals)]
        surface_mod = self.name
        if self.material != "direct":
            # A pattern (or a mixture of patterns) above a material.
            out.append(f"{self.name} plastic {self.name}_mat 0 0 5 .5 .5 .5 0 0")
            surface_mod = f"{self.name}_mat"
        w, h = self.extent()
        corners = [self.point(a, b) for a, b in ((-1, -.6), (w + 1, -.6), (w + 1, h + .6), (-1, h + .6))]
        corners = [(x, y, self.z) for x, y, _ in corners]
        # Counter-clockwise seen from above: the surface faces the rays.
        area = sum(corners[k - 1][0] * corners[k][1] - corners[k][0] * corners[k - 1][1] for k in range(4))
        if area < 0:
            corners.reverse()
        out.append(f"{surface_mod} polygon {self.name}_surf 0 0 12 "
                   + "  ".join(" ".join(f"{c:.6g}" for c in p) for p in corners))
        return "\n".join(out) + "\n"

    def rays(self, rng, n):
        w, h = self.extent()
        pts = [self.point(rng.uniform(-.4, w + .4), rng.uniform(-.3, h + .3)) for _ in range(n)]
        if self.spacing is None or self.spacing == 0:
            pts += self.edge_points(rng)
        return [(x, y, 1.0) for x, y, _ in pts]

    def edge_points(self, rng):
        """Points just either side of glyph edges and beside vertices, for
        uniform spacing, where character k of a line starts 255 units after
        k-1 (characters with no glyph take no room) and an R step is 255
        units (the mean width when a spacing of 0 is given)."""
        scale = 255.0 if self.spacing is None else MEAN_WIDTH
        pts = []
        for li, line in enumerate(self.lines):
            start = 0
            for ch in line:
                v = GLYPHS.get(ord(ch))
                if v is None:
                    continue
                font_pts = []
                n = len(v)
                for k in rng.sample(range(n), min(n, 3)):
                    (x0, y0), (x1, y1) = v[k - 1], v[k]
                    if (x0, y0) == (x1, y1):
                        continue
                    t = rng.uniform(.2, .8)
                    mx, my = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
                    ln = ((x1 - x0) ** 2 + (y1 - y0) ** 2) ** .5
                    nx, ny = -(y1 - y0) / ln, (x1 - x0) / ln
                    e = rng.choice([.3, .05, .01])
                    font_pts += [(mx + e * nx, my + e * ny), (mx - e * nx, my - e * ny)]
                    # Beside the vertex, level with it or just off.
                    font_pts.append((x1 + rng.choice([-.4, .4]), y1 + rng.choice([.001, -.001, .5])))
                for fx, fy in font_pts:
                    pts.append(self.point((start + fx) / scale, li + (255.0 - fy) / 255.0))
                start += 255
        return pts


HEADER = """# Text patterns in our own font (tests/data/text/blocky.fnt, found on
# RAYPATH); written by tests/data/text/make_cases.py.
void light sunlight 0 0 3 100 100 100
sunlight source sun 0 0 4 0 0 1 10
"""


def layout(blocks, y0=0.0, x0=0.0, gap=.4):
    """Stack the blocks down the y axis, each anchored at its top left."""
    y = y0
    for b in blocks:
        w, h = b.extent()
        # The lowest and highest y a block's polygon reaches, from O = 0.
        b.origin = (0.0, 0.0, 0.0)
        ys = [b.point(a, c)[1] for a in (-1, w + 1) for c in (-.6, h + .6)]
        b.origin = (x0, y - max(ys), b.z)
        y -= (max(ys) - min(ys)) + gap


def case_inputs(name, blocks, rays_per_block, extra="", files=None, seed=1):
    """The inputs of one case folder, as (path, bytes)."""
    d = os.path.join(CASES, name)
    layout(blocks)
    rng = random.Random(seed)
    scene = HEADER + extra + "".join(b.objects() for b in blocks)
    rays = []
    for b in blocks:
        rays += b.rays(rng, rays_per_block)
    out = [(os.path.join(d, "scene.rad"), scene.encode()),
           (os.path.join(d, "rays.txt"), "".join(f"{x:.9g} {y:.9g} {z:g} 0 0 -1\n" for x, y, z in rays).encode()),
           (os.path.join(d, "opts"), b"-ab 0 -dt 0 -dj 0 -ds 0\n")]
    out += [(os.path.join(d, fname), text) for fname, text in (files or {}).items()]
    return out


LINES = b"A silly  little\nbit of text, for\nrendering  some-\nthing    formatted\nright.\n\n|{~}@ \x01x \xe9!\n"


def text_lines(b):
    return [l.decode("latin-1") for l in b.split(b"\n")[:-1]]


def main():
    outputs = []
    ct = dict(values=(1, .2, .1, .1, .2, 1))
    outputs += case_inputs("text_colortext", [
        Block("colortext", "words", ["Hi, g%@!"], (.2, 0, 0), (0, -.25, 0), **ct),
        Block("colortext", "file_uniform0", text_lines(LINES), (.1, 0, 0), (0, -.12, 0),
              spacing=0, textfile="lines.txt", **ct),
        Block("colortext", "words_prop", ["Wide and iiii narrow."], (.15, 0, 0), (0, -.2, 0),
              spacing=.15, **ct),
        Block("colortext", "file_squeeze", text_lines(LINES), (.1, 0, 0), (0, -.12, 0),
              spacing=-.2, textfile="lines.txt", **ct),
        Block("colortext", "file_prop_wide", text_lines(LINES), (.06, 0, 0), (0, -.12, 0),
              spacing=1.3, textfile="lines.txt", **ct),
        Block("colortext", "oblique", ["Slant/ed"], (.15, .05, 0), (.06, -.22, 0), **ct),
        Block("colortext", "oblique_prop", ["Oblique!"], (.12, -.03, 0), (-.05, -.2, 0),
              spacing=.3, **ct),
    ], 200, files={"lines.txt": LINES})
    bt = dict(values=(.05, 1))
    outputs += case_inputs("text_brighttext", [
        Block("brighttext", "bwords", ["Black on white"], (.12, 0, 0), (0, -.2, 0), **bt),
        Block("brighttext", "bfile", text_lines(LINES), (.08, 0, 0), (0, -.1, 0), values=(1, .01),
              spacing=.15, textfile="lines.txt"),
        Block("brighttext", "bsqueeze", ["Squeezed tight"], (.1, 0, 0), (0, -.2, 0), spacing=-.05, **bt),
        # R leaves the surface's plane; the text is a pattern above another.
        Block("brighttext", "tilted", ["Tilted R"], (.12, 0, .05), (0, -.2, 0), modifier="tint", **bt),
    ], 300, extra="void colorfunc tint 4 1 .6 .3 . 0 0\n", files={"lines.txt": LINES}, seed=2)
    red = "void plastic red 0 0 5 .8 .1 .1 0 0\n"
    blue = "void plastic blue 0 0 5 .1 .1 .8 0 0\n"
    dark = "void brightfunc dark 2 .25 . 0 0\n"
    floor = ("void plastic green 0 0 5 .1 .7 .2 0 0\n"
             "green polygon floor 0 0 12 -5 5 -1  5 5 -1  5 -30 -1  -5 -30 -1\n")
    outputs += case_inputs("text_mixtext", [
        Block("mixtext", "mat_mat", ["Mix it!"], (.2, 0, 0), (0, -.25, 0), (), mods=("red", "blue"),
              material="direct"),
        Block("mixtext", "void_back", ["Void"], (.2, 0, 0), (0, -.25, 0), (), mods=("red", "void"),
              spacing=-.1, material="direct"),
        Block("mixtext", "void_fore", text_lines(LINES), (.1, 0, 0), (0, -.12, 0), (), mods=("void", "blue"),
              textfile="lines.txt", material="direct"),
        Block("mixtext", "pattern", ["dark%"], (.2, 0, 0), (0, -.25, 0), (), mods=("dark", "void"),
              spacing=.2),
    ], 300, extra=red + blue + dark + floor, files={"lines.txt": LINES}, seed=3)
    write_or_check(outputs)


if __name__ == "__main__":
    main()
