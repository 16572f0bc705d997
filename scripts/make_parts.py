#!/usr/bin/env python3
"""Generates the sample CAD parts (closed, non-convex triangle meshes, mm, PLY with normals).

  plate:   a rounded plate with an off-centre through hole (the light part of the reference
           scenes: 36 x 23 x 8 mm, 8 mm hole; 256 triangles at --segments 32 --rings 1 --slices 1)
  channel: a U-channel (notched block), 27 x 15 x 9 mm with a 7 mm wide, 5 mm deep notch

Hard parts shaped like real industrial pieces (for physics tests and benchmarks):
  pegs:       a 40 x 10 x 6 mm base with three 4 x 4 x 12 mm pegs (an extruded comb)
  l_bracket:  an L bracket, 30 x 25 mm legs, 3 mm thick, 16 mm wide
  t_bracket:  a T bracket, 36 mm flange, 24 mm stem, 3 mm thick, 14 mm wide
  cup:        a cup, 24 mm across, 20 mm tall, 1.5 mm wall, 17 mm deep cavity
  fin:        a 30 x 12 x 4 mm base with a 0.8 mm thin fin, 14 mm tall
  ring:       a ring (washer), 30 mm across, 18 mm hole, 5 mm thick
  blind_hole: a boss-topped cylinder, 22 mm across, with a 10 mm blind hole 14 mm deep
  boss:       a 36 mm disc, 4 mm thick, with a 10 mm boss, 14 mm tall (a stepped shaft)
--segments sets the points around revolved parts; --slices subdivides the revolved profile and
the extrusions (more triangles: a 41k-triangle cup is --segments 256 --slices 16).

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
            # A vertex inside the ear or on its new diagonal (a collinear vertex) blocks it: cutting
            # there would leave a T-junction with the side walls.
            if any(cross(poly[i], poly[j], poly[p]) >= 0 and cross(poly[j], poly[l], poly[p]) >= 0 and cross(poly[l], poly[i], poly[p]) >= 0
                   for p in idx if p not in (i, j, l)):
                continue
            out.append((i, j, l))
            idx.pop(k)
            break
        else:
            raise RuntimeError("ear clipping failed: the profile is not a simple polygon")
    out.append(tuple(idx))
    return out


def oriented(m):
    """Flips every face if the signed volume is negative (inward-facing)."""
    vol = 0.0
    for a, b, c in m.f:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = m.v[a][:3], m.v[b][:3], m.v[c][:3]
        vol += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6.0
    if vol < 0:
        m.f = [(a, c, b) for a, b, c in m.f]
    return m


def subdivide_polyline(pts, slices, closed):
    """Splits every edge of a polyline into `slices` pieces (vertices on long faces)."""
    out = []
    n = len(pts)
    for i in range(n if closed else n - 1):
        (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % n]
        for s in range(slices):
            t = s / slices
            out.append((x0 + t * (x1 - x0), y0 + t * (y1 - y0)))
    if not closed:
        out.append(pts[-1])
    return out


def extrude(prof, depth, slices=1):
    """A simple polygon in (x, z) extruded along y over [-depth/2, depth/2]; flat normals."""
    m = Mesh()
    n = len(prof)
    hy = depth / 2
    area = sum(prof[i][0] * prof[(i + 1) % n][1] - prof[(i + 1) % n][0] * prof[i][1] for i in range(n)) / 2
    if area < 0:
        prof = prof[::-1]
    for e in range(n):
        (x0, z0), (x1, z1) = prof[e], prof[(e + 1) % n]
        ex, ez = x1 - x0, z1 - z0
        ln = math.hypot(ex, ez)
        nrm = (ez / ln, 0.0, -ex / ln)
        ids = [[m.vert((x0 + t * ex, -hy + depth * s / slices, z0 + t * ez), nrm) for s in range(slices + 1)] for t in (0.0, 1.0)]
        for s in range(slices):
            m.quad(ids[0][s], ids[0][s + 1], ids[1][s + 1], ids[1][s])
    tris = ear_clip(prof)
    for y, ny in ((-hy, -1.0), (hy, 1.0)):
        ids = [m.vert((x, y, z), (0, ny, 0)) for x, z in prof]
        for a, b, c in tris:
            m.f.append((ids[a], ids[b], ids[c]) if ny < 0 else (ids[a], ids[c], ids[b]))
    return oriented(m)


def revolve_edges(m, prof, edges, segments):
    """Revolves the profile edges (i, j) about z: a ring of quads per edge (a fan at the axis)."""
    ang = [2 * math.pi * i / segments for i in range(segments)]
    for e0, e1 in edges:
        (r0, z0), (r1, z1) = prof[e0], prof[e1]
        er, ez = r1 - r0, z1 - z0
        ln = math.hypot(er, ez)
        nr, nz = ez / ln, -er / ln
        ring0 = [m.vert((r0 * math.cos(a), r0 * math.sin(a), z0), (nr * math.cos(a), nr * math.sin(a), nz)) for a in ang]
        ring1 = [m.vert((r1 * math.cos(a), r1 * math.sin(a), z1), (nr * math.cos(a), nr * math.sin(a), nz)) for a in ang]
        for i in range(segments):
            j = (i + 1) % segments
            if r0 == 0:
                m.f.append((ring0[i], ring1[i], ring1[j]))
            elif r1 == 0:
                m.f.append((ring0[i], ring1[i], ring0[j]))
            else:
                m.quad(ring0[i], ring1[i], ring1[j], ring0[j])
    return oriented(m)


def revolve(prof, segments=48, slices=1):
    """An open profile in (r, z), from the axis (r = 0) back to the axis, revolved about z.
    Vertices on the axis become poles; flat normals per profile edge."""
    prof = subdivide_polyline(prof, slices, closed=False)
    return revolve_edges(Mesh(), prof, [(e, e + 1) for e in range(len(prof) - 1)], segments)


def revolve_annulus(prof, segments=48, slices=1):
    """A closed profile in (r, z) with r > 0 (a ring's cross-section) revolved about z."""
    prof = subdivide_polyline(prof, slices, closed=True)
    return revolve_edges(Mesh(), prof, [(e, (e + 1) % len(prof)) for e in range(len(prof))], segments)


def centred(prof):
    """Shifts a profile so that its bounding box is centred on the origin."""
    xs, zs = [p[0] for p in prof], [p[1] for p in prof]
    cx, cz = (min(xs) + max(xs)) / 2, (min(zs) + max(zs)) / 2
    return [(x - cx, z - cz) for x, z in prof]


def hard_part(kind, segments, slices):
    if kind == "pegs":  # comb: base 40 x 6 with three 4 mm pegs 12 mm tall, 10 mm deep
        prof = [(0, 0), (40, 0), (40, 6), (36, 6), (36, 18), (32, 18), (32, 6), (22, 6), (22, 18), (18, 18), (18, 6),
                (8, 6), (8, 18), (4, 18), (4, 6), (0, 6)]
        return extrude(centred(prof), 10, slices)
    if kind == "l_bracket":
        prof = [(0, 0), (30, 0), (30, 3), (3, 3), (3, 25), (0, 25)]
        return extrude(centred(prof), 16, slices)
    if kind == "t_bracket":
        prof = [(0, 24), (0, 27), (36, 27), (36, 24), (19.5, 24), (19.5, 0), (16.5, 0), (16.5, 24)]
        return extrude(centred(prof), 14, slices)
    if kind == "fin":
        prof = [(0, 0), (30, 0), (30, 4), (15.4, 4), (15.4, 18), (14.6, 18), (14.6, 4), (0, 4)]
        return extrude(centred(prof), 12, slices)
    if kind == "cup":  # axis -> outer bottom -> outer wall -> rim -> inner wall -> inner bottom -> axis
        return revolve([(0, -10), (12, -10), (12, 10), (10.5, 10), (10.5, -7), (0, -7)], segments, slices)
    if kind == "ring":
        return revolve_annulus([(9, -2.5), (15, -2.5), (15, 2.5), (9, 2.5)], segments, slices)
    if kind == "blind_hole":
        return revolve([(0, -8), (11, -8), (11, 8), (5, 8), (5, -6), (0, -6)], segments, slices)
    if kind == "boss":
        return revolve([(0, -9), (18, -9), (18, -5), (5, -5), (5, 9), (0, 9)], segments, slices)
    raise ValueError(kind)


HARD_PARTS = ["pegs", "l_bracket", "t_bracket", "cup", "fin", "ring", "blind_hole", "boss"]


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
    ap.add_argument("kind", choices=["plate", "channel"] + HARD_PARTS)
    ap.add_argument("out")
    ap.add_argument("--segments", type=int, default=48, help="plate: points around the hole and the rim")
    ap.add_argument("--rings", type=int, default=2, help="plate: rings between hole and rim")
    ap.add_argument("--slices", type=int, default=2, help="wall subdivisions")
    ap.add_argument("--binary", action="store_true", help="binary little-endian PLY")
    a = ap.parse_args()
    if a.kind == "plate":
        m = plate(segments=a.segments, rings=a.rings, slices=a.slices)
    elif a.kind == "channel":
        m = channel(slices=a.slices)
    else:
        m = hard_part(a.kind, a.segments, a.slices)
    check_closed(m)
    write_ply(m, a.out, a.binary)
    print(f"{a.out}: {len(m.v)} vertices, {len(m.f)} triangles", file=sys.stderr)


if __name__ == "__main__":
    main()
