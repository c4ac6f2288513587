"""What the RS-form scenes share: three 30 mm blocks in a row with 10 mm gaps, the parts of one
BYU file (assets/parts/blocks.byu, which assets/generate.py writes) that a bare PATH in OBJECT
GEOMETRY makes into free objects, on a table."""

import os
import sys

SCENES = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, SCENES)
sys.path.insert(0, os.path.join(SCENES, "physics"))
import bricks  # noqa: E402
import scenegen  # noqa: E402

SIZE, GAP = 30.0, 10.0
ROW = [(-200.0 + i * (SIZE + GAP), 250.0) for i in range(3)]
ABOVE = 80.0
OPEN, CLOSED = 60.0, SIZE


# The project's shared part meshes, from a scene's folder (scenes/meshes/NAME/).
ASSETS = "../../../assets/parts"


def write_cell(here, name, title):
    """Writes `name`.olp into `here`, its blocks from the assets; returns the cell."""
    c = scenegen.Cell(title)
    c.box("table", 600, 500, 20, 0.0, 200.0, -20.0)
    c.parts(f"{ASSETS}/blocks.byu", ["block_a", "block_b", "block_c"])
    c.floor = "-20"
    c.write(os.path.join(here, name + ".olp"))
    return c


# The thesis' sample (its Appendix A, blocks.olp): six bricks 40 x 79 x 40 mm at an 80 mm
# pitch, three in a row along Y at X = 350 and three along X at Y = 350, the six as the parts
# of one BYU file (assets/parts/bricks.byu), on the floor; CHECKS tolerance 1 mm, and grasp_tolerance 1.5 mm, so that
# a brick's neighbours 1 mm away count as touching it when it is grasped or let go. Its program stacks the second row onto the first in
# a 3-2-1 stack, with joint values rounded to 0.1 deg as a teach pendant leaves them.
BRICK_W, BRICK_L, BRICK_H = 40.0, 79.0, 40.0
PITCH = 80.0
SAMPLE_ROW_Y = [(350.0, i * PITCH) for i in range(3)]  # bricks 1-3, long along Y
SAMPLE_ROW_X = [(i * PITCH, 350.0) for i in range(3)]  # bricks 4-6, long along X
SAMPLE_OPEN = 60.0
# Where bricks 4, 5, 6 go: bridging 1 and 2, 2 and 3, then on top of both.
SAMPLE_STACK = [((350.0, PITCH / 2), BRICK_H), ((350.0, 1.5 * PITCH), BRICK_H),
                ((350.0, PITCH), 2 * BRICK_H)]


def write_sample_cell(here, name, title):
    """Writes `name`.olp into `here`, its bricks from the assets; returns the cell."""
    c = scenegen.Cell(title)
    c.parts(f"{ASSETS}/bricks.byu", [f"object{i + 1}" for i in range(6)])
    c.floor = "0"
    c.checks = ["clearance 5", "tolerance 1", "grasp_tolerance 1.5"]
    c.write(os.path.join(here, name + ".olp"))
    return c


def _rounded(q):
    return [round(v, 1) for v in q]


def _controller(q):
    """The controller's X Y Z P R of joint values q, by `olp fk`."""
    import json
    import subprocess
    out = subprocess.run([scenegen.olp_binary(), "fk", "--robot", "rvm1", "--json",
                          "--joints", ",".join(f"{v:g}" for v in q)], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(out.stderr)
    c = json.loads(out.stdout)["controller"]
    return c["x"], c["y"], c["z"], c["pitch"], c["roll"]


def _roll_across(x, y, along_x):
    """Roll that closes the fingers across a brick lying along X (or along Y) at (x, y)."""
    r = bricks.brick_roll(x, y) + (0.0 if along_x else 90.0)
    while r > 90.0:
        r -= 180.0
    while r <= -90.0:
        r += 180.0
    return r


def sample_program(depths):
    """The stacking program, every joint value rounded to 0.1 deg. `depths` (mm), one per
    placement: how far each placed brick is set into its supports; each place point is the
    rounded solution, among targets lowered in 0.01 mm steps, whose tool height (by forward
    kinematics of the rounded joints, against that of its rounded grasp) sets the brick
    nearest that depth. Returns the program and the depths it reached."""
    p = scenegen.Program(n_objects=6)
    q_home = _rounded(scenegen.solve(250.0, 200.0, 200.0, -90.0, 0.0))
    p.joints(q_home, SAMPLE_OPEN)
    reached = []
    for k, (pick, (place, top), want) in enumerate(zip(SAMPLE_ROW_X, SAMPLE_STACK, depths)):
        obj = 4 + k
        gz = BRICK_H / 2
        roll = _roll_across(*pick, True)
        q = None
        for z, grip, flag in ((gz + ABOVE, SAMPLE_OPEN, None), (gz, SAMPLE_OPEN, None)):
            q = _rounded(scenegen.solve(*pick, z, -90.0, roll, q or p.q))
            p.joints(q, grip, speed=7 if z > gz else 3, accel=1 if z > gz else 0)
        z_grasp = _controller(q)[2]
        p.grip(BRICK_W, hold=obj)
        p.joints(_rounded(scenegen.solve(*pick, gz + ABOVE, -90.0, roll, q)), BRICK_W, speed=3, accel=0)
        roll = _roll_across(*place, False)
        q = _rounded(scenegen.solve(*place, top + gz + ABOVE, -90.0, roll, p.q))
        p.joints(q, BRICK_W, speed=7)
        # The brick's bottom ends where the tool is, less the tool's height at the grasp.
        best = None
        for i in range(0, 300):
            qi = _rounded(scenegen.solve(*place, top + gz - i * 0.01, -90.0, roll, q))
            depth = top - (_controller(qi)[2] - z_grasp)
            if best is None or abs(depth - want) < abs(best[1] - want):
                best = (qi, depth)
            if abs(depth - want) < 0.02:
                break
        p.joints(best[0], BRICK_W, speed=3, accel=0)
        reached.append(best[1])
        p.grip(SAMPLE_OPEN, release=obj)
        p.joints(q, SAMPLE_OPEN, speed=3, accel=0)
    p.joints(q_home, SAMPLE_OPEN, speed=7)
    return p, reached
