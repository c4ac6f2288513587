#!/usr/bin/env python3
"""The project's own assets, built from published dimensions: the visual meshes of the
Mitsubishi RV-M1 (Movemaster EX) with its HM-01 hand, and the part meshes the scenes share,
written as Movie.BYU (docs/formats.md), one part per file for the robot.

    assets/generate.py           writes every file into assets/
    assets/generate.py --check   writes nothing; exit 1 naming each file that differs
    assets/generate.py --self-test   the check on a copy with known faults

The robot's meshes are in its link frames (docs/rvm1.md, robots/rvm1/rvm1.robot): each lies
inside the collision shape of its link (LINKS), so that a picture never shows a contact that
vetting did not measure (test robot.visual_inside). Sizes in mm, after the RV-M1's drawings:
a 300 mm shoulder height, 250 mm upper arm, 160 mm forearm, 72 mm from the wrist pitch axis to
the flange and the 107 mm HM-01 hand."""

import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
# The one Movie.BYU writer, shared with the scenes' scripts.
sys.path.insert(0, os.path.join(HERE, "..", "scenes"))
from meshgen import byu_text  # noqa: E402


# ---- polygons ------------------------------------------------------------------------------

def prism(outline, z0, z1):
    """A prism from z0 to z1 over a counter-clockwise outline [(x, y), ...]: vertices and
    polygons (0-based, counter-clockwise seen from outside)."""
    n = len(outline)
    verts = [(x, y, z0) for x, y in outline] + [(x, y, z1) for x, y in outline]
    polys = [list(range(n - 1, -1, -1)), list(range(n, 2 * n))]
    polys += [[i, (i + 1) % n, n + (i + 1) % n, n + i] for i in range(n)]
    return verts, polys


def circle(r, segments, cx=0.0, cy=0.0, a0=0.0, a1=360.0):
    """Points on a circle (or an arc from a0 to a1 degrees, both ends included)."""
    if a1 - a0 >= 360.0:
        return [(cx + r * math.cos(2 * math.pi * k / segments), cy + r * math.sin(2 * math.pi * k / segments))
                for k in range(segments)]
    return [(cx + r * math.cos(math.radians(a0 + (a1 - a0) * k / segments)),
             cy + r * math.sin(math.radians(a0 + (a1 - a0) * k / segments))) for k in range(segments + 1)]


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def chamfered_rect(hx, hy, c):
    """A rectangle +-hx by +-hy with its corners cut by c."""
    return [(-hx + c, -hy), (hx - c, -hy), (hx, -hy + c), (hx, hy - c),
            (hx - c, hy), (-hx + c, hy), (-hx, hy - c), (-hx, -hy + c)]


def transform(part, f):
    """The part with f applied to each vertex."""
    verts, polys = part
    return [f(*v) for v in verts], polys


def merge(*parts):
    verts, polys = [], []
    for v, p in parts:
        base = len(verts)
        verts += v
        polys += [[base + i for i in poly] for poly in p]
    return verts, polys


# ---- the RV-M1 -----------------------------------------------------------------------------

SEG = 32  # facets around a round part

