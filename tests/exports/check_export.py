#!/usr/bin/env python3
"""One export check: converts an example model with bricklayer-cli and checks the result
with an independent tool. Exit 0 when the check passes; otherwise prints why and exits 1.

kinds:
  info        `info` JSON: closed, manifold, oriented; at level 0 volume == number of cubes
  glb, gltf   gltf-validator: 0 errors, 0 warnings (validate-gltf.mjs)
  stl         binary STL, `admesh -e`: 0 facets with 1/2/3 disconnected edges, 0 backwards
              edges, facet count == triangles; at level 0 |volume - cubes| < 1e-3
  stl-ascii   the same for ASCII STL (--ascii)
  stl-scaled  binary STL with --scale 0.5: volume == cubes / 8 (level 0)
  stl-zup     binary STL as it is by default, +Z up: admesh's size is the model's x, z, y extents
              (the chair, 4 x 9 x 4 cubes with y up, is 4 x 4 x 9 with z up), and with --up y as in the model
  stl-mm      --scale 10 --units mm: 10 STL numbers (millimetres) per cube, volume 1000 per cube
  gltf-mm     --scale 10 --units mm: glTF in metres, 0.01 per cube (POSITION min/max), still valid
  obj-linear  --mtl-linear: every Kd is the sRGB transfer of the default (sRGB) export's Kd, computed
              here; d with illum 4 when d < 1, illum 2 when opaque, no Tr line; geometry unchanged
  obj         OBJ + MTL: faces written v//vn, .mtl beside it; read back by `info`, the same
              vertices, edges, faces and topology, the same volume
  brl         BRL type 1 (1.1 with entity cubes) written back is the same model (info identical, bytes stable)
  3mf         3MF package (zip: the three parts, their CRCs, the StartPart relationship, the
              core namespace) read by lib3mf (check_3mf, strict): one object of type model, one
              build item, the triangles of `info`, closed with every edge in two triangles of
              opposite orientation, volume positive and == `info`'s (to 1e-6 at level 0, 5e-3
              above: non-planar quads, triangulated differently), +Z up (bbox = info's turned
              y -> z), unit millimeter, the colours of `info` as #RRGGBBAA; at level 0 also
              with --scale 0.5 (volume cubes / 8)
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import zipfile


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    return p


def cli(args, ns):
    p = run([ns.cli] + args)
    if p.returncode != 0:
        fail(f"bricklayer-cli {' '.join(args)} exited {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def info(path, ns, level=0):
    out = cli(["info", path, "--subdiv", str(level)], ns)
    try:
        return json.loads(out)
    except json.JSONDecodeError as e:
        fail(f"info printed no JSON object ({e}): {out!r}")


def admesh(path, ns):
    if not ns.admesh or ns.admesh.endswith("NOTFOUND") or not os.path.exists(ns.admesh):
        fail("admesh is not installed (Debian package admesh)")
    p = run([ns.admesh, "-e", path])  # -e: check exactly, never repair
    text = p.stdout + p.stderr

    def number(label):
        m = re.search(re.escape(label) + r"\s*[:=]\s*(-?[0-9.]+)", text)
        if not m:
            fail(f"admesh output has no '{label}':\n{text}")
        return float(m.group(1))

    return text, {
        "min": [number(f"Min {a}") for a in "XYZ"],
        "max": [number(f"Max {a}") for a in "XYZ"],
        "facets": number("Number of facets"),
        "d1": number("Facets with 1 disconnected edge"),
        "d2": number("Facets with 2 disconnected edges"),
        "d3": number("Facets with 3 disconnected edges"),
        "backwards": number("Backwards edges"),
        "volume": number("Volume"),
    }


THREEMF_PARTS = ["[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"]


def check_3mf_package(path):
    """The OPC zip itself, read by Python's zipfile (independent of lib3mf's libzip)."""
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
        if sorted(names) != sorted(THREEMF_PARTS):
            fail(f"{path}: parts {names}, expected {THREEMF_PARTS}")
        bad = z.testzip()
        if bad:
            fail(f"{path}: CRC-32 of {bad} is wrong")
        rels = z.read("_rels/.rels").decode()
        if 'Target="/3D/3dmodel.model"' not in rels or \
                'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"' not in rels:
            fail(f"{path}: no StartPart relationship to /3D/3dmodel.model:\n{rels}")
        model = z.read("3D/3dmodel.model").decode()
        if 'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02"' not in model[:400]:
            fail(f"{path}: the model is not in the 3MF core namespace")
        return model


def hex_colour(rgba):
    return "#" + "".join(f"{math.floor(min(max(v, 0.0), 1.0) * 255 + 0.5):02X}" for v in rgba)  # half up, as lround


def check_3mf(path, base, ns, scale):
    """`scale` millimetres per cube."""
    if not ns.check_3mf or not os.path.exists(ns.check_3mf):
        fail("check_3mf was not built: lib3mf is not installed (Debian package lib3mf-dev)")
    check_3mf_package(path)
    p = run([ns.check_3mf, path])
    try:
        r = json.loads(p.stdout)
    except json.JSONDecodeError:
        fail(f"check_3mf printed no JSON: {p.stdout!r} {p.stderr!r}")
    if p.returncode != 0 or "error" in r:
        fail(f"lib3mf cannot read {path}: {r.get('error', p.stderr)}")
    problems = []

    def expect(key, want):
        if r.get(key) != want:
            problems.append(f"{key} {r.get(key)!r}, expected {want!r}")

    for key, want in (("warnings", 0), ("objects", 1), ("meshObjects", 1), ("buildItems", 1),
                      ("transformedItems", 0), ("objectType", "model"), ("unit", "millimeter"),
                      ("triangles", base["triangles"]), ("vertices", base["vertices"]), ("degenerate", 0),
                      ("badEdges", 0), ("closed", True), ("uncolored", 0), ("mixedColorTriangles", 0)):
        expect(key, want)
    # Level 0: exactly the cubes. Subdivided quads are not planar, so there the volume depends on
    # the diagonal each is cut along (info's is a fan from corner 0, the file's the shorter
    # diagonal): up to 1.2e-3 apart (the sphere at level 1). The bounding box below is exact.
    volume = base["volume"] * scale ** 3
    tolerance = 1e-6 if ns.level == 0 else 5e-3
    if not r["volume"] > 0 or abs(r["volume"] - volume) > tolerance * volume:
        problems.append(f"volume {r['volume']}, expected {volume} (positive: triangles facing outward)")
    # +Z up: the file's (x, y, z) is the model's (x, -z, y).
    s = scale
    lo, hi = base["bbox"]["min"], base["bbox"]["max"]
    want_lo = [lo[0] * s, -hi[2] * s, lo[1] * s]
    want_hi = [hi[0] * s, -lo[2] * s, hi[1] * s]
    got_lo, got_hi = r["bbox"]["min"], r["bbox"]["max"]
    if any(abs(a - b) > 1e-5 * max(1.0, abs(b)) for a, b in zip(got_lo + got_hi, want_lo + want_hi)):
        problems.append(f"bbox {got_lo}..{got_hi}, expected {want_lo}..{want_hi} (+Z up)")
    colours = sorted({hex_colour(c) for c in base["colors"]})
    if r["colors"] != colours:
        problems.append(f"colours {r['colors']}, expected {colours}")
    if problems:
        fail(f"{path}: " + "; ".join(problems))
    size = [round(b - a, 6) for a, b in zip(got_lo, got_hi)]
    print(f"{path}: lib3mf: {r['triangles']} triangles, {r['vertices']} vertices, closed and outward, "
          f"volume {r['volume']:.6g} mm^3, size {size} mm (z up), {len(r['colors'])} colours")
    return r


def check_stl(path, base, ns, volume=None):
    text, a = admesh(path, ns)
    problems = []
    for k in ("d1", "d2", "d3", "backwards"):
        if a[k] != 0:
            problems.append(f"{k} = {a[k]:g}")
    if a["facets"] != base["triangles"]:
        problems.append(f"{a['facets']:g} facets, expected {base['triangles']}")
    if volume is not None and abs(a["volume"] - volume) >= max(1e-3, 1e-5 * volume):  # admesh sums in float
        problems.append(f"volume {a['volume']} != {volume}")
    if problems:
        fail(f"{path}: " + "; ".join(problems) + "\n" + text)
    print(f"{path}: admesh facets {a['facets']:g}, disconnected 0/0/0, backwards 0, volume {a['volume']}")


def close(a, b, tol=1e-4):
    return all(abs(x - y) <= tol * max(1.0, abs(y)) for x, y in zip(a, b))


def srgb_to_linear(c):
    """The sRGB transfer function (IEC 61966-2-1), as Blender's and glTF's colours are linear."""
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def read_materials(path):
    """{name: {"Kd": [r, g, b], "d": d, "illum": n, "Tr": present}} of an MTL file."""
    mats, cur = {}, None
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "newmtl":
                cur = mats.setdefault(t[1], {})
            elif cur is not None and t[0] == "Kd":
                cur["Kd"] = [float(x) for x in t[1:4]]
            elif cur is not None and t[0] in ("d", "illum"):
                cur[t[0]] = float(t[1])
            elif cur is not None and t[0] == "Tr":
                cur["Tr"] = True
    return mats


def glb_json(path):
    import struct
    with open(path, "rb") as f:
        data = f.read()
    length, kind = struct.unpack_from("<II", data, 12)
    if kind != 0x4E4F534A:
        fail(f"{path}: first chunk is not JSON")
    return json.loads(data[20:20 + length])


def main():
    ap = argparse.ArgumentParser()
    for opt in ("--cli", "--model", "--kind", "--out", "--node", "--admesh", "--node-modules", "--validator",
                "--check-3mf"):
        ap.add_argument(opt, default="")
    ap.add_argument("--level", type=int, default=0)
    ns = ap.parse_args()

    name = os.path.splitext(os.path.basename(ns.model))[0]
    out = os.path.join(ns.out, f"{name}_L{ns.level}_{ns.kind}")
    os.makedirs(out, exist_ok=True)
    sub = ["--subdiv", str(ns.level)]
    base = info(ns.model, ns, ns.level)
    for k in ("closed", "manifold", "oriented"):
        if base.get(k) is not True:
            fail(f"info: {k} is {base.get(k)}: {base}")
    cubes = base["cubes"]
    if ns.level == 0 and abs(base["volume"] - cubes) > 1e-9:
        fail(f"info: volume {base['volume']} != {cubes} cubes")

    kind = ns.kind
    if kind == "info":
        if cubes <= 0 or base["faces"] <= 0 or base["shells"] < 1:
            fail(f"info: implausible {base}")
        print(json.dumps(base))
    elif kind in ("glb", "gltf"):
        if not ns.node or ns.node.endswith("NOTFOUND"):
            fail("node is not installed (needed for gltf-validator)")
        if not os.path.isdir(os.path.join(ns.node_modules, "gltf-validator")):
            fail(f"gltf-validator missing: expected {ns.node_modules}/gltf-validator (run npm ci in tests/)")
        path = os.path.join(out, f"{name}.{kind}")
        cli(["convert", ns.model, path] + sub, ns)
        p = run([ns.node, ns.validator, path])
        print(p.stdout.strip())
        if p.returncode != 0:
            fail(f"gltf-validator rejected {path}:\n{p.stdout}\n{p.stderr}")
    elif kind in ("stl", "stl-ascii"):
        path = os.path.join(out, f"{name}.stl")
        cli(["convert", ns.model, path] + sub + (["--ascii"] if kind == "stl-ascii" else []), ns)
        with open(path, "rb") as f:
            head = f.read(6)
        if (head == b"solid ") != (kind == "stl-ascii"):
            fail(f"{path}: wrong STL flavour (starts with {head!r})")
        check_stl(path, base, ns, volume=cubes if ns.level == 0 else None)
    elif kind == "stl-scaled":
        path = os.path.join(out, f"{name}.stl")
        cli(["convert", ns.model, path, "--scale", "0.5"] + sub, ns)
        check_stl(path, base, ns, volume=cubes / 8.0)
    elif kind == "stl-zup":
        path = os.path.join(out, f"{name}.stl")
        lo, hi = base["bbox"]["min"], base["bbox"]["max"]
        size = [h - l for l, h in zip(lo, hi)]
        for up, want in (([], [size[0], size[2], size[1]]), (["--up", "y"], size)):
            cli(["convert", ns.model, path] + sub + up, ns)
            check_stl(path, base, ns, volume=cubes if ns.level == 0 else None)
            _, a = admesh(path, ns)
            got = [h - l for l, h in zip(a["min"], a["max"])]
            if not close(got, want):
                fail(f"{path} {' '.join(up) or '(default up)'}: admesh size {got}, expected {want}")
            print(f"{path} {' '.join(up) or '+Z up'}: size {got}")
        if ns.model.endswith("chair.brl") and not close([size[0], size[2], size[1]], [4, 4, 9]):
            fail(f"the chair should be 4 x 4 x 9 with z up, is {[size[0], size[2], size[1]]}")
    elif kind == "stl-mm":
        path = os.path.join(out, f"{name}.stl")
        cli(["convert", ns.model, path, "--scale", "10", "--units", "mm"] + sub, ns)
        check_stl(path, base, ns, volume=cubes * 1000.0 if ns.level == 0 else None)
        _, a = admesh(path, ns)
        lo, hi = base["bbox"]["min"], base["bbox"]["max"]
        want = [10 * (hi[i] - lo[i]) for i in (0, 2, 1)]
        got = [h - l for l, h in zip(a["min"], a["max"])]
        if not close(got, want):
            fail(f"{path}: admesh size {got}, expected {want} (10 mm per cube)")
        print(f"{path}: size {got} mm")
    elif kind == "gltf-mm":
        path = os.path.join(out, f"{name}.glb")
        cli(["convert", ns.model, path, "--scale", "10", "--units", "mm"] + sub, ns)
        p = run([ns.node, ns.validator, path])
        print(p.stdout.strip())
        if p.returncode != 0:
            fail(f"gltf-validator rejected {path}:\n{p.stdout}\n{p.stderr}")
        acc = glb_json(path)["accessors"][0]
        want_lo = [0.01 * v for v in base["bbox"]["min"]]
        want_hi = [0.01 * v for v in base["bbox"]["max"]]
        if not (close(acc["min"], want_lo, 1e-5) and close(acc["max"], want_hi, 1e-5)):
            fail(f"{path}: POSITION min/max {acc['min']} {acc['max']}, expected {want_lo} {want_hi} (0.01 m per cube)")
        print(f"{path}: POSITION {acc['min']} .. {acc['max']} m")
    elif kind == "obj-linear":
        srgb_path = os.path.join(out, f"{name}.obj")
        lin_path = os.path.join(out, f"{name}-linear.obj")
        cli(["convert", ns.model, srgb_path] + sub, ns)
        cli(["convert", ns.model, lin_path, "--mtl-linear"] + sub, ns)
        srgb = read_materials(os.path.join(out, f"{name}.mtl"))
        lin = read_materials(os.path.join(out, f"{name}-linear.mtl"))
        if not srgb or set(srgb) != set(lin):
            fail(f"materials differ: {sorted(srgb)} vs {sorted(lin)}")
        for m, s_ in srgb.items():
            want = [srgb_to_linear(c) for c in s_["Kd"]]
            if not close(lin[m]["Kd"], want, 1e-6):
                fail(f"{m}: linear Kd {lin[m]['Kd']}, expected {want} (from sRGB {s_['Kd']})")
            for mats in (s_, lin[m]):
                if "Tr" in mats:
                    fail(f"{m}: a Tr line (it conflicts with d)")
                if mats.get("illum") != (4 if mats["d"] < 1 else 2):
                    fail(f"{m}: illum {mats.get('illum')} with d {mats['d']}")
        with open(srgb_path) as a, open(lin_path) as b:
            geo = lambda t: [l for l in t.splitlines() if not l.startswith(("mtllib", "o ", "#"))]
            if geo(a.read()) != geo(b.read()):
                fail("--mtl-linear changed the geometry")
        print(f"{lin_path}: {len(lin)} materials, Kd = sRGB->linear of {srgb_path}'s, d/illum consistent, no Tr")
    elif kind == "obj":
        path = os.path.join(out, f"{name}.obj")
        cli(["convert", ns.model, path] + sub, ns)
        mtl = os.path.join(out, f"{name}.mtl")
        if not os.path.exists(mtl):
            fail(f"{mtl} was not written")
        with open(path) as f:
            text = f.read()
        if f"mtllib {name}.mtl\n" not in text:
            fail("no mtllib line")
        tok = re.compile(r"^[0-9]+/[0-9]*/[0-9]+$")  # v//vn, or v/vt/vn on faces with a tile
        nfaces = 0
        for line in text.splitlines():
            if line.startswith("f "):
                nfaces += 1
                for t in line.split()[1:]:
                    if not tok.match(t):
                        fail(f"bad face token {t!r} in {line!r}")
        if nfaces != base["faces"]:
            fail(f"{nfaces} faces written, expected {base['faces']}")
        back = info(path, ns)
        for k in ("vertices", "edges", "faces", "triangles", "shells", "closed", "manifold", "oriented"):
            if back[k] != base[k]:
                fail(f"OBJ read back: {k} {back[k]} != {base[k]}")
        if abs(back["volume"] - base["volume"]) > 1e-9 * max(1.0, abs(base["volume"])):
            fail(f"OBJ read back: volume {back['volume']} != {base['volume']}")
        print(f"{path}: {nfaces} faces, read back identical topology, volume {back['volume']}")
    elif kind == "brl":
        path = os.path.join(out, f"{name}.brl")
        cli(["convert", ns.model, path], ns)
        again = os.path.join(out, f"{name}-again.brl")
        cli(["convert", path, again], ns)
        with open(path, "rb") as a, open(again, "rb") as b:
            if a.read() != b.read():
                fail("BRL written twice differs")
        # Cubes stay cubes: type 1, or type 1.1 when the model has entity cubes, type 1.2 when it has
        # a texture or materials (as the file it came from).
        with open(ns.model) as f:
            looked = "type 1.2\n" in f.read(200)
        expected = "type 1.2\n" if looked else "type 1.1\n" if base.get("entityCubes", 0) else "type 1\n"
        with open(path) as f:
            if expected not in f.read():
                fail(f"a cube model at level 0 must be written as {expected.strip()}")
        if info(path, ns) != base:
            fail("BRL read back differs")
        print(f"{path}: {expected.strip()}, stable, same model")
    elif kind == "3mf":
        path = os.path.join(out, f"{name}.3mf")
        cli(["convert", ns.model, path] + sub, ns)
        r = check_3mf(path, base, ns, scale=1.0)
        if name == "chair" and ns.level == 0:
            size = [b - a for a, b in zip(r["bbox"]["min"], r["bbox"]["max"])]
            if size != [4, 4, 9]:
                fail(f"the chair is {size} mm, expected 4 x 4 wide and 9 high in z")
        if ns.level == 0:
            half = os.path.join(out, f"{name}-half.3mf")
            cli(["convert", ns.model, half, "--scale", "0.5"], ns)
            check_3mf(half, base, ns, scale=0.5)
    else:
        fail(f"unknown kind {kind}")
    print("PASS")


if __name__ == "__main__":
    main()
