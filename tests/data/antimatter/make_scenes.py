#!/usr/bin/env python3
"""Writes the scenes of tests/antimatter.rs (our own, made for these tests):
boxes as six outward-facing polygons, spheres, lights.  Run from anywhere;
regenerate.sh runs it first."""
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def box(mat, name, lo, hi):
    """Six polygons of the box lo..hi, normals out (as genbox makes them)."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    faces = {
        "xmin": [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)],
        "xmax": [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],
        "ymin": [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],
        "ymax": [(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)],
        "zmin": [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)],
        "zmax": [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],
    }
    out = []
    for f, vs in faces.items():
        coords = " ".join(f"{c:g}" for v in vs for c in v)
        out.append(f"{mat} polygon {name}.{f} 0 0 12 {coords}")
    return "\n".join(out)


def floor(z, mat="floor"):
    return f"{mat} polygon ground 0 0 12 -6 -6 {z} 6 -6 {z} 6 6 {z} -6 6 {z}"


SCENES = {
    # A box with two spherical holes at its top corners: `hole` (void
    # mod1: the inside of the box shows) and `cut` (mod1 red: the cut face
    # is shaded red).
    "hole": f"""
void light bright 0 0 3 60 60 60
bright sphere lamp 0 0 4 2 -3 6 .5
void plastic boxmat 0 0 5 .6 .6 .6 0 0
void plastic red 0 0 5 .8 .1 .1 0 0
void plastic floor 0 0 5 .3 .5 .3 0 0
{floor(-1.2)}
{box("boxmat", "box", (-1, -1, -1), (1, 1, 1))}
void antimatter hole 2 void boxmat 0 0
void antimatter cut 2 red boxmat 0 0
hole sphere h1 0 0 4 1 1 1 .8
cut sphere h2 0 0 4 -1 -1 1 .8
""",
    # A plate between two lights and the floor, drilled by an antimatter
    # sphere whose wall is shaded with the plate's own material: the floor
    # is lit through the hole (shadow rays, the shadow cache).
    "plate": f"""
void light bright 0 0 3 100 100 100
bright sphere lamp 0 0 4 .3 .2 5 .3
void light sunlight 0 0 3 4000 4000 4000
sunlight source sun 0 0 4 .3 -.2 1 1.5
void plastic platemat 0 0 5 .5 .5 .5 0 0
void plastic floor 0 0 5 .4 .4 .4 0 0
{floor(0)}
{box("platemat", "plate", (-2, -2, 1), (2, 2, 1.15))}
void antimatter drill 1 platemat 0 0
drill sphere hole 0 0 4 .5 0 1.07 .6
""",
    # A big light polygon over a drilled plate: at -ds .2 its samples are
    # many, so shadow rays may end at the first certain blocker (which the
    # drilled plate is not).
    "area": f"""
void light panel 0 0 3 20 20 20
panel polygon ceiling 0 0 12 -1.5 -1.5 3 -1.5 1.5 3 1.5 1.5 3 1.5 -1.5 3
void plastic platemat 0 0 5 .5 .5 .5 0 0
void plastic floor 0 0 5 .4 .4 .4 0 0
{floor(0)}
{box("platemat", "plate", (-2, -2, 1), (2, 2, 1.15))}
void antimatter drill 2 void platemat 0 0
drill sphere hole 0 0 4 .3 0 1.07 .7
""",
    # Two overlapping antimatters: A takes boxmat only, B takes boxmat and
    # other (shading its cut face red); the other box lies inside B only.
    "overlap": f"""
void light bright 0 0 3 60 60 60
bright sphere lamp 0 0 4 -2 -3 6 .5
void plastic boxmat 0 0 5 .6 .6 .6 0 0
void plastic other 0 0 5 .2 .3 .7 0 0
void plastic red 0 0 5 .8 .1 .1 0 0
void plastic floor 0 0 5 .3 .5 .3 0 0
{floor(-1.2)}
{box("boxmat", "box", (-1, -1, -1), (1, 1, 1))}
{box("other", "inner", (0.1, -0.6, 0.2), (0.5, -0.2, 1.4))}
void antimatter A 2 void boxmat 0 0
void antimatter B 3 red boxmat other 0 0
A sphere a 0 0 4 0 -0.5 1 .7
B sphere b 0 0 4 0.4 -0.5 1 .7
""",
    # Coincident faces: the antimatter box `slab` shares the big box's top
    # face (front and front: the antimatter, defined later, wins the tie);
    # the antimatter box `touch` touches the box's -x face from outside
    # (the box's front meets touch's back there: the box wins).
    "coincident": f"""
