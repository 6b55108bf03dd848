#!/usr/bin/env python3
"""Writes blocky.fnt: our own small font in Radiance's polygon font format,
for the text pattern tests (Radiance's own font files are not used).

Each printable ASCII character is drawn on a 5-column by 9-row bitmap (rows
0-6 above the baseline, 7-8 for descenders), designed for this project.
Every lit pixel is a 26x26 square of the 256-unit character cell; the
outline of the lit pixels is traced with the filled side on the left, each
convex corner is cut by a 6-unit chamfer (so the font has oblique edges,
and pixels that only touch at a corner come apart), and the closed outlines
of one character are joined into the single vertex list the format allows
by seams: out from the first outline's first vertex to the next outline and
back the same way, which the even-odd inside test does not see.

Format (Radiance's font.c): integers separated by white space, `#` starts a
comment; per glyph `code nverts x1 y1 ... xn yn`, coordinates 0..255 with y
up. A glyph with no vertices (space) still takes up a character cell.

Usage: python3 tests/data/text/make_font.py [--check]
  writes blocky.fnt beside this script; --check instead fails if the file
  on disk differs from what the script makes.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))

PIXEL = 26
X0 = 63  # left edge of column 0
Y_TOP = 244  # top edge of row 0
CHAMFER = 6

# 9 rows of 5 columns each; rows not given are empty.
GLYPHS = {
    '!': "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..",
    '"': ".#.#. .#.#.",
    '#': ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#.",
    '$': "..#.. .#### #.#.. .###. ..#.# ####. ..#..",
    '%': "##..# ##.#. ...#. ..#.. .#... .#.## #..##",
    '&': ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#",
    "'": "..#.. ..#..",
    '(': "...#. ..#.. .#... .#... .#... ..#.. ...#.",
    ')': ".#... ..#.. ...#. ...#. ...#. ..#.. .#...",
    '*': "..... ..#.. #.#.# .###. #.#.# ..#.. .....",
    '+': "..... ..#.. ..#.. ##### ..#.. ..#.. .....",
    ',': "..... ..... ..... ..... ..... ..##. ..##. ...#. ..#..",
    '-': "..... ..... ..... .###.",
    '.': "..... ..... ..... ..... ..... ..##. ..##.",
    '/': "....# ...#. ...#. ..#.. .#... .#... #....",
    '0': ".###. #...# #..## #.#.# ##..# #...# .###.",
    '1': "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.",
    '2': ".###. #...# ....# ...#. ..#.. .#... #####",
    '3': "####. ....# ....# .###. ....# ....# ####.",
    '4': "...#. ..##. .#.#. #..#. ##### ...#. ...#.",
    '5': "##### #.... ####. ....# ....# #...# .###.",
    '6': "..##. .#... #.... ####. #...# #...# .###.",
    '7': "##### ....# ...#. ..#.. .#... .#... .#...",
    '8': ".###. #...# #...# .###. #...# #...# .###.",
    '9': ".###. #...# #...# .#### ....# ...#. .##..",
    ':': "..... .##.. .##.. ..... .##.. .##.. .....",
    ';': "..... .##.. .##.. ..... .##.. .##.. ..#.. .#...",
    '<': "...#. ..#.. .#... #.... .#... ..#.. ...#.",
    '=': "..... ..... ##### ..... ##### ..... .....",
    '>': ".#... ..#.. ...#. ....# ...#. ..#.. .#...",
    '?': ".###. #...# ....# ...#. ..#.. ..... ..#..",
    '@': ".###. #...# #.### #.#.# #.### #.... .###.",
    'A': ".###. #...# #...# ##### #...# #...# #...#",
    'B': "####. #...# #...# ####. #...# #...# ####.",
    'C': ".###. #...# #.... #.... #.... #...# .###.",
    'D': "###.. #..#. #...# #...# #...# #..#. ###..",
    'E': "##### #.... #.... ####. #.... #.... #####",
    'F': "##### #.... #.... ####. #.... #.... #....",
    'G': ".###. #...# #.... #.### #...# #...# .####",
    'H': "#...# #...# #...# ##### #...# #...# #...#",
    'I': ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",
    'J': "..### ...#. ...#. ...#. ...#. #..#. .##..",
    'K': "#...# #..#. #.#.. ##... #.#.. #..#. #...#",
    'L': "#.... #.... #.... #.... #.... #.... #####",
    'M': "#...# ##.## #.#.# #.#.# #...# #...# #...#",
    'N': "#...# #...# ##..# #.#.# #..## #...# #...#",
    'O': ".###. #...# #...# #...# #...# #...# .###.",
    'P': "####. #...# #...# ####. #.... #.... #....",
    'Q': ".###. #...# #...# #...# #.#.# #..#. .##.#",
    'R': "####. #...# #...# ####. #.#.. #..#. #...#",
    'S': ".#### #.... #.... .###. ....# ....# ####.",
    'T': "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    'U': "#...# #...# #...# #...# #...# #...# .###.",
    'V': "#...# #...# #...# #...# #...# .#.#. ..#..",
    'W': "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.",
    'X': "#...# #...# .#.#. ..#.. .#.#. #...# #...#",
    'Y': "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..",
    'Z': "##### ....# ...#. ..#.. .#... #.... #####",
    '[': ".###. .#... .#... .#... .#... .#... .###.",
    '\\': "#.... .#... .#... ..#.. ...#. ...#. ....#",
    ']': ".###. ...#. ...#. ...#. ...#. ...#. .###.",
    '^': "..#.. .#.#. #...#",
    '_': "..... ..... ..... ..... ..... ..... ..... #####",
    '`': ".#... ..#..",
    'a': "..... ..... .###. ....# .#### #...# .####",
    'b': "#.... #.... #.##. ##..# #...# #...# ####.",
    'c': "..... ..... .###. #.... #.... #...# .###.",
    'd': "....# ....# .##.# #..## #...# #...# .####",
    'e': "..... ..... .###. #...# ##### #.... .###.",
    'f': "..##. .#..# .#... ###.. .#... .#... .#...",
    'g': "..... ..... .#### #...# #...# .#### ....# #...# .###.",
    'h': "#.... #.... #.##. ##..# #...# #...# #...#",
    'i': "..#.. ..... .##.. ..#.. ..#.. ..#.. .###.",
    'j': "...#. ..... ..##. ...#. ...#. ...#. ...#. #..#. .##..",
    'k': "#.... #.... #..#. #.#.. ##... #.#.. #..#.",
    'l': ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",
    'm': "..... ..... ##.#. #.#.# #.#.# #...# #...#",
    'n': "..... ..... #.##. ##..# #...# #...# #...#",
    'o': "..... ..... .###. #...# #...# #...# .###.",
    'p': "..... ..... ####. #...# #...# ####. #.... #.... #....",
    'q': "..... ..... .#### #...# #...# .#### ....# ....# ....#",
    'r': "..... ..... #.##. ##..# #.... #.... #....",
    's': "..... ..... .#### #.... .###. ....# ####.",
    't': ".#... .#... ###.. .#... .#... .#..# ..##.",
    'u': "..... ..... #...# #...# #...# #..## .##.#",
    'v': "..... ..... #...# #...# #...# .#.#. ..#..",
    'w': "..... ..... #...# #...# #.#.# #.#.# .#.#.",
    'x': "..... ..... #...# .#.#. ..#.. .#.#. #...#",
    'y': "..... ..... #...# #...# #...# .#### ....# #...# .###.",
    'z': "..... ..... ##### ...#. ..#.. .#... #####",
    '{': "...## ..#.. ..#.. .#... ..#.. ..#.. ...##",
    '|': "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    '}': "##... ..#.. ..#.. ...#. ..#.. ..#.. ##...",
    '~': "..... ..... .#... #.#.# ...#. ..... .....",
}


def lit(rows, c, r):
    """Is the pixel at column c, row r (row 0 at the top) lit?"""
    return 0 <= r < len(rows) and 0 <= c < 5 and rows[r][c] == '#'


def outlines(rows):
    """Closed outlines of the lit pixels, as lists of lattice corners (i, j)
    (i = column edge, j = row edge counted up from the bottom of row 8),
    traversed with the lit side on the left."""
    edges = set()
    for r in range(len(rows)):
        for c in range(5):
            if not lit(rows, c, r):
                continue
            j = 8 - r
            corners = [(c, j), (c + 1, j), (c + 1, j + 1), (c, j + 1)]
            for k in range(4):
                a, b = corners[k], corners[(k + 1) % 4]
                if (b, a) in edges:
                    edges.discard((b, a))  # shared with a lit neighbour
                else:
                    edges.add((a, b))
    out_of = {}
    for a, b in edges:
        out_of.setdefault(a, []).append(b)

    def successor(e):
        # One way on, except where two lit pixels touch only at a corner:
        # there turn left, so that each keeps a convex corner.
        a, b = e
        nxt = out_of[b]
        if len(nxt) > 1:
            d = (b[0] - a[0], b[1] - a[1])
            left = (b[0] - d[1], b[1] + d[0])
            nxt = [n for n in nxt if n == left]
        return (b, nxt[0])

    loops, seen = [], set()
    for start in sorted(edges):
        if start in seen:
            continue
        loop, e = [], start
        while e not in seen:
            seen.add(e)
            loop.append(e[0])
            e = successor(e)
        loops.append(merge_straight(loop))
    return loops


def merge_straight(loop):
    """Drop corners where the outline goes straight on."""
    n = len(loop)
    return [loop[i] for i in range(n) if turn(loop[i - 1], loop[i], loop[(i + 1) % n]) != 0]


def turn(p, q, s):
    """> 0 for a left turn at q."""
    return (q[0] - p[0]) * (s[1] - q[1]) - (q[1] - p[1]) * (s[0] - q[0])


def to_units(i, j):
    return (X0 + i * PIXEL, Y_TOP - 9 * PIXEL + j * PIXEL)


def chamfered(loop):
    """Font-unit vertices of an outline, its convex (left-turn) corners cut."""
    pts = [to_units(i, j) for i, j in loop]
    n = len(pts)

    def toward(a, b):
        dx = (b[0] > a[0]) - (b[0] < a[0])
        dy = (b[1] > a[1]) - (b[1] < a[1])
        return (a[0] + CHAMFER * dx, a[1] + CHAMFER * dy)

    out = []
    for i in range(n):
        p, q, s = pts[i - 1], pts[i], pts[(i + 1) % n]
        if turn(p, q, s) > 0:
            out += [toward(q, p), toward(q, s)]
        else:
            out.append(q)
    return out


def glyph_vertices(rows):
    loops = [chamfered(l) for l in outlines(rows)]
    if not loops:
        return []
    first = loops[0]
    verts = list(first)
    for l in loops[1:]:
        # Seam out from the first outline's start to this outline, round it,
        # and (by the next seam or the closing edge) back the same way.
        verts += [first[0]] + l + [l[0]]
    return verts


def font_text():
    out = ["# blocky.fnt: a 5x9 pixel font with chamfered corners, written for",
           "# radiance-rs (tests/data/text/make_font.py); not a Radiance font.",
           "# Each glyph: code nverts x1 y1 ... (cell 0..255, y up).",
           "32 0"]
    for code in range(33, 127):
        ch = chr(code)
        v = glyph_vertices(GLYPHS[ch].split())
        for x, y in v:
            assert 0 <= x <= 255 and 0 <= y <= 255
        words = [str(code), str(len(v))] + [f"{x} {y}" for x, y in v]
        line, lines = "", []
        for w in words:
            if len(line) + len(w) + 1 > 78:
                lines.append(line)
                line = "\t" + w
            else:
                line = w if not line else line + " " + w
        lines.append(line)
        out.append(f"# {ch}")
        out += lines
    return "\n".join(out) + "\n"


def write_or_check(outputs):
    """Write each (path, bytes), or with --check report those that differ
    on disk and exit 1 if any does."""
    check = "--check" in sys.argv[1:]
    bad = 0
    for path, data in outputs:
        rel = os.path.relpath(path, REPO)
        if check:
            try:
                with open(path, "rb") as f:
                    old = f.read()
            except OSError:
                old = None
            if old != data:
                print("differs: " + rel)
                bad += 1
        else:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "wb") as f:
                f.write(data)
            print("wrote " + rel)
    if bad:
        sys.exit(1)


def main():
    write_or_check([(os.path.join(HERE, "blocky.fnt"), font_text().encode())])


if __name__ == "__main__":
    main()
