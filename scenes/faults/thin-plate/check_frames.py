"""Checks that no frame of the 30 frames-per-second animation (`olp path --csv`) shows a
finger inside the sheet: the collision lies between two frames, so only a continuous check
finds it. Usage: check_frames.py [OLP]; exit 1 when a frame overlaps."""

import csv
import io
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OLP = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "..", "build", "tools", "olp")


def run(*args):
    return subprocess.run([OLP, *args], capture_output=True, text=True, check=True).stdout


def box_corners(R, t, lo, hi):
    """World corners of the box [lo, hi] in a frame with rotation R (rows) and origin t."""
    out = []
    for x in (lo[0], hi[0]):
        for y in (lo[1], hi[1]):
            for z in (lo[2], hi[2]):
                out.append([sum(R[i][k] * (x, y, z)[k] for k in range(3)) + t[i] for i in range(3)])
    return out


def axes_of(R):
    return [[R[0][k], R[1][k], R[2][k]] for k in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def overlap(ca, aa, cb, ab):
    """Separating-axis test of two boxes given by their corners and axes."""
    axes = aa + ab + [cross(u, v) for u in aa for v in ab]
    for n in axes:
        if sum(c * c for c in n) < 1e-12:
            continue
        pa = [sum(p[i] * n[i] for i in range(3)) for p in ca]
        pb = [sum(p[i] * n[i] for i in range(3)) for p in cb]
        if max(pa) < min(pb) or max(pb) < min(pa):
            return False
    return True


olp_file = os.path.join(HERE, "thin-plate.olp")
frames = list(csv.DictReader(io.StringIO(run("path", olp_file, os.path.join(HERE, "thin-plate.pts"),
                                             "--csv", "-"))))
# The sheet from the cell: box 2 30 20 at (0, R, Z + 5), turned ANGLE about z.
geom = open(olp_file).read().split("OBJECT POSITIONS")[1].split("\n")[2].split()
sx, sy, sz, syaw = map(float, geom[1:5])
cy, sn = math.cos(math.radians(syaw)), math.sin(math.radians(syaw))
Rs = [[cy, -sn, 0], [sn, cy, 0], [0, 0, 1]]
sheet = box_corners(Rs, (sx, sy, sz), (-1, -15, 0), (1, 15, 20))
inside = 0
for f in frames:
    q = ",".join(f[f"j{i}"] for i in range(1, 6))
    X = json.loads(run("fk", "--robot", "rvm1", "--joints", q, "--json"))["tool_pose"]
    # {S} <- {B}: BS 0 0 0 90 0 0
    R = [[-X[1][k] for k in range(3)], [X[0][k] for k in range(3)], [X[2][k] for k in range(3)]]
    t = [-X[1][3], X[0][3], X[2][3]]
    g = float(f["grip"]) / 2
    for lo, hi in (((g, -10, 0), (g + 8, 10, 35)), ((-g - 8, -10, 0), (-g, 10, 35))):
        if overlap(box_corners(R, t, lo, hi), axes_of(R), sheet, axes_of(Rs)):
            print(f"frame t = {f['t']} s: a finger is inside the sheet")
            inside += 1
print(f"{len(frames)} frames, {inside} with a finger inside the sheet")
sys.exit(1 if inside else 0)
