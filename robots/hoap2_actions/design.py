"""How the eight HOAP-2 actions of the isl-act paper were designed, joint by joint.

Each action is a list of keyframes `(time s, {joint: degrees})`; a joint not named keeps
the previous keyframe's value (the first keyframe starts from the `neutral` pose). Signs
follow `robots.hoap2`: positive ARM_JOINT1 raises the arm forward, ARM_JOINT2 moves it
out to the side, ARM_JOINT3 turns the upper arm (the bent forearm swings toward the body
for the right arm, away from it for the left), ARM_JOINT4 bends the elbow, ARM_JOINT5
closes the gripper; LEG_JOINT3 lifts the thigh forward, LEG_JOINT4 bends the knee,
LEG_JOINT5 pitches the foot; BODY_JOINT bows forward; HEAD_JOINT1 nods down.

The shipped motion files (`<action>.csv`, in pulses) are written from these keyframes,
sampled at `RATE` Hz: `python -m robots.hoap2_actions.design` rewrites them, and a test
checks the shipped files still match, so the design and the files cannot drift apart.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robots import get_robot, motion_csv
from robots.description import Robot
from robots.trajectory import Trajectory

RATE = 50.0  # rows per second in the motion files
REST = None  # a joint set to REST returns to its value in the `neutral` pose
Keyframes = list[tuple[float, dict[str, float | None]]]


def _repeat(times: list[float], poses: list[dict[str, float | None]]) -> Keyframes:
    return list(zip(times, poses, strict=True))


def _wave(start: float, period: float, count: int, a: dict[str, float | None],
          b: dict[str, float | None]) -> Keyframes:
    """`count` swings between poses a and b, each half `period` long, from time `start`."""
    return [(start + i * period / 2, a if i % 2 == 0 else b) for i in range(2 * count + 1)]


# upper arm out to the side, turned so the elbow bends the forearm up in the frontal plane
_RIGHT_HAND_UP = {"RARM_JOINT1": 0.0, "RARM_JOINT2": 80.0, "RARM_JOINT3": -90.0,
                  "RARM_JOINT4": 90.0}
_STEP_R = {"RLEG_JOINT3": 40.0, "RLEG_JOINT4": 70.0, "RLEG_JOINT5": 30.0,
           "LLEG_JOINT3": 0.0, "LLEG_JOINT4": 0.0, "LLEG_JOINT5": 0.0,
           "RARM_JOINT1": -20.0, "LARM_JOINT1": 25.0}
_STEP_L = {"LLEG_JOINT3": 40.0, "LLEG_JOINT4": 70.0, "LLEG_JOINT5": 30.0,
           "RLEG_JOINT3": 0.0, "RLEG_JOINT4": 0.0, "RLEG_JOINT5": 0.0,
           "RARM_JOINT1": 25.0, "LARM_JOINT1": -20.0}
_STAND = {"RLEG_JOINT3": 0.0, "RLEG_JOINT4": 0.0, "RLEG_JOINT5": 0.0,
          "LLEG_JOINT3": 0.0, "LLEG_JOINT4": 0.0, "LLEG_JOINT5": 0.0,
          "RARM_JOINT1": 0.0, "LARM_JOINT1": 0.0}
_GUARD = {"RARM_JOINT1": 40.0, "RARM_JOINT2": 10.0, "RARM_JOINT4": 110.0,
          "LARM_JOINT1": 40.0, "LARM_JOINT2": 10.0, "LARM_JOINT4": 110.0}
_PUNCH_R = {"RARM_JOINT1": 90.0, "RARM_JOINT4": 0.0, "LARM_JOINT1": 20.0, "LARM_JOINT4": 120.0}
_PUNCH_L = {"LARM_JOINT1": 90.0, "LARM_JOINT4": 0.0, "RARM_JOINT1": 20.0, "RARM_JOINT4": 120.0}

ACTIONS: dict[str, Keyframes] = {
    # raise the right hand beside the head, forearm up, and wave it side to side
    "bye_bye": [(0.0, {}), (0.8, _RIGHT_HAND_UP),
                *_wave(1.2, 0.6, 3, {**_RIGHT_HAND_UP, "RARM_JOINT4": 55.0},
                       {**_RIGHT_HAND_UP, "RARM_JOINT4": 120.0}),
                (3.4, _RIGHT_HAND_UP), (4.2, {"RARM_JOINT1": 0.0, "RARM_JOINT2": REST,
                                              "RARM_JOINT3": 0.0, "RARM_JOINT4": REST})],
    # stepping in place (the pelvis is fixed): thigh up, knee bent, foot kept level,
    # the opposite arm swinging forward
    "walking": [(0.0, _STAND), *_repeat(
        [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0],
        [_STEP_R, _STAND, _STEP_L, _STAND, _STEP_R, _STAND, _STEP_L, _STAND])],
    # the right hand rises high, palm open, as a pupil asks to speak; head bows a little
    "may_i_please": [(0.0, {}),
                     (1.0, {"RARM_JOINT1": 160.0, "RARM_JOINT2": 15.0, "RARM_JOINT4": 15.0,
                            "HEAD_JOINT1": 15.0}),
                     (2.6, {"RARM_JOINT1": 165.0, "RARM_JOINT2": 15.0, "RARM_JOINT4": 10.0,
                            "HEAD_JOINT1": 15.0}),
                     (3.6, {"RARM_JOINT1": 0.0, "RARM_JOINT2": REST, "RARM_JOINT4": REST,
                            "HEAD_JOINT1": 0.0})],
    # namaste: palms together before the chest, then a bow of the body and head
    "greeting": [(0.0, {}),
                 (1.0, {"RARM_JOINT1": 50.0, "RARM_JOINT2": -10.0, "RARM_JOINT3": 30.0,
                        "RARM_JOINT4": 100.0, "LARM_JOINT1": 50.0, "LARM_JOINT2": -10.0,
                        "LARM_JOINT3": -30.0, "LARM_JOINT4": 100.0}),
                 (1.8, {"BODY_JOINT": 30.0, "HEAD_JOINT1": 25.0}),
                 (2.8, {"BODY_JOINT": 30.0, "HEAD_JOINT1": 25.0}),
                 (3.6, {"BODY_JOINT": 0.0, "HEAD_JOINT1": 0.0}),
                 (4.4, {"RARM_JOINT1": 0.0, "RARM_JOINT2": REST, "RARM_JOINT3": 0.0,
                        "RARM_JOINT4": REST, "LARM_JOINT1": 0.0, "LARM_JOINT2": REST,
                        "LARM_JOINT3": 0.0, "LARM_JOINT4": REST})],
    # grip a cup, bring it to the mouth, tip the head back to drink, put it down
    "drinking": [(0.0, {}),
                 (0.8, {"RARM_JOINT1": 40.0, "RARM_JOINT4": 60.0, "RARM_JOINT5": 50.0}),
                 (1.8, {"RARM_JOINT1": 55.0, "RARM_JOINT2": 5.0, "RARM_JOINT3": 40.0,
                        "RARM_JOINT4": 130.0}),
                 (2.6, {"RARM_JOINT1": 75.0, "HEAD_JOINT1": -25.0}),
                 (3.4, {"RARM_JOINT1": 55.0, "HEAD_JOINT1": 0.0}),
                 (4.4, {"RARM_JOINT1": 0.0, "RARM_JOINT2": REST, "RARM_JOINT3": 0.0,
                        "RARM_JOINT4": REST, "RARM_JOINT5": 0.0})],
    # a traffic officer: left arm held straight out (stop), right arm beckoning forward
    "traffic": [(0.0, {}),
                (0.8, {"LARM_JOINT2": 90.0, "LARM_JOINT4": 0.0, "RARM_JOINT1": 90.0,
                       "RARM_JOINT4": 0.0, "HEAD_JOINT0": -20.0}),
                *_wave(1.2, 0.7, 3, {"RARM_JOINT4": 0.0},
                       {"RARM_JOINT4": 110.0, "RARM_JOINT3": 30.0}),
                (4.0, {"RARM_JOINT3": 0.0, "RARM_JOINT4": 0.0}),
                (4.8, {"LARM_JOINT2": REST, "LARM_JOINT4": REST, "RARM_JOINT1": 0.0,
                       "RARM_JOINT4": REST, "HEAD_JOINT0": 0.0})],
    # right hand (holding a phone) to the ear, head turned to it, kept there to talk
    "making_phone_call": [(0.0, {}),
                          (1.0, {"RARM_JOINT1": 20.0, "RARM_JOINT2": 55.0, "RARM_JOINT3": -60.0,
                                 "RARM_JOINT4": 130.0, "RARM_JOINT5": 55.0,
                                 "HEAD_JOINT0": -15.0, "HEAD_JOINT1": 10.0}),
                          (3.0, {"HEAD_JOINT0": -10.0}),
                          (4.0, {"RARM_JOINT1": 0.0, "RARM_JOINT2": REST, "RARM_JOINT3": 0.0,
                                 "RARM_JOINT4": REST, "RARM_JOINT5": 0.0,
                                 "HEAD_JOINT0": 0.0, "HEAD_JOINT1": 0.0})],
    # fists up in guard, right punch, left punch, then a front kick with the right leg
    "martial_art": [(0.0, {}), (0.7, {**_GUARD, "RARM_JOINT5": 55.0, "LARM_JOINT5": 55.0}),
                    (1.1, _PUNCH_R), (1.5, _GUARD), (1.9, _PUNCH_L), (2.3, _GUARD),
                    (2.9, {"RLEG_JOINT3": 70.0, "RLEG_JOINT4": 90.0, "RLEG_JOINT5": 0.0}),
                    (3.3, {"RLEG_JOINT3": 80.0, "RLEG_JOINT4": 5.0}),
                    (3.8, {"RLEG_JOINT3": 60.0, "RLEG_JOINT4": 90.0}),
                    (4.4, {"RLEG_JOINT3": 0.0, "RLEG_JOINT4": 0.0}),
                    (5.0, {"RARM_JOINT1": 0.0, "RARM_JOINT2": REST, "RARM_JOINT4": REST,
                           "RARM_JOINT5": 0.0, "LARM_JOINT1": 0.0, "LARM_JOINT2": REST,
                           "LARM_JOINT4": REST, "LARM_JOINT5": 0.0})],
}


def keyframe_trajectory(robot: Robot, keyframes: Keyframes) -> Trajectory:
    """Keyframes in degrees (each holding unnamed joints) → a trajectory sampled at RATE."""
    neutral = robot.pose("neutral")
    index = {name: i for i, name in enumerate(robot.joint_names)}
    q = neutral
    frames = []
    for t, values in keyframes:
        q = robot.vector({k: neutral[index[k]] if v is REST else float(np.radians(v))
                          for k, v in values.items()}, q)
        outside = np.flatnonzero((q < robot.lower) | (q > robot.upper))
        if outside.size:
            name = robot.joint_names[outside[0]]
            raise ValueError(f"keyframe at {t} s: {name} = {np.degrees(q[outside[0]]):.1f}° "
                             "is outside its limits")
        frames.append((t, q.copy()))
    return Trajectory.from_keyframes(robot, frames).resampled(RATE)


def build_all(folder: Path) -> list[Path]:
    """Write every action's motion file into `folder`."""
    robot = get_robot("hoap2")
    return [motion_csv.write(robot, keyframe_trajectory(robot, keys), folder / f"{name}.csv")
            for name, keys in ACTIONS.items()]


if __name__ == "__main__":
    for path in build_all(Path(__file__).parent):
        print(path)
