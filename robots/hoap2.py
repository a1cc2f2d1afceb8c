"""HOAP-2: Fujitsu's 50 cm humanoid with the 25 joints the isl-act paper names.

Two 5-DoF arms (shoulder pitch, roll, yaw, elbow, gripper), two 6-DoF legs (hip yaw,
roll, pitch, knee, ankle pitch, roll), a 2-DoF head and one body joint. Joint names follow
the HOAP-2 controller's CSV columns (`RARM_JOINT1` …). The pelvis is fixed in space so the
robot can gesture without falling; walking becomes stepping in place.

Frame: x forward, y left, z up; all zeros is standing straight with arms down. Positive
pitch joints rotate forward (arm raises forward, knee and hip flex forward-up), positive
roll joints move the limb outward, positive gripper closes.

Motion files store pulses: `pulses = sign × PULSES_PER_DEGREE × degrees` (the paper's
position-command formula); `PULSE_SIGN` gives each joint's motor direction, mirrored
between left and right as on the real robot.
"""

from __future__ import annotations

import numpy as np

from robots.builder import Builder, box, limb, sphere
from robots.description import Camera, Robot, Servo

BODY = (0.82, 0.84, 0.9, 1.0)
BLUE = (0.15, 0.35, 0.8, 1.0)
DARK = (0.2, 0.2, 0.24, 1.0)
RED = (0.85, 0.2, 0.15, 1.0)

PELVIS_Z = 0.29
PULSES_PER_DEGREE = 209.0


def _arm(b: Builder, side: str) -> None:
    s = "R" if side == "r" else "L"
    y = -0.085 if side == "r" else 0.085
    out = (-1.0, 0.0, 0.0) if side == "r" else (1.0, 0.0, 0.0)
    b.dof("chest", f"{side}_upper_arm", (0.0, y, 0.16), [
        (f"{s}ARM_JOINT1", (0.0, -1.0, 0.0), -1.6, 3.1),
        (f"{s}ARM_JOINT2", out, -0.3, 1.7),
        (f"{s}ARM_JOINT3", (0.0, 0.0, 1.0), -1.6, 1.6),
    ], (sphere(0.026, BLUE), limb(0.095, 0.02, BLUE)))
    b.dof(f"{side}_upper_arm", f"{side}_forearm", (0.0, 0.0, -0.095), [
        (f"{s}ARM_JOINT4", (0.0, -1.0, 0.0), 0.0, 2.3),
    ], (sphere(0.022, BODY), limb(0.085, 0.018, BODY),
        box((0.03, 0.014, 0.035), DARK, (0.0, 0.0, -0.1))))
    b.dof(f"{side}_forearm", f"{side}_gripper", (0.012, 0.0, -0.1), [
        (f"{s}ARM_JOINT5", (0.0, -1.0, 0.0), 0.0, 1.0),
    ], (box((0.01, 0.012, 0.035), RED, (0.0, 0.0, -0.018)),))


def _leg(b: Builder, side: str) -> None:
    s = "R" if side == "r" else "L"
    y = -0.045 if side == "r" else 0.045
    out = (-1.0, 0.0, 0.0) if side == "r" else (1.0, 0.0, 0.0)
    b.dof("pelvis", f"{side}_thigh", (0.0, y, -0.02), [
        (f"{s}LEG_JOINT1", (0.0, 0.0, 1.0), -0.8, 0.8),
        (f"{s}LEG_JOINT2", out, -0.4, 0.8),
        (f"{s}LEG_JOINT3", (0.0, -1.0, 0.0), -0.8, 1.9),
    ], (sphere(0.025, BODY), limb(0.12, 0.022, BODY)))
    b.dof(f"{side}_thigh", f"{side}_shin", (0.0, 0.0, -0.12), [
        (f"{s}LEG_JOINT4", (0.0, 1.0, 0.0), 0.0, 2.2),
    ], (sphere(0.023, BLUE), limb(0.12, 0.02, BLUE)))
    b.dof(f"{side}_shin", f"{side}_foot", (0.0, 0.0, -0.12), [
        (f"{s}LEG_JOINT5", (0.0, -1.0, 0.0), -1.0, 1.0),
        (f"{s}LEG_JOINT6", out, -0.5, 0.5),
    ], (box((0.1, 0.055, 0.018), DARK, (0.012, 0.0, -0.02)),))


def build() -> Robot:
    b = Builder()
    b.link("pelvis", box((0.07, 0.12, 0.05), DARK))
    b.dof("pelvis", "chest", (0.0, 0.0, 0.03), [
        ("BODY_JOINT", (0.0, 1.0, 0.0), -0.5, 1.2),
    ], (box((0.085, 0.15, 0.17), BODY, (0.0, 0.0, 0.09)),
        box((0.02, 0.09, 0.08), BLUE, (0.045, 0.0, 0.1))))
    b.dof("chest", "head", (0.0, 0.0, 0.19), [
        ("HEAD_JOINT0", (0.0, 0.0, 1.0), -1.5, 1.5),
        ("HEAD_JOINT1", (0.0, 1.0, 0.0), -0.5, 0.8),
    ], (box((0.08, 0.09, 0.075), BODY, (0.0, 0.0, 0.045)),
        box((0.012, 0.07, 0.022), DARK, (0.041, 0.0, 0.05))))
    _arm(b, "r")
    _arm(b, "l")
    _leg(b, "r")
    _leg(b, "l")
    robot = Robot(
        name="hoap2",
        summary="HOAP-2 small humanoid, 25 joints, pelvis fixed",
        links=b.links,
        joints=b.joints,
        cameras={
            "front": Camera((0.0, 0.0, 0.22), 1.0, 180.0, -8.0),
            "side": Camera((0.0, 0.0, 0.22), 1.0, 270.0, -8.0),
            "three_quarter": Camera((0.0, 0.0, 0.22), 1.0, 215.0, -15.0),
        },
        servo=Servo(kp=150.0, damping=2.0, armature=0.01),
        servo_overrides={"RARM_JOINT5": Servo(2.0, 0.05, 0.001),
                         "LARM_JOINT5": Servo(2.0, 0.05, 0.001)},
    )
    zero = np.zeros(len(robot.joint_names))
    neutral = robot.vector({"RARM_JOINT2": 0.15, "LARM_JOINT2": 0.15, "RARM_JOINT4": 0.2,
                            "LARM_JOINT4": 0.2}, zero)
    robot.poses = {
        "neutral": neutral,
        "zero": zero,
        "arms_forward": robot.vector({"RARM_JOINT1": 1.57, "LARM_JOINT1": 1.57}, neutral),
        "arms_up": robot.vector({"RARM_JOINT1": 3.0, "LARM_JOINT1": 3.0}, neutral),
        "crouch": robot.vector({"RLEG_JOINT3": 0.6, "LLEG_JOINT3": 0.6, "RLEG_JOINT4": 1.2,
                                "LLEG_JOINT4": 1.2, "RLEG_JOINT5": 0.6, "LLEG_JOINT5": 0.6},
                               neutral),
    }
    return robot


def pulse_signs(robot: Robot) -> dict[str, float]:
    """Motor direction per joint: left-side joints turn the other way from the right."""
    return {name: -1.0 if name.startswith(("L", "HEAD_JOINT1")) else 1.0
            for name in robot.joint_names}
