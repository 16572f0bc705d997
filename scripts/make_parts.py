#!/usr/bin/env python3
"""Generates the sample CAD parts (closed, non-convex triangle meshes, mm, PLY with normals).

  plate:   a rounded plate with an off-centre through hole (the light part of the reference
           scenes: 36 x 23 x 8 mm, 8 mm hole; 256 triangles at --segments 32 --rings 1 --slices 1)
  channel: a U-channel (notched block), 27 x 15 x 9 mm with a 7 mm wide, 5 mm deep notch

Only the Python standard library is used. Examples:
  scripts/make_parts.py plate scenes/models/plate.ply
  scripts/make_parts.py plate /tmp/plate20k.ply --segments 256 --rings 10 --slices 10   # ~20k triangles
"""
import argparse
import math
import struct
import sys


def rounded_rect_point(theta, cx, cy, hx, hy, r):
    """Point where the ray from (cx, cy) at angle theta leaves the rounded rectangle
    [-hx, hx] x [-hy, hy] with corner radius r (the rectangle is star-shaped around any
    interior point, so this is well defined). Found by bisection on the signed distance."""
    dx, dy = math.cos(theta), math.sin(theta)

    def sdf(x, y):
        qx, qy = abs(x) - (hx - r), abs(y) - (hy - r)
        return math.hypot(max(qx, 0.0), max(qy, 0.0)) + min(max(qx, qy), 0.0) - r

    lo, hi = 0.0, 2.0 * math.hypot(hx, hy) + 2 * math.hypot(cx, cy)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if sdf(cx + mid * dx, cy + mid * dy) < 0:
            lo = mid
        else:
            hi = mid
    x, y = cx + lo * dx, cy + lo * dy
    # Outward normal from the gradient of the distance field.
    e = 1e-6
    gx = sdf(x + e, y) - sdf(x - e, y)
    gy = sdf(x, y + e) - sdf(x, y - e)
    n = math.hypot(gx, gy) or 1.0
    return x, y, gx / n, gy / n


class Mesh:
    def __init__(self):
        self.v = []  # (x, y, z, nx, ny, nz)
        self.f = []

    def vert(self, p, n):
        self.v.append((*p, *n))
        return len(self.v) - 1

    def quad(self, a, b, c, d):
        """Counter-clockwise a, b, c, d seen from outside."""
        self.f.append((a, b, c))
        self.f.append((a, c, d))


def plate(sx=36.0, sy=23.0, sz=8.0, hole_d=8.0, hole_off=(-7.0, 0.0), corner=3.0, segments=32, rings=1, slices=1):
    m = Mesh()
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    cx, cy = hole_off
    r = hole_d / 2
    outer = [rounded_rect_point(2 * math.pi * i / segments, cx, cy, hx, hy, corner) for i in range(segments)]
    inner = [(cx + r * math.cos(2 * math.pi * i / segments), cy + r * math.sin(2 * math.pi * i / segments)) for i in range(segments)]

    def ring_point(i, k):  # k = 0 at the hole, k = rings at the outer edge
        t = k / rings
        return (inner[i][0] + t * (outer[i][0] - inner[i][0]), inner[i][1] + t * (outer[i][1] - inner[i][1]))

    for z, nz in ((hz, 1.0), (-hz, -1.0)):  # top and bottom caps
        ids = [[m.vert((*ring_point(i, k), z), (0, 0, nz)) for k in range(rings + 1)] for i in range(segments)]
        for i in range(segments):
            j = (i + 1) % segments
            for k in range(rings):
                a, b, c, d = ids[i][k], ids[i][k + 1], ids[j][k + 1], ids[j][k]
                if nz > 0:
                    m.quad(a, b, c, d)
                else:
                    m.quad(a, d, c, b)
    # Outer wall (normals from the rounded rectangle) and the hole's wall (normals inward).
    for wall in ("outer", "inner"):
        ids = []
        for i in range(segments):
            if wall == "outer":
                x, y, nx, ny = outer[i]
            else:
                x, y = inner[i]
                nx, ny = -(x - cx) / r, -(y - cy) / r
            ids.append([m.vert((x, y, -hz + sz * s / slices), (nx, ny, 0)) for s in range(slices + 1)])
        for i in range(segments):
            j = (i + 1) % segments
            for s in range(slices):
                a, b, c, d = ids[i][s], ids[j][s], ids[j][s + 1], ids[i][s + 1]
                if wall == "outer":
                    m.quad(a, b, c, d)
                else:
                    m.quad(a, d, c, b)
    return m