def rvm1():
    """name -> part, each in the frame its VISUAL record places it in."""
    m = {}
    # Base (frame 0; collision: cylinder r 90, z 0..100): a square foot plate with cut corners
    # and the round column of the waist bearing.
    m["base"] = merge(prism(chamfered_rect(62, 62, 20), 0, 14),
                      prism(circle(80, SEG), 14, 92),
                      prism(circle(72, SEG), 92, 99))
    # Waist (frame 1, 300 mm above the foot; collision: cylinder r 70, z -200..-10): the
    # turning drum.
    m["waist"] = merge(prism(circle(69, SEG), -199, -70),
                       prism(circle(64, SEG), -70, -62))
    # Shoulder housing (frame 1): the block on the drum that carries the shoulder motor and
    # the upper arm's bearing, under the shoulder axis.
    m["shoulder"] = merge(prism(chamfered_rect(46, 44, 10), -62, -24),
                          prism(chamfered_rect(38, 36, 8), -24, -11))
    # Upper arm (frame 2: x along the arm, z the shoulder axis; collision: x -30..260,
    # y +-35, z +-30): a beam in the arm plane, round about the shoulder axis, narrowing to the
    # elbow, with a raised cover on each side.
    outline = circle(30, 16, 0, 0, 90, 270) + [(236, -27), (252, -20), (259, -10), (259, 10), (252, 20), (236, 27)]
    cover = circle(22, 12, 0, 0, 90, 270) + [(200, -22), (200, 22)]
    m["upper_arm"] = merge(prism(outline, -25, 25), prism(cover, 25, 29), prism(cover, -29, -25))
    # Elbow (frame 3, on the forearm; collision: the forearm box x -25..125, y +-30, z +-28):
    # the hub about the elbow axis.
    m["elbow"] = merge(prism(circle(24, SEG), -27, 27), prism(circle(14, 16), 27, 28),
                       prism(circle(14, 16), -28, -27))
    # Forearm (frame 3): a flat beam from the elbow to the wrist housing, tapering.
    m["forearm"] = prism([(0, -24), (110, -20), (124, -17), (124, 17), (110, 20), (0, 24)], -22, 22)
    # Wrist (frame 4: z the pitch axis; collision: cylinder r 32, z -32..32): the pitch housing.
    m["wrist"] = merge(prism(circle(31, SEG), -26, 26), prism(circle(27, SEG), 26, 31),
                       prism(circle(27, SEG), -31, -26))
    # Flange (frame 5: z the roll axis; collision: cylinder r 25, z 32..72): the roll housing
    # and the tool plate at 72 mm.
    m["flange"] = merge(prism(circle(21, SEG), 33, 66), prism(circle(24.5, SEG), 66, 71.5))
    # HM-01 hand (tool frame T, z toward the wrist; collision: x +-40, y +-20, z 35..107): the
    # body, wide where the fingers slide and narrowing to its mounting plate.
    body = [(-39, 36), (39, 36), (39, 62), (26, 96), (-26, 96), (-39, 62)]
    body = transform(prism(body, -19, 19), lambda x, y, z: (x, -z, y))  # outline in x-z, depth in y
    m["hand"] = merge(body, prism(circle(19, SEG), 96, 106.5),
                      prism(rect(-38, -12, 38, 12), 35.2, 36.5))  # the finger guide
    # A finger (tool frame, its own x at the finger's centre; collision: x +-4, y +-10,
    # z 0..35): a plate with its outer edge cut back toward the tip. The right finger is the
    # left one turned half about z.
    f = [(-3.5, 0.5), (1.5, 0.5), (3.5, 8), (3.5, 34.5), (-3.5, 34.5)]
    m["finger"] = transform(prism(f, -9.5, 9.5), lambda x, y, z: (x, -z, y))
    return m


# ---- the scenes' parts ---------------------------------------------------------------------

def box_at(lx, ly, lz, x, y):
    hx, hy = lx / 2, ly / 2
    v, p = prism([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)], 0.0, lz)
    return [(a + x, b + y, float(c)) for a, b, c in v], p


def parts():
    """The meshes several scenes read: three 30 mm blocks in a row with 10 mm gaps (the
    RS-form scenes), and the thesis' sample bricks, 40 x 79 x 40 mm at an 80 mm pitch, three
    along Y at X = 350 and three along X at Y = 350 (its Appendix A)."""
    blocks = [box_at(30.0, 30.0, 30.0, -200.0 + i * 40.0, 250.0) for i in range(3)]
    bricks = [box_at(40.0, 79.0, 40.0, 350.0, i * 80.0) for i in range(3)]
    bricks += [box_at(79.0, 40.0, 40.0, i * 80.0, 350.0) for i in range(3)]
    return {"parts/blocks.byu": blocks, "parts/bricks.byu": bricks}


MATERIALS = """# The materials of what is drawn: name, colour (r g b, 0..1), roughness (0 glossy .. 1 matt).
MATERIALS
# name         r     g     b     roughness
rvm1_ivory     0.90  0.89  0.84  0.55
rvm1_grey      0.55  0.57  0.60  0.45
rvm1_dark      0.16  0.17  0.19  0.60
hand_metal     0.70  0.72  0.75  0.30
finger_black   0.10  0.10  0.11  0.70
"""


def files():
    """relative path -> text, every file this script writes."""
    out = {f"rvm1/{name}.byu": byu_text([part]) for name, part in rvm1().items()}
    out.update({path: byu_text(p) for path, p in parts().items()})
    out["materials.txt"] = MATERIALS
    return out


def differing(root):
    """The files under `root` that differ from what this script writes (or are missing)."""
    bad = []
    for rel, text in sorted(files().items()):
        try:
            with open(os.path.join(root, rel)) as f:
                same = f.read() == text
        except OSError:
            same = False
        if not same:
            bad.append(rel)
    return bad


def write(root):
    for rel, text in files().items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)


def self_test():
    """The check on a copy: clean, then with one vertex moved and one file gone."""
    import tempfile
    with tempfile.TemporaryDirectory() as root:
        write(root)
        assert differing(root) == [], differing(root)
        with open(os.path.join(root, "rvm1/hand.byu"), "a") as f:
            f.write("0\n")
        os.remove(os.path.join(root, "materials.txt"))
        assert differing(root) == ["materials.txt", "rvm1/hand.byu"], differing(root)
    return 0


def main(argv):
    args = argv[1:]
    if args == ["--self-test"]:
        return self_test()
    if args not in ([], ["--check"]):
        print("usage: generate.py [--check | --self-test]", file=sys.stderr)
        return 2
    if not args:
        write(HERE)
        return 0
    bad = differing(HERE)
    for rel in bad:
        print(f"assets/{rel}: differs from what assets/generate.py writes", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
