"""uHand: a five-finger robot hand with five servos, on a fixed wrist.

Like hobby servo hands, each finger has one servo that curls the whole finger through a
linkage: the PIP and DIP joints are coupled to the MCP servo (`Robot.couplings`). The
thumb's servo both opposes (swings across the palm) and flexes.

Frame: the hand points up (+z) with the palm facing +x, toward the `front` camera (the
human opponent), so rock, paper and scissors read at a glance.
"""

from __future__ import annotations

import numpy as np

from robots.builder import Builder, box, limb
from robots.description import Camera, Robot, Servo

BASE = (0.25, 0.25, 0.28, 1.0)
PALM = (0.15, 0.3, 0.75, 1.0)
FINGER = (1.0, 0.8, 0.15, 1.0)
THUMB = (1.0, 0.45, 0.1, 1.0)

# (servo name, y offset across the palm, splay angle about x, phalanx lengths): the
# fingers fan out a little, as a relaxed hand's do, so an extended index and middle
# read as the V of scissors even in a small frame
FINGERS = (
    ("index", 0.03, -0.2, (0.042, 0.028, 0.022)),
    ("middle", 0.01, 0.06, (0.046, 0.031, 0.024)),
    ("ring", -0.01, 0.1, (0.042, 0.028, 0.022)),
    ("little", -0.03, 0.2, (0.034, 0.023, 0.019)),
)
PIP_RATIO, DIP_RATIO = 1.1, 0.8


def build() -> Robot:
    b = Builder()
    b.link("palm", box((0.08, 0.1, 0.04), BASE, (0.0, 0.0, 0.02)),
           limb(0.07, 0.03, BASE, "+z", start=0.04),
           box((0.03, 0.085, 0.1), PALM, (0.0, 0.0, 0.16)))
    couplings: dict[str, tuple[str, float]] = {}
    flex = (0.0, -1.0, 0.0)  # positive curls the fingertips toward +x (the palm side)
    for name, y, splay, lengths in FINGERS:
        joints = b.finger("palm", name, (0.0, y, 0.21), lengths, 0.011, FINGER, flex,
                          ("mcp", "pip", "dip"), (1.6, 1.8, 1.3), rpy=(splay, 0.0, 0.0),
                          direction="+z")
        couplings[joints[1]] = (joints[0], PIP_RATIO)
        couplings[joints[2]] = (joints[0], DIP_RATIO)
    # thumb: base on the side of the palm, pointing out sideways and up
    thumb = b.finger("palm", "thumb", (0.0, 0.045, 0.13), (0.036, 0.028), 0.012, THUMB,
                     (1.0, 0.0, 0.0), ("cmc", "ip"), (1.5, 1.3), rpy=(-0.7, 0.0, 0.0),
                     direction="+z")
    couplings[thumb[1]] = (thumb[0], 0.8)
    robot = Robot(
        name="uhand",
        summary="five-finger robot hand, one servo per finger (coupled phalanges)",
        links=b.links,
        joints=b.joints,
        cameras={
            "front": Camera((0.0, 0.0, 0.2), 0.4, 200.0, -15.0),
            "hand": Camera((0.0, 0.0, 0.22), 0.32, 195.0, -10.0),
            "side": Camera((0.0, 0.0, 0.17), 0.55, 270.0, -5.0),
        },
        servo=Servo(kp=6.0, damping=0.08, armature=0.002),
        couplings=couplings,
    )
    names = robot.joint_names
    curl = {n: 1.45 for n in names if n.endswith("_mcp")}
    zero = np.zeros(len(names))
    robot.poses = {
        "open": zero,
        "neutral": robot.vector({n: 0.25 for n in names}, zero),
        "paper": robot.vector({"thumb_cmc": 0.35}, zero),
        "rock": robot.vector({**curl, "thumb_cmc": 1.3}, zero),
        "scissors": robot.vector({"ring_mcp": 1.45, "little_mcp": 1.45, "thumb_cmc": 1.3},
                                 zero),
    }
    return robot

