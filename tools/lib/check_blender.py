#!/usr/bin/env python3
"""Imports every export of every example into Blender (tools/check-blender) and checks that it
arrives upright and at its size (one cube = one Blender unit with the default options: glTF, OBJ
and FBX are metres, STL's millimetre numbers are read as units), closed, with its faces, and with
the model's colours as Blender's linear values. OBJ with sRGB MTL colours (the default, what
three.js reads) and FBX (whose DiffuseColor three.js's FBXLoader reads as sRGB) arrive with the
sRGB numbers taken as linear, lighter: those rows pass only if that is exactly what happened;
--linear-colours is what Blender wants for OBJ and FBX.
  check_blender.py --cli bricklayer-cli --blender blender --examples DIR --out DIR"""
import argparse
import json
import os
import subprocess
import sys

FORMATS = {  # id: (extension, CLI flags, colours Blender should hold, faces as: quads|triangles)
    "glb": (".glb", [], "linear", "triangles"),
    "gltf": (".gltf", [], "linear", "triangles"),
    "obj-linear": (".obj", ["--linear-colours"], "linear", "quads"),
    "obj": (".obj", [], "srgb-as-linear", "quads"),
    "stl": (".stl", [], None, "triangles"),
    "fbx": (".fbx", [], "srgb-as-linear", "quads"),  # like OBJ's sRGB MTL: three.js reads sRGB, Blender linear
    "fbx-linear": (".fbx", ["--linear-colours"], "linear", "quads"),
}


def linear(c):
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--blender", required=True)
    ap.add_argument("--examples", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--levels", default="0,2")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    here = os.path.dirname(os.path.abspath(__file__))
    failures = 0
    for name in sorted(f for f in os.listdir(a.examples) if f.endswith(".brl")):
        model = os.path.join(a.examples, name)
        for level in a.levels.split(","):
            info = json.loads(run([a.cli, "info", model, "--subdiv", level]))
            lo, hi = info["bbox"]["min"], info["bbox"]["max"]
            # Blender is +Z up: the model's (x, y, z) is Blender's (x, -z, y).
            want_lo, want_hi = [lo[0], -hi[2], lo[1]], [hi[0], -lo[2], hi[1]]
            for fmt, (ext, flags, colours, faces_as) in FORMATS.items():
                out = os.path.join(a.out, f"{name[:-4]}-L{level}-{fmt}{ext}")
                run([a.cli, "convert", model, out, "--subdiv", level] + flags)
                proc = subprocess.run([a.blender, "-b", "--factory-startup", "--python",
                                       os.path.join(here, "blender_import.py"), "--", out, fmt],
                                      capture_output=True, text=True)
                line = next((l for l in proc.stdout.splitlines() if l.startswith("BLENDER_RESULT ")), None)
                if line is None:  # the import failed: Blender's own last words
                    failures += 1
                    print(f"FAIL {name} L{level} {fmt:10s} no import: {(proc.stdout + proc.stderr).strip().splitlines()[-3:]}")
                    continue
                got = json.loads(line[len("BLENDER_RESULT "):])
                problems = []
                if any(abs(g - w) > 1e-4 for g, w in zip(got["lo"] + got["hi"], want_lo + want_hi)):
                    problems.append(f"bounds {got['lo']}..{got['hi']}, expected {want_lo}..{want_hi}")
                want_faces = info["triangles"] if faces_as == "triangles" else info["faces"]
                if got["faces"] != want_faces:
                    problems.append(f"{got['faces']} faces, expected {want_faces}")
                if got["openEdges"]:
                    problems.append(f"{got['openEdges']} open edges")
                if colours:
                    conv = linear if colours == "linear" else (lambda c: c)
                    want = sorted(tuple(conv(c) for c in col[:3]) + (col[3],) for col in info["colors"])
                    have = sorted(tuple(col) for col in got["colours"])
                    close = len(want) == len(have) and all(abs(w - h) <= 2e-3 for ws, hs in zip(want, have) for w, h in zip(ws, hs))
                    if not close:
                        problems.append(f"colours {have}, expected {want}")
                status = "ok  " if not problems else "FAIL"
                failures += bool(problems)
                size = [round(h - l, 4) for l, h in zip(got["lo"], got["hi"])]
                note = "; ".join(problems) if problems else f"size {size} (x, y, z up), {got['faces']} faces, closed"
                print(f"{status} {name} L{level} {fmt:10s} {note}", flush=True)
    print(f"{failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
