#!/usr/bin/env python3
"""Writes the example mesh containers (lengths in millimetres; read them with scale = 1e-3):

  examples/meshes/faceted_cylinder.stl  binary STL: radius 10, height 20, axis z through
                                        x = y = 0, 0 <= z <= 20, 128 side segments, each end cap a
                                        triangle fan about its centre (512 triangles)
  examples/meshes/l_prism.stl           ASCII STL: the L-shaped footprint [0,30]^2 minus
                                        [15,30]^2 extruded over 0 <= z <= 15, a non-convex prism
                                        (20 triangles)

Faces are counter-clockwise seen from outside. Standard library only; the output is the same,
byte for byte, on every run.
"""

import math
import pathlib
import struct

SEGMENTS = 128
CYLINDER_RADIUS = 10.0
CYLINDER_HEIGHT = 20.0
L_SIZE = 30.0
L_NOTCH = 15.0
L_HEIGHT = 15.0


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n))
    return [x / length for x in n]


def faceted_cylinder():
    ring = [(CYLINDER_RADIUS * math.cos(2.0 * math.pi * k / SEGMENTS),
             CYLINDER_RADIUS * math.sin(2.0 * math.pi * k / SEGMENTS)) for k in range(SEGMENTS)]
    bottom_centre = (0.0, 0.0, 0.0)
    top_centre = (0.0, 0.0, CYLINDER_HEIGHT)
    triangles = []
    for k in range(SEGMENTS):
        x0, y0 = ring[k]
        x1, y1 = ring[(k + 1) % SEGMENTS]
        b0, b1 = (x0, y0, 0.0), (x1, y1, 0.0)
        t0, t1 = (x0, y0, CYLINDER_HEIGHT), (x1, y1, CYLINDER_HEIGHT)
        triangles.append((b0, b1, t1))
        triangles.append((b0, t1, t0))
        triangles.append((bottom_centre, b1, b0))
        triangles.append((top_centre, t0, t1))
    return triangles


def l_prism():
    footprint = [(0.0, 0.0), (L_SIZE, 0.0), (L_SIZE, L_NOTCH), (L_NOTCH, L_NOTCH),
                 (L_NOTCH, L_SIZE), (0.0, L_SIZE)]
    reflex = 3  # the footprint is star-shaped from its re-entrant corner: fan the caps from it
    triangles = []
    n = len(footprint)
    for k in range(n):
        x0, y0 = footprint[k]
        x1, y1 = footprint[(k + 1) % n]
        triangles.append(((x0, y0, 0.0), (x1, y1, 0.0), (x1, y1, L_HEIGHT)))
        triangles.append(((x0, y0, 0.0), (x1, y1, L_HEIGHT), (x0, y0, L_HEIGHT)))
    cx, cy = footprint[reflex]
    for k in range(1, n - 1):
        x0, y0 = footprint[(reflex + k) % n]
        x1, y1 = footprint[(reflex + k + 1) % n]
        triangles.append(((cx, cy, L_HEIGHT), (x0, y0, L_HEIGHT), (x1, y1, L_HEIGHT)))
        triangles.append(((cx, cy, 0.0), (x1, y1, 0.0), (x0, y0, 0.0)))
    return triangles


def write_binary(path, triangles, description):
    header = description.encode("ascii")[:80].ljust(80, b" ")
    assert not header.startswith(b"solid")
    out = bytearray(header)
    out += struct.pack("<I", len(triangles))
    for a, b, c in triangles:
        out += struct.pack("<12fH", *normal(a, b, c), *a, *b, *c, 0)
    path.write_bytes(bytes(out))


def write_ascii(path, triangles, name):
    lines = [f"solid {name}"]
    for a, b, c in triangles:
        lines.append("  facet normal {:.6e} {:.6e} {:.6e}".format(*normal(a, b, c)))
        lines.append("    outer loop")
        for v in (a, b, c):
            lines.append("      vertex {:.6e} {:.6e} {:.6e}".format(*v))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    path.write_text("\n".join(lines) + "\n", encoding="ascii", newline="\n")


def main():
    directory = pathlib.Path(__file__).resolve().parent.parent / "examples" / "meshes"
    directory.mkdir(parents=True, exist_ok=True)
    write_binary(directory / "faceted_cylinder.stl", faceted_cylinder(),
                 "pebblepack faceted cylinder: radius 10 mm, height 20 mm, 128 segments")
    write_ascii(directory / "l_prism.stl", l_prism(), "l_prism")


if __name__ == "__main__":
    main()
