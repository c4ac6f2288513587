"""Small meshes for the scenes that bring their geometry as files: boxes, cylinders and prisms
as polygons, placed by a pose, written as Movie.BYU (one part each) or as an ASCII STL.
Lengths in mm; a shape's frame is at the centre of its bottom face, z up (docs/formats.md)."""

import math


def pose(x, y, z, rz=0.0, ry=0.0, rx=0.0):
    """The 3x4 matrix of a pose `x y z rz ry rx`: R = Rz(rz) Ry(ry) Rx(rx), degrees."""
    a, b, c = (math.radians(v) for v in (rz, ry, rx))
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    r = [[ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc],
         [sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc],
         [-sb, cb * sc, cb * cc]]
    return [r[0] + [x], r[1] + [y], r[2] + [z]]


def _apply(m, p):
    return tuple(m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3] for i in range(3))


def prism(outline, h, m=None):
    """A prism of height h over a counter-clockwise outline [(x, y), ...] at z = 0: its
    vertices and its polygons (0-based indices, counter-clockwise seen from outside)."""
    n = len(outline)
    verts = [(x, y, 0.0) for x, y in outline] + [(x, y, h) for x, y in outline]
    polys = [list(range(n - 1, -1, -1)), list(range(n, 2 * n))]
    polys += [[i, (i + 1) % n, n + (i + 1) % n, n + i] for i in range(n)]
    if m is not None:
        verts = [_apply(m, v) for v in verts]
    return verts, polys


def box(lx, ly, lz, m=None):
    hx, hy = lx / 2, ly / 2
    return prism([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)], lz, m)


def cylinder(r, h, segments=12, m=None):
    return prism([(r * math.cos(2 * math.pi * k / segments), r * math.sin(2 * math.pi * k / segments))
                  for k in range(segments)], h, m)


def _num(v):
    s = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def byu_text(parts):
    """Movie.BYU: one part per (vertices, polygons); indices 1-based, each polygon's last
    negative."""
    verts, polys, ranges = [], [], []
    for v, p in parts:
        base = len(verts)
        first = len(polys) + 1
        verts += v
        polys += [[base + i for i in poly] for poly in p]
        ranges.append((first, len(polys)))
    edges = sum(len(p) for p in polys)
    lines = [f"{len(parts)} {len(verts)} {len(polys)} {edges}"]
    lines += [f"{a} {b}" for a, b in ranges]
    lines += [" ".join(_num(c) for c in v) for v in verts]
    for p in polys:
        idx = [i + 1 for i in p]
        idx[-1] = -idx[-1]
        lines.append(" ".join(str(i) for i in idx))
    return "\n".join(lines) + "\n"


def write_byu(path, parts):
    """Writes byu_text(parts) to path."""
    with open(path, "w") as f:
        f.write(byu_text(parts))


def write_stl(path, name, part):
    """An ASCII STL of one part, its polygons split into triangle fans."""
    verts, polys = part
    out = [f"solid {name}"]
    for p in polys:
        for k in range(1, len(p) - 1):
            a, b, c = verts[p[0]], verts[p[k]], verts[p[k + 1]]
            u = [b[i] - a[i] for i in range(3)]
            w = [c[i] - a[i] for i in range(3)]
            nrm = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
            ln = math.sqrt(sum(x * x for x in nrm)) or 1.0
            out.append("  facet normal " + " ".join(_num(x / ln) for x in nrm))
            out.append("    outer loop")
            out += ["      vertex " + " ".join(_num(x) for x in v) for v in (a, b, c)]
            out.append("    endloop")
            out.append("  endfacet")
    out.append(f"endsolid {name}")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
