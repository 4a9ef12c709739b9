#!/usr/bin/env python3
"""Writes the simple facility models shipped with the built-in scenarios.

Each model is a union of axis-aligned boxes, in metres, z up, the facility
origin at the centre of its footprint on the floor (plant.yaml: units 1,
up_axis z). Run it from anywhere; it writes next to itself:

  table.obj     1.6 x 0.8 m work table: a 4 cm top at 0.72-0.76 m on four
                5 x 5 cm legs (a laser cut at 0.21 m shows four dots)
  conveyor.obj  3.0 x 0.6 m belt conveyor: belt body 0.7-0.85 m on six legs
  shelf.obj     2.0 x 0.6 m shelf, 2.0 m high: four uprights, four boards
  press.stl     1.2 x 1.0 m press: a 1.0 m base, a 2.2 m column at the back
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def box(lo, hi):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    # quads counter-clockwise seen from outside (index = x + 2y + 4z)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, c, d in quads:
        tris += [(a, b, c), (a, c, d)]
    return v, tris


def legs(sx, sy, leg, height, nx=2):
    out = []
    xs = [-sx / 2 + leg / 2 + i * (sx - leg) / (nx - 1) for i in range(nx)]
    for x in xs:
        for y in (-sy / 2 + leg / 2, sy / 2 - leg / 2):
            out.append(((x - leg / 2, y - leg / 2, 0.0), (x + leg / 2, y + leg / 2, height)))
    return out


def models():
    table = legs(1.6, 0.8, 0.05, 0.72) + [((-0.8, -0.4, 0.72), (0.8, 0.4, 0.76))]
    conveyor = legs(3.0, 0.6, 0.06, 0.7, nx=3) + [((-1.5, -0.3, 0.7), (1.5, 0.3, 0.85))]
    shelf = [((-1.0, -0.3, 0.0), (-0.95, -0.25, 2.0)), ((0.95, -0.3, 0.0), (1.0, -0.25, 2.0)),
             ((-1.0, 0.25, 0.0), (-0.95, 0.3, 2.0)), ((0.95, 0.25, 0.0), (1.0, 0.3, 2.0))]
    for z in (0.1, 0.6, 1.1, 1.6):
        shelf.append(((-1.0, -0.3, z), (1.0, 0.3, z + 0.03)))
    press = [((-0.6, -0.5, 0.0), (0.6, 0.5, 1.0)), ((-0.6, 0.1, 1.0), (0.6, 0.5, 2.2))]
    return {"table.obj": table, "conveyor.obj": conveyor, "shelf.obj": shelf, "press.stl": press}


def write_obj(path, boxes):
    lines = ["# " + os.path.basename(path) + ", written by generate_models.py (metres, z up)"]
    base = 1
    faces = []
    for lo, hi in boxes:
        v, tris = box(lo, hi)
        lines += ["v %.4f %.4f %.4f" % p for p in v]
        faces += ["f %d %d %d" % tuple(base + i for i in t) for t in tris]
        base += len(v)
    with open(path, "w") as f:
        f.write("\n".join(lines + faces) + "\n")


def write_stl(path, boxes):
    name = os.path.splitext(os.path.basename(path))[0]
    out = ["solid " + name]
    for lo, hi in boxes:
        v, tris = box(lo, hi)
        for a, b, c in tris:
            pa, pb, pc = v[a], v[b], v[c]
            u = [pb[i] - pa[i] for i in range(3)]
            w = [pc[i] - pa[i] for i in range(3)]
            n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
            norm = sum(x * x for x in n) ** 0.5
            out.append("  facet normal %.6f %.6f %.6f" % tuple(x / norm for x in n))
            out.append("    outer loop")
            for p in (pa, pb, pc):
                out.append("      vertex %.4f %.4f %.4f" % p)
            out.append("    endloop")
            out.append("  endfacet")
    out.append("endsolid " + name)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    for name, boxes in models().items():
        path = os.path.join(HERE, name)
        (write_stl if name.endswith(".stl") else write_obj)(path, boxes)
        print(path)
