#!/usr/bin/env python3
"""bricklayer-cli on bad input: a non-zero exit and exactly one line on stderr that says
what is wrong (and, for parse errors, the line). Also: success is silent on stderr."""
import argparse
import os
import random
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--examples", required=True)
    ap.add_argument("--data", required=True)
    ns = ap.parse_args()
    os.makedirs(ns.out, exist_ok=True)

    def put(name, data):
        path = os.path.join(ns.out, name)
        with open(path, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode())
        return path

    rnd = random.Random(5)
    ship = os.path.join(ns.examples, "spaceship.brl")
    with open(ship, "rb") as f:
        ship_bytes = f.read()
    bad_count = put("bad_count.brl", "# x\ntype 1\ncube 0 0 0 1 2 3\n")
    truncated = put("truncated.brl", ship_bytes[: len(ship_bytes) // 2 + 7])
    garbage = put("garbage.brl", bytes(rnd.randrange(256) for _ in range(3000)))
    nan = put("nan.brl", "type 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 nan\n")
    idx = put("index.brl", "type 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\ne 0 1\ne 1 2\ne 2 0\nf 0 1 7 0 1 2 1 1 1 1 0\n")
    bad_obj = put("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    empty_obj = put("empty.obj", "# nothing\n")
    fbx = put("model.fbx", "whatever")
    stl_in = put("model.stl", "solid x\nendsolid x\n")
    out = os.path.join(ns.out, "out")
    cmds_ok = put("cmds_ok.json", '[{"op": "selectAll"}]')
    cmds_bad = put("cmds_bad.json", '[{"op": "selectAll"}, {"op": "extrude"}, {"op": "move"}]')
    cmds_unknown = put("cmds_unknown.json", '[{"op": "selectAll"}, {"op": "frobnicate"}]')
    cmds_broken = put("cmds_broken.json", '[{"op": "selectAll"}')

    cases = [
        ([], None),
        (["frobnicate"], "unknown command"),
        (["convert", ship], "needs IN and OUT"),
        (["convert", ship, out + ".glb", "--bogus"], "unknown option"),
        (["convert", os.path.join(ns.out, "missing.brl"), out + ".glb"], "cannot open"),
        (["convert", fbx, out + ".glb"], "unknown input file type"),
        (["convert", stl_in, out + ".glb"], "no triangles"),
        (["convert", ship, out + ".xyz"], "unknown output file type"),
        (["convert", ship, out + ".glb", "--subdiv", "9"], "--subdiv"),
        (["convert", ship, out + ".glb", "--subdiv"], "needs a value"),
        (["convert", ship, out + ".glb", "--scale", "-2"], "--scale"),
        (["convert", ship, out + ".glb", "--scale", "abc"], "--scale"),
        (["convert", ship, out + ".glb", "--ascii"], "--ascii"),
        (["convert", ship, out + ".stl", "--units", "inch"], "--units must be mm, cm or m, got 'inch'"),
        (["convert", ship, out + ".stl", "--units"], "needs a value"),
        (["convert", ship, out + ".stl", "--up", "x"], "--up must be y or z, got 'x'"),
        (["convert", ship, out + ".glb", "--up", "z"], "+Y up"),
        (["convert", ship, out + ".stl", "--mtl-linear"], "--linear-colours (--mtl-linear) applies to .obj and .fbx"),
        (["convert", ship, os.path.join(ns.out, "no", "such", "dir.glb")], "cannot write"),
        (["convert", bad_count, out + ".glb"], "line 3: expected 51 numbers after 'cube', got 6"),
        (["convert", truncated, out + ".stl"], "line "),
        (["info", garbage], "line "),
        (["info", nan], "line 5"),
        (["info", idx], "line 8: face uses vertex 7"),
        (["info", bad_obj], "line 4"),
        (["info", empty_obj], "no faces"),
        (["info"], "info needs IN"),
        (["info", ship, "--subdiv", "x"], "--subdiv"),
        (["apply", ship, out + ".brl"], "apply needs IN, OUT and COMMANDS.json"),
        (["apply", ship, out + ".xyz", cmds_ok], "unknown output file type"),
        (["apply", ship, out + ".glb", cmds_ok, "--ascii"], "--ascii"),
        (["apply", ship, out + ".stl", cmds_ok, "--mtl-linear"], "--linear-colours (--mtl-linear) applies to .obj and .fbx"),
        (["apply", ship, out + ".brl", cmds_ok, "--bogus"], "unknown option"),
        (["apply", ship, out + ".brl", os.path.join(ns.out, "missing.json")], "cannot open"),
        (["apply", fbx, out + ".brl", cmds_ok], "unknown input file type"),
        (["apply", bad_count, out + ".brl", cmds_ok], "line 3: expected 51 numbers"),
        (["apply", ship, out + ".brl", cmds_broken], "not valid JSON"),
        (["apply", ship, out + ".brl", cmds_unknown], "command 1 (counting from 0): unknown op 'frobnicate'"),
        # The spaceship's selectAll selects every cube, whose open faces extrude; move has no direction.
        (["apply", ship, out + ".brl", cmds_bad], "command 2 (counting from 0), move, failed: missing argument 'direction'"),
        (["apply", ship, os.path.join(ns.out, "no", "such", "dir.brl"), cmds_ok], "cannot write"),
        (["help", "frobnicate"], "help knows only 'commands'"),
        (["help", "commands", "--yaml"], "help commands takes only --json"),
    ]
    failures = 0
    for args, expect in cases:
        p = subprocess.run([ns.cli] + args, capture_output=True, text=True, errors="replace")
        err = p.stderr
        lines = err.splitlines()
        ok = p.returncode != 0 and len(lines) == 1 and err.endswith("\n") and lines[0].strip() != ""
        if expect is not None and ok:
            ok = expect in lines[0]
        if args[:1] in (["info"], ["help"]) and p.stdout:
            ok = False
        status = "ok  " if ok else "FAIL"
        print(f"{status} {' '.join(args[:1] + [os.path.basename(a) for a in args[1:]])} -> exit {p.returncode}: {err.strip()!r}")
        if not ok:
            failures += 1
            if expect is not None:
                print(f"     expected one line containing {expect!r}")

    # A command list past the cap (64 MiB) on standard input: refused without parsing it.
    p = subprocess.run([ns.cli, "apply", ship, out + ".brl", "-"], input=b" " * ((64 << 20) + 1), capture_output=True)
    err = p.stderr.decode(errors="replace")
    ok = p.returncode != 0 and "standard input is too large" in err and len(err.splitlines()) == 1
    print(f"{'ok  ' if ok else 'FAIL'} apply - (65 MiB on stdin) -> exit {p.returncode}: {err.strip()!r}")
    failures += 0 if ok else 1

    # Success is silent on stderr and exits 0.
    for args in (["convert", ship, out + ".glb"], ["info", os.path.join(ns.data, "thesis_fig57.brl")],
                 ["apply", ship, out + ".brl", cmds_ok], ["help", "commands"]):
        p = subprocess.run([ns.cli] + args, capture_output=True, text=True)
        ok = p.returncode == 0 and p.stderr == ""
        print(f"{'ok  ' if ok else 'FAIL'} {' '.join(args[:1])} (valid) -> exit {p.returncode}")
        failures += 0 if ok else 1

    if failures:
        print(f"FAIL: {failures} case(s)")
        sys.exit(1)
    print("PASS")


if __name__ == "__main__":
    main()