def channel(sx=27.0, sy=15.0, sz=9.0, notch_w=7.0, notch_d=5.0, slices=1):
    """U-channel: the profile (in x-z) of a block with a rectangular notch cut from the top,
    extruded along y. Each face is its own vertex group (sharp edges keep flat normals)."""
    m = Mesh()
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    nw = notch_w / 2
    # Profile, counter-clockwise in (x, z).
    prof = [(-hx, -hz), (hx, -hz), (hx, hz), (nw, hz), (nw, hz - notch_d), (-nw, hz - notch_d), (-nw, hz), (-hx, hz)]
    n = len(prof)
    # Side walls: each profile edge extruded along y.
    for e in range(n):
        (x0, z0), (x1, z1) = prof[e], prof[(e + 1) % n]
        ex, ez = x1 - x0, z1 - z0
        ln = math.hypot(ex, ez)
        nrm = (ez / ln, 0.0, -ex / ln)  # outward for a counter-clockwise profile in (x, z)
        ids = [[m.vert((x0 + t * ex, -hy + sy * s / slices, z0 + t * ez), nrm) for s in range(slices + 1)] for t in (0.0, 1.0)]
        for s in range(slices):
            a, b, c, d = ids[0][s], ids[1][s], ids[1][s + 1], ids[0][s + 1]
            m.quad(a, d, c, b)
    # End caps at y = -hy and y = +hy, triangulated by ear clipping of the (non-convex) profile.
    tris = ear_clip(prof)
    for y, ny in ((-hy, -1.0), (hy, 1.0)):
        ids = [m.vert((x, y, z), (0, ny, 0)) for x, z in prof]
        for a, b, c in tris:
            # Profile is CCW in (x, z); seen from -y that is clockwise... pick winding by ny.
            m.f.append((ids[a], ids[b], ids[c]) if ny < 0 else (ids[a], ids[c], ids[b]))
    return m


def ear_clip(poly):
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    idx = list(range(len(poly)))
    out = []
    while len(idx) > 3:
        for k in range(len(idx)):
            i, j, l = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            if cross(poly[i], poly[j], poly[l]) <= 0:
                continue  # reflex corner
            if any(cross(poly[i], poly[j], poly[p]) > 0 and cross(poly[j], poly[l], poly[p]) > 0 and cross(poly[l], poly[i], poly[p]) > 0
                   for p in idx if p not in (i, j, l)):
                continue
            out.append((i, j, l))
            idx.pop(k)
            break
        else:
            raise RuntimeError("ear clipping failed: the profile is not a simple polygon")
    out.append(tuple(idx))
    return out


def check_closed(m):
    """Every edge (by position) used exactly twice, in opposite directions: a closed, consistently oriented surface."""
    key = lambda i: tuple(round(c, 6) for c in m.v[i][:3])
    edges = {}
    for a, b, c in m.f:
        for u, v in ((a, b), (b, c), (c, a)):
            edges[(key(u), key(v))] = edges.get((key(u), key(v)), 0) + 1
    bad = [e for e, n in edges.items() if n != 1 or edges.get((e[1], e[0]), 0) != 1]
    if bad:
        raise RuntimeError(f"mesh is not closed and consistently oriented ({len(bad)} bad edges)")


def write_ply(m, path, binary):
    header = ("ply\nformat {} 1.0\ncomment binsynth sample part, units mm, made by scripts/make_parts.py\n"
              "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\n"
              "element face {}\nproperty list uchar int vertex_indices\nend_header\n").format(
        "binary_little_endian" if binary else "ascii", len(m.v), len(m.f))
    with open(path, "wb") as out:
        out.write(header.encode())
        if binary:
            out.write(b"".join(struct.pack("<6f", *v) for v in m.v))
            out.write(b"".join(struct.pack("<B3i", 3, *f) for f in m.f))
        else:
            out.write("".join("{:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g}\n".format(*v) for v in m.v).encode())
            out.write("".join("3 {} {} {}\n".format(*f) for f in m.f).encode())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["plate", "channel"])
    ap.add_argument("out")
    ap.add_argument("--segments", type=int, default=48, help="plate: points around the hole and the rim")
    ap.add_argument("--rings", type=int, default=2, help="plate: rings between hole and rim")
    ap.add_argument("--slices", type=int, default=2, help="wall subdivisions")
    ap.add_argument("--binary", action="store_true", help="binary little-endian PLY")
    a = ap.parse_args()
    m = plate(segments=a.segments, rings=a.rings, slices=a.slices) if a.kind == "plate" else channel(slices=a.slices)
    check_closed(m)
    write_ply(m, a.out, a.binary)
    print(f"{a.out}: {len(m.v)} vertices, {len(m.f)} triangles", file=sys.stderr)


if __name__ == "__main__":
    main()
