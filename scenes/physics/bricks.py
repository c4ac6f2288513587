"""What the physics scenes share: bricks lying along X, grasped across their width."""

import math


def brick_roll(x, y):
    """Roll that closes the fingers across a brick lying along X (its 30 mm width), at (x, y):
    square_roll's choice among the four, less the two that would close along its length."""
    heading = math.degrees(math.atan2(y, x))
    r = 90.0 - heading
    while r > 90.0:
        r -= 180.0
    while r <= -90.0:
        r += 180.0
    return r


def place_brick(p, pick, place, obj, grasp_z, place_z, closed, opening=60.0, above=80.0):
    """scenegen.pick_and_place, with the fingers across the brick's width."""
    for (x, y), z, grip, flag in ((pick, grasp_z, closed, "hold"), (place, place_z, opening, "release")):
        roll = brick_roll(x, y)
        before = opening if flag == "hold" else closed
        p.move(x, y, z + above, -90.0, roll, before, speed=7)
        p.move(x, y, z, -90.0, roll, before, speed=3, accel=0)
        p.grip(grip, **{flag: obj})
        p.move(x, y, z + above, -90.0, roll, grip, speed=3, accel=0)


def brick_on_support(here, name, title, offset_x, lift, support_h=40.0):
    """The one-brick scene: a 60 x 30 x 20 mm brick carried from the table onto a 40 x 40 mm
    support block `support_h` mm tall, set down `offset_x` mm off the block's centre and let go
    `lift` mm above it; writes `name`.olp and `name`.pts into `here`."""
    import os
    import scenegen

    L, W, H = 60.0, 30.0, 20.0
    S = 40.0  # the support block: S x S x support_h
    PX, PY = 130.0, 280.0
    pick = (-250.0, 220.0)
    c = scenegen.Cell("physics: " + title)
    c.box("table", 700, 500, 20, 0.0, 250.0, -20.0)
    c.box("support", S, S, support_h, PX, PY, 0.0)
    brick = c.box("brick", L, W, H, *pick, 0.0, fixed=False)
    c.floor = "-20"
    c.write(os.path.join(here, name + ".olp"))

    p = scenegen.Program(n_objects=len(c.objects))
    p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
    place_brick(p, pick, (PX + offset_x, PY), brick, H / 2, support_h + lift + H / 2, W)
    p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
    p.write(os.path.join(here, name + ".pts"), title + " (RV-M1)")