void light bright 0 0 3 60 60 60
bright sphere lamp 0 0 4 2 -3 6 .5
void plastic boxmat 0 0 5 .6 .6 .6 0 0
void plastic floor 0 0 5 .3 .5 .3 0 0
void plastic red 0 0 5 .8 .1 .1 0 0
{floor(-1.2)}
{box("boxmat", "box", (-1, -1, -1), (1, 1, 1))}
void antimatter slab 2 red boxmat 0 0
{box("slab", "s", (0, -0.5, 0), (1.5, 0.5, 1))}
void antimatter touch 2 red boxmat 0 0
{box("touch", "t", (-1.8, -0.5, -0.5), (-1, 0.5, 0.5))}
""",
    # Names as Radiance resolves them (the definition last before the
    # antimatter): `soon` is defined only after `early`, which lists it
    # (unknown: a warning, nothing cut); `same` is redefined identically
    # after `mid` (its surfaces keep the first definition: cut); `changed`
    # is redefined differently (its later surfaces are not cut).
    "names": f"""
void light bright 0 0 3 60 60 60
bright sphere lamp 0 0 4 2 -3 6 .5
void plastic floor 0 0 5 .3 .5 .3 0 0
{floor(-1.2)}
void plastic same 0 0 5 .6 .6 .6 0 0
void plastic changed 0 0 5 .2 .3 .7 0 0
void antimatter early 2 void soon 0 0
void antimatter mid 3 void same changed 0 0
void plastic soon 0 0 5 .7 .6 .2 0 0
void plastic same 0 0 5 .6 .6 .6 0 0
void plastic changed 0 0 5 .2 .3 .8 0 0
{box("soon", "b1", (-2.5, -0.5, -1), (-1.5, 0.5, 0))}
{box("same", "b2", (-0.5, -0.5, -1), (0.5, 0.5, 0))}
{box("changed", "b3", (1.5, -0.5, -1), (2.5, 0.5, 0))}
early sphere c1 0 0 4 -2 -0.5 0 .6
mid sphere c2 0 0 4 0 -0.5 0 .6
mid sphere c3 0 0 4 2 -0.5 0 .6
""",
    # Instances: one placed with a modifier an antimatter lists (clipped as
    # a whole), one with a void modifier whose own materials share that
    # modifier's name (never clipped: they are not the scene's objects).
    "instance": f"""
void light bright 0 0 3 60 60 60
bright sphere lamp 0 0 4 2 -3 6 .5
void plastic floor 0 0 5 .3 .5 .3 0 0
void plastic instmat 0 0 5 .7 .6 .2 0 0
{floor(-1.2)}
instmat instance placed 5 thing.oct -t -1.2 0 0 0 0
void instance own 5 thing.oct -t 1.2 0 0 0 0
void antimatter eat 2 void instmat 0 0
eat sphere e1 0 0 4 -1.2 -0.8 0.8 .9
eat sphere e2 0 0 4 1.2 -0.8 0.8 .9
""",
    # What the instance holds (its own instmat, and a sphere).
    "thing": f"""
void plastic instmat 0 0 5 .2 .6 .8 0 0
void plastic ball 0 0 5 .8 .8 .8 0 0
{box("instmat", "cube", (-1, -1, -1), (1, 1, 1))}
ball sphere core 0 0 4 0 0 0 .5
""",
}

for name, text in SCENES.items():
    with open(os.path.join(HERE, f"{name}.rad"), "w") as f:
        f.write(f"# {name}: written by make_scenes.py (tests/antimatter.rs)\n")
        f.write(text.lstrip("\n"))
