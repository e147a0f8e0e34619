#!/usr/bin/env python3
"""Writes the example models in examples/ as BRL type 1 files (python3, stdlib only).

  spaceship.brl  the thesis's use case: hull from batches, raised octahedron cockpit and roof,
                 two sphere-preset cannons, mirrored wings, engine block at the stern
  sphere.brl     a 3x3x3 blob without its corners, all faces sphere preset
  chair.brl      seat, four legs and a back, block preset, wood colours

Coordinates: x right, y up, z front (the ship's nose points to +z). A cube at cell
(x, y, z) occupies [x, x+1]^3. Face order per cube: bottom, front, right, back, left, top.
Usage: make_examples.py [OUTDIR]   (default: examples/ next to tools/)
"""
import os
import struct
import sys

FACE_ORDER = ("bottom", "front", "right", "back", "left", "top")
NEIGHBOUR = {"bottom": (0, -1, 0), "front": (0, 0, 1), "right": (1, 0, 0),
             "back": (0, 0, -1), "left": (-1, 0, 0), "top": (0, 1, 0)}


def f32(v):
    """The text of v as a float32, %.9g (exact when read back)."""
    return "%.9g" % struct.unpack("f", struct.pack("f", v))[0]


PRESETS = {
    "block": (1.0, 1.0, 1.0, False),
    "sphere": (1.0, 0.5, 1.0 / 3.0, True),
    "octahedron": (1.0, 0.0, 0.0, True),
}


class Model:
    def __init__(self):
        self.cubes = {}  # (x, y, z) -> {face: (rgba, preset)}

    def put(self, cell, rgba, preset="block", faces=None):
        """faces: optional {face name: (rgba, preset)} overriding single faces."""
        attrs = {f: (rgba, preset) for f in FACE_ORDER}
        if faces:
            attrs.update(faces)
        self.cubes[tuple(cell)] = attrs

    def box(self, x0, x1, y0, y1, z0, z1, rgba, preset="block", faces=None):
        """A batch: every cell of the inclusive box."""
        for x in range(x0, x1 + 1):
            for y in range(y0, y1 + 1):
                for z in range(z0, z1 + 1):
                    self.put((x, y, z), rgba, preset, faces)

    def mirrored(self, x0, x1, y0, y1, z0, z1, rgba, preset="block"):
        """The box and its mirror image in the plane x = 0 (cell x -> -1 - x)."""
        self.box(x0, x1, y0, y1, z0, z1, rgba, preset)
        self.box(-1 - x1, -1 - x0, y0, y1, z0, z1, rgba, preset)

    def check(self, name):
        """Every cube set is a valid model; these showcase models are kept free of cubes that
        touch only along an edge (tests/data/contacts.brl is the model that has them)."""
        occ = self.cubes
        for (x, y, z) in occ:
            c = (x, y, z)
            for a in range(3):
                for b in range(a + 1, 3):
                    for sa in (-1, 1):
                        for sb in (-1, 1):
                            da = [0, 0, 0]
                            db = [0, 0, 0]
                            da[a] = sa
                            db[b] = sb
                            diag = tuple(c[i] + da[i] + db[i] for i in range(3))
                            pa = tuple(c[i] + da[i] for i in range(3))
                            pb = tuple(c[i] + db[i] for i in range(3))
                            if diag in occ and pa not in occ and pb not in occ:
                                raise SystemExit(f"{name}: cubes {c} and {diag} touch only along an edge")

    def text(self):
        lines = ["# BRL File Saved from Bricklayer", "type 1"]
        for cell in sorted(self.cubes):
            parts = ["cube %d %d %d" % cell]
            for face in FACE_ORDER:
                rgba, preset = self.cubes[cell][face]
                ff, fe, fv, smooth = PRESETS[preset]
                parts.append(" ".join(f32(v) for v in (*rgba, ff, fe, fv)) + (" 1" if smooth else " 0"))
            lines.append(" ".join(parts))
        return "\n".join(lines) + "\n"


def spaceship():
    m = Model()
    hull = (0.75, 0.78, 0.82, 1.0)
    wing = (0.2, 0.35, 0.7, 1.0)
    glass = (0.35, 0.75, 0.95, 1.0)
    roof = (0.9, 0.9, 0.92, 1.0)
    engine = (0.3, 0.3, 0.33, 1.0)
    flame = (1.0, 0.45, 0.1, 1.0)
    cannon = (0.7, 0.15, 0.15, 1.0)
    # Hull: batches of cubes, nose tapering to the front (+z).
    m.box(-2, 1, 0, 1, -5, 3, hull)
    m.box(-1, 0, 0, 1, 4, 5, hull)
    m.box(-1, 0, 0, 0, 6, 6, hull)
    m.box(-1, 0, -1, -1, -4, 2, roof)  # keel
    # Raised cockpit (octahedron faces) and roof behind it.
    m.box(-1, 0, 2, 2, 0, 3, glass, "octahedron")
    m.box(-1, 0, 2, 2, -3, -1, roof, "octahedron")
    # Tail fin over the engine.
    m.box(-1, 0, 2, 3, -6, -4, wing)
    # Wings, mirrored left/right, swept back.
    for i, (z0, z1) in enumerate(((-4, 1), (-4, 0), (-4, -1), (-4, -2))):
        m.mirrored(2 + i, 2 + i, 0, 0, z0, z1, wing)
    # Cannons at the wing tips: barrels of sphere-preset cubes pointing forward.
    m.mirrored(5, 5, 0, 0, -1, 3, cannon, "sphere")
    # Engine block at the stern with two exhausts.
    m.box(-2, 1, 0, 1, -7, -6, engine)
    m.mirrored(1, 1, 0, 1, -8, -8, flame, "sphere")
    return m


def sphere():
    m = Model()
    colour = (0.85, 0.3, 0.25, 1.0)
    for x in range(3):
        for y in range(3):
            for z in range(3):
                if x in (0, 2) and y in (0, 2) and z in (0, 2):
                    continue  # the corners
                m.put((x, y, z), colour, "sphere")
    return m


def chair():
    m = Model()
    wood = (0.55, 0.35, 0.18, 1.0)
    dark = (0.4, 0.24, 0.12, 1.0)
    light = (0.7, 0.5, 0.3, 1.0)
    for x in (0, 3):
        for z in (0, 3):
            m.box(x, x, 0, 2, z, z, dark)  # legs
    m.box(0, 3, 3, 3, 0, 3, wood, faces={"top": (light, "block")})  # seat
    m.box(0, 3, 4, 7, 0, 0, wood)  # back
    m.box(0, 3, 8, 8, 0, 0, dark)  # top rail
    return m


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "examples")
    os.makedirs(out, exist_ok=True)
    for name, build in (("spaceship", spaceship), ("sphere", sphere), ("chair", chair)):
        model = build()
        model.check(name)
        path = os.path.join(out, name + ".brl")
        with open(path, "w", newline="\n") as f:
            f.write(model.text())
        print(f"{path}: {len(model.cubes)} cubes")


if __name__ == "__main__":
    main()
