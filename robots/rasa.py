"""RASA: a child-sized humanoid upper body on a pedestal, with a fingered right hand.

32 commanded DoF (the paper's RASA has 29 in the upper body): waist yaw, 2-DoF head, two
7-DoF arms (shoulder pitch/roll/yaw, elbow, wrist yaw/pitch/roll) and a right hand with
four 3-joint fingers plus a thumb (opposition, MCP, IP). The left hand is a rigid mitten.

Frame: x forward (the robot faces +x), y to its left, z up. With every joint at zero the
arms hang down and the right palm faces the body (+y); finger flexion curls toward it.
Signs: positive shoulder pitch raises the arm forward, positive roll abducts (outward),
positive elbow flexes, positive finger joints bend toward the palm.
"""

from __future__ import annotations

import numpy as np

from robots.builder import Builder, box, limb, sphere
from robots.description import Camera, Robot, Servo

PEDESTAL = (0.25, 0.25, 0.55)
SHELL = (0.93, 0.93, 0.9, 1.0)  # white body shell
ARM = (0.2, 0.45, 0.85, 1.0)  # blue upper arms
FOREARM = (0.15, 0.3, 0.65, 1.0)
PALM = (0.1, 0.1, 0.25, 1.0)  # dark palm so fingers stand out against it
FINGER = (1.0, 0.8, 0.15, 1.0)  # bright yellow fingers
THUMB = (1.0, 0.45, 0.1, 1.0)  # orange thumb
DARK = (0.25, 0.25, 0.28, 1.0)

SHOULDER_Y, SHOULDER_Z = 0.165, 0.30
UPPER_ARM, FOREARM_LEN = 0.17, 0.15
# (name, x offset on the palm, phalanx lengths)
FINGERS = (
    ("index", 0.024, (0.030, 0.021, 0.017)),
    ("middle", 0.008, (0.033, 0.023, 0.018)),
    ("ring", -0.008, (0.030, 0.021, 0.017)),
    ("little", -0.024, (0.024, 0.017, 0.015)),
)
FLEX = (1.6, 1.8, 1.3)  # upper limits of MCP, PIP, DIP


def _arm(b: Builder, side: str) -> str:
    sign = -1.0 if side == "r" else 1.0
    abduct = (-1.0, 0.0, 0.0) if side == "r" else (1.0, 0.0, 0.0)
    b.dof("torso", f"{side}_upper_arm", (0.0, sign * SHOULDER_Y, SHOULDER_Z), [
        (f"{side}_shoulder_pitch", (0.0, -1.0, 0.0), -1.0, 3.0),
        (f"{side}_shoulder_roll", abduct, -0.3, 1.9),
        (f"{side}_shoulder_yaw", (0.0, 0.0, sign * -1.0), -1.6, 1.6),
    ], (sphere(0.04, ARM), limb(UPPER_ARM, 0.03, ARM)))
    b.dof(f"{side}_upper_arm", f"{side}_forearm", (0.0, 0.0, -UPPER_ARM), [
        (f"{side}_elbow", (0.0, -1.0, 0.0), 0.0, 2.4),
    ], (sphere(0.032, FOREARM), limb(FOREARM_LEN, 0.025, FOREARM)))
    flex = (1.0, 0.0, 0.0) if side == "r" else (-1.0, 0.0, 0.0)
    return b.dof(f"{side}_forearm", f"{side}_hand", (0.0, 0.0, -FOREARM_LEN), [
        (f"{side}_wrist_yaw", (0.0, 0.0, sign * -1.0), -1.6, 1.6),
        (f"{side}_wrist_pitch", flex, -1.0, 1.0),
        (f"{side}_wrist_roll", (0.0, -1.0, 0.0), -0.5, 0.5),
    ], (box((0.066, 0.022, 0.075), PALM, (0.0, 0.0, -0.045)),)
        + (() if side == "r" else (box((0.06, 0.02, 0.06), SHELL, (0.0, 0.0, -0.11)),)))


