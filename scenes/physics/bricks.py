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
