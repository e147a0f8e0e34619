#!/usr/bin/env python3
"""Writes the web app's icons into DIR (the build runs it into build/web/icons/):
icon.svg, icon-192.png, icon-512.png (purpose "any": a rounded dark square) and
icon-maskable-512.png (full bleed, the cube inside the maskable safe circle).
Usage: make_icons.py DIR

The icon is a cube of 2 x 2 x 2 bricks seen from a corner, in the editor's colours
(web/bricklayer.css). The SVG and the PNGs are drawn from the same polygons; the PNGs are
rasterised here (python3 standard library only: exact horizontal coverage, 4 sample rows
per pixel) and written with zlib, so the build needs no image tools and git holds no images.
"""
import math
import os
import struct
import sys
import zlib

BACKGROUND = (0x1E, 0x1F, 0x22)  # the page's background
TOP, LEFT, RIGHT = (0xF2, 0xB7, 0x65), (0xE3, 0x9A, 0x3B), (0xA9, 0x68, 0x1F)  # the accent, lit from above left
GAP = 0.07  # the joint between two bricks, as a fraction of a face's side


def cube_polygons(radius):
    """[(colour, [(x, y), ...])] in unit coordinates (0..1, y down): three faces of 2 x 2
    bricks around the near corner at the centre; radius is the hexagon's circumradius."""
    cx, cy = 0.5, 0.5
    dx, dy = radius * math.cos(math.pi / 6), radius / 2
    top, bottom = (cx, cy - radius), (cx, cy + radius)
    upper_left, upper_right = (cx - dx, cy - dy), (cx + dx, cy - dy)
    lower_left, lower_right = (cx - dx, cy + dy), (cx + dx, cy + dy)
    centre = (cx, cy)
    # Each face: a corner and two edge vectors (a parallelogram).
    faces = [
        (TOP, upper_left, (top[0] - upper_left[0], top[1] - upper_left[1]), (centre[0] - upper_left[0], centre[1] - upper_left[1])),
        (LEFT, upper_left, (centre[0] - upper_left[0], centre[1] - upper_left[1]), (lower_left[0] - upper_left[0], lower_left[1] - upper_left[1])),
        (RIGHT, centre, (upper_right[0] - centre[0], upper_right[1] - centre[1]), (bottom[0] - centre[0], bottom[1] - centre[1])),
    ]
    out = []
    for colour, (ox, oy), (ax, ay), (bx, by) in faces:
        for i in range(2):
            s0, s1 = i / 2 + (GAP / 2 if i else 0), (i + 1) / 2 - (GAP / 2 if i == 0 else 0)
            for j in range(2):
                t0, t1 = j / 2 + (GAP / 2 if j else 0), (j + 1) / 2 - (GAP / 2 if j == 0 else 0)
                out.append((colour, [(ox + s * ax + t * bx, oy + s * ay + t * by) for s, t in ((s0, t0), (s1, t0), (s1, t1), (s0, t1))]))
    return out


def rounded_square(corner, segments=12):
    """A square of the whole icon with rounded corners (radius `corner`), as a polygon."""
    points = []
    for cx, cy, start in ((1 - corner, corner, -90), (1 - corner, 1 - corner, 0), (corner, 1 - corner, 90), (corner, corner, 180)):
        for k in range(segments + 1):
            a = math.radians(start + 90 * k / segments)
            points.append((cx + corner * math.cos(a), cy + corner * math.sin(a)))
    return points


def coverage(polygon, size, rows=4):
    """Coverage (0..1) of each pixel by a convex polygon, row-major, size x size."""
    pts = [(x * size, y * size) for x, y in polygon]
    edges = list(zip(pts, pts[1:] + pts[:1]))
    cover = [0.0] * (size * size)
    weight = 1.0 / rows
    for py in range(size):
        acc = [0.0] * (size + 1)  # a difference array of whole pixels, and the partial ones
        part = {}
        for r in range(rows):
            y = py + (r + 0.5) / rows
            xs = []
            for (x0, y0), (x1, y1) in edges:
                if (y0 <= y < y1) or (y1 <= y < y0):
                    xs.append(x0 + (y - y0) * (x1 - x0) / (y1 - y0))
            if len(xs) < 2:
                continue
            left, right = max(0.0, min(xs)), min(float(size), max(xs))
            if right <= left:
                continue
            il, ir = int(left), int(right)
            if il == ir:
                part[il] = part.get(il, 0.0) + (right - left) * weight
                continue
            part[il] = part.get(il, 0.0) + (il + 1 - left) * weight
            if ir < size:
                part[ir] = part.get(ir, 0.0) + (right - ir) * weight
            acc[il + 1] += weight
            acc[ir] -= weight
        run = 0.0
        row = py * size
        for px in range(size):
            run += acc[px]
            c = run + part.get(px, 0.0)
            if c > 0:
                cover[row + px] = min(1.0, c)
    return cover


def render(size, maskable):
    """RGBA bytes of the icon at size x size."""
    rgba = bytearray(size * size * 4)
    layers = [(BACKGROUND, [(0, 0), (1, 0), (1, 1), (0, 1)] if maskable else rounded_square(0.18))]
    # The maskable safe zone is the centred circle of radius 0.4: the cube's hexagon fits in it.
    by_colour = {}
    for colour, poly in cube_polygons(0.33 if maskable else 0.38):
        by_colour.setdefault(colour, []).append(poly)
    for colour, polys in [(layers[0][0], [layers[0][1]])] + list(by_colour.items()):
        covers = [coverage(p, size) for p in polys]
        for i in range(size * size):
            a = sum(c[i] for c in covers)
            if a <= 0:
                continue
            a = min(1.0, a)
            o = i * 4
            da = rgba[o + 3] / 255.0
            out_a = a + da * (1 - a)
            for k in range(3):
                rgba[o + k] = round((colour[k] * a + rgba[o + k] * da * (1 - a)) / out_a)
            rgba[o + 3] = round(out_a * 255)
    return bytes(rgba)


def png(size, rgba):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + rgba[y * size * 4:(y + 1) * size * 4] for y in range(size))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", size, size, 8, 6, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def svg():
    def hexc(c):
        return "#%02x%02x%02x" % c
    def pts(poly):
        return " ".join("%.2f,%.2f" % (x * 512, y * 512) for x, y in poly)
    body = [f'<rect width="512" height="512" rx="{0.18 * 512:.0f}" fill="{hexc(BACKGROUND)}"/>']
    body += [f'<polygon points="{pts(p)}" fill="{hexc(c)}"/>' for c, p in cube_polygons(0.38)]
    return ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 512 512" width="512" height="512">\n'
            '<title>Bricklayer</title>\n' + "\n".join(body) + "\n</svg>\n")


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    write(os.path.join(out, "icon.svg"), svg().encode())
    for size, maskable, name in ((192, False, "icon-192.png"), (512, False, "icon-512.png"), (512, True, "icon-maskable-512.png")):
        write(os.path.join(out, name), png(size, render(size, maskable)))


if __name__ == "__main__":
    main()