def _right_fingers(b: Builder) -> None:
    flex = (1.0, 0.0, 0.0)
    for name, x, lengths in FINGERS:
        b.finger("r_hand", f"r_{name}", (x, 0.0, -0.083), lengths, 0.0075, FINGER, flex,
                 ("mcp", "pip", "dip"), FLEX)
    # thumb base on the radial side of the palm, pointing out and down (45°); its
    # opposition axis is the palm's long axis, written in the tilted frame
    b.dof("r_hand", "r_thumb_base", (0.033, 0.006, -0.02), [
        ("r_thumb_opposition", (np.sqrt(0.5), 0.0, np.sqrt(0.5)), 0.0, 1.6),
    ], (sphere(0.011, THUMB),), rpy=(0.0, -np.pi / 4, 0.0))
    b.finger("r_thumb_base", "r_thumb", (0.0, 0.0, 0.0), (0.028, 0.022), 0.0085, THUMB,
             flex, ("mcp", "ip"), (1.2, 1.4))


def build() -> Robot:
    b = Builder()
    b.link("pedestal", box(PEDESTAL, DARK, (0.0, 0.0, PEDESTAL[2] / 2)))
    b.dof("pedestal", "torso", (0.0, 0.0, PEDESTAL[2]), [
        ("waist_yaw", (0.0, 0.0, 1.0), -1.2, 1.2),
    ], (box((0.15, 0.26, 0.30), SHELL, (0.0, 0.0, 0.17)),
        box((0.16, 0.30, 0.06), SHELL, (0.0, 0.0, 0.30))))
    b.dof("torso", "head", (0.0, 0.0, 0.36), [
        ("neck_yaw", (0.0, 0.0, 1.0), -1.4, 1.4),
        ("neck_pitch", (0.0, 1.0, 0.0), -0.5, 0.6),
    ], (sphere(0.1, SHELL, (0.0, 0.0, 0.1)),
        sphere(0.018, DARK, (0.088, 0.04, 0.12)), sphere(0.018, DARK, (0.088, -0.04, 0.12)),
        limb(0.05, 0.03, SHELL, "-z", start=-0.05)))
    _arm(b, "r")
    _arm(b, "l")
    _right_fingers(b)
    robot = Robot(
        name="rasa",
        summary="child-sized humanoid upper body on a pedestal, 5-finger right hand",
        links=b.links,
        joints=b.joints,
        cameras={
            "front": Camera((0.0, 0.0, 0.8), 1.55, 180.0, -8.0),
            "right_hand": Camera((0.13, -0.21, 0.95), 0.38, 185.0, -8.0),
            "side": Camera((0.0, 0.0, 0.8), 1.55, 270.0, -8.0),
        },
        servo=Servo(kp=400.0, damping=5.0, armature=0.02),
        servo_overrides={"r_thumb": Servo(4.0, 0.05, 0.001), "r_index": Servo(4.0, 0.05, 0.001),
                         "r_middle": Servo(4.0, 0.05, 0.001), "r_ring": Servo(4.0, 0.05, 0.001),
                         "r_little": Servo(4.0, 0.05, 0.001),
                         "r_wrist": Servo(20.0, 0.3, 0.005), "l_wrist": Servo(20.0, 0.3, 0.005)},
    )
    robot.poses = _poses(robot)
    return robot


def _poses(robot: Robot) -> dict[str, np.ndarray]:
    zero = np.zeros(len(robot.joint_names))
    fingers = [n for n in robot.joint_names if n.startswith(("r_index", "r_middle", "r_ring",
                                                             "r_little"))]
    neutral = robot.vector({"r_elbow": 0.3, "l_elbow": 0.3, "r_shoulder_roll": 0.1,
                            "l_shoulder_roll": 0.1}, zero)
    # right hand raised in front of the chest, palm facing forward: the signing space
    present = robot.vector({"r_shoulder_pitch": 0.8, "r_shoulder_roll": 0.25,
                            "r_elbow": 2.3, "r_wrist_yaw": 1.57}, neutral)
    fist = robot.vector({**{n: robot.upper[robot.joint_names.index(n)] * 0.9 for n in fingers},
                         "r_thumb_opposition": 1.2, "r_thumb_mcp": 0.8, "r_thumb_ip": 0.8},
                        present)
    point = robot.vector({n: 0.0 if n.startswith("r_index") else
                          robot.upper[robot.joint_names.index(n)] * 0.9 for n in fingers},
                         fist)
    wave = robot.vector({"r_shoulder_pitch": 0.3, "r_shoulder_roll": 1.3, "r_elbow": 1.6,
                         "r_wrist_yaw": 1.2}, neutral)
    return {"neutral": neutral, "present_hand": present, "fist": fist, "point": point,
            "wave": wave}
