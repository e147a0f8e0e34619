#!/usr/bin/env python3
"""Joins two runs of bl_bench (native and wasm, the same code and models) line by line:
label, native, wasm, wasm / native. Usage: bench_ratio.py NATIVE.txt WASM.txt"""
import sys


def rows(path):
    out = []
    with open(path) as f:
        for line in f:
            parts = line.rstrip().rsplit(None, 1)
            if len(parts) == 2:
                try:
                    out.append((parts[0].rstrip(), float(parts[1])))
                except ValueError:
                    pass
    return out


native, wasm = rows(sys.argv[1]), dict(rows(sys.argv[2]))
print(f"{'the same pipeline, native and wasm (node)':64} {'native':>9} {'wasm':>9} {'ratio':>6}")
ratios = []
for label, a in native:
    if label not in wasm:
        continue
    b = wasm[label]
    ratio = b / a if a > 0 else float('nan')
    timed = 'bytes per' not in label
    if timed:
        ratios.append(ratio)
    print(f"{label:64} {a:9.2f} {b:9.2f} {ratio:6.2f}")
if ratios:
    ratios.sort()
    print(f"{'median wasm / native of the timings':64} {'':9} {'':9} {ratios[len(ratios) // 2]:6.2f}")
