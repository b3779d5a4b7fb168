#!/usr/bin/env python3
"""Writes the inclined slider pad as an ASCII STL: a prism along z whose lower face runs from
(0, h1) to (L, h0) above the moving wall y = 0, t thick, spanning z in [0, lz].
Usage: make_pad.py OUT.stl L h0 h1 t lz"""
import sys

out, L, h0, h1, t, lz = sys.argv[1], *map(float, sys.argv[2:7])
# Cross-section corners counter-clockwise seen from +z: lower inlet, lower outlet, upper
# outlet, upper inlet.
sec = [(0.0, h1), (L, h0), (L, h0 + t), (0.0, h1 + t)]


def facet(f, a, b, c):
    ux, uy, uz = (b[i] - a[i] for i in range(3))
    vx, vy, vz = (c[i] - a[i] for i in range(3))
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    f.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % n)
    for p in (a, b, c):
        f.write("      vertex %.12g %.12g %.12g\n" % p)
    f.write("    endloop\n  endfacet\n")


with open(out, "w") as f:
    f.write("solid pad\n")
    for i in range(4):
        (x0, y0), (x1, y1) = sec[i], sec[(i + 1) % 4]
        a, b = (x0, y0, 0.0), (x1, y1, 0.0)
        c, d = (x1, y1, lz), (x0, y0, lz)
        # Outward normal: the section is counter-clockwise, so (edge x z) points outward.
        facet(f, a, b, c)
        facet(f, a, c, d)
    for z, order in ((0.0, (0, 3, 2, 1)), (lz, (0, 1, 2, 3))):
        p = [(sec[k][0], sec[k][1], z) for k in order]
        facet(f, p[0], p[1], p[2])
        facet(f, p[0], p[2], p[3])
    f.write("endsolid pad\n")
