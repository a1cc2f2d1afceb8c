"""Rendered frames show the robot where the camera points, on both engines."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import engines
from engines import Scene
from robots import get_robot, names

BACKGROUND = (0.0, 0.0, 0.0)


def render(engine_name, robot_name, pose, camera="front", w=160, h=120):
    robot = get_robot(robot_name)
    with engines.make_engine(engine_name) as engine:
        engine.load(robot)
        engine.reset(robot.pose(pose))
        return engine.render(robot.camera(camera), w, h, Scene(background=BACKGROUND))


def foreground(rgb):
    return np.any(rgb != 0, axis=2)


@pytest.mark.parametrize("engine_name", engines.names())
@pytest.mark.parametrize("robot_name", names())
def test_front_frame_shows_robot_in_the_centre(engine_name, robot_name):
    rgb = render(engine_name, robot_name, "neutral")
    fg = foreground(rgb)
    assert 0.03 < fg.mean() < 0.7, "robot neither missing nor filling the frame"
    h, w = fg.shape
    assert fg[h // 4: 3 * h // 4, w // 3: 2 * w // 3].mean() > 0.15, "robot off centre"
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 20, "shaded, not flat"


@pytest.mark.parametrize("engine_name", engines.names())
def test_rasa_hand_camera_sees_the_hand_up_close(engine_name):
    rgb = render(engine_name, "rasa", "present_hand", "right_hand")
    yellow = (rgb[..., 0] > 150) & (rgb[..., 1] > 110) & (rgb[..., 2] < 90)
    assert yellow.mean() > 0.01, "fingers (yellow) visible and more than a few pixels"


@pytest.mark.parametrize("engine_name", engines.names())
def test_uhand_gestures_look_different(engine_name):
    frames = {p: render(engine_name, "uhand", p).astype(float) for p in
              ("rock", "paper", "scissors")}
    for a, b in itertools.combinations(frames, 2):
        changed = np.any(np.abs(frames[a] - frames[b]) > 40, axis=2).mean()
        assert changed > 0.02, f"{a} and {b} frames barely differ ({changed:.3f})"


def test_engines_make_recognisably_the_same_picture():
    a, b = (foreground(render(e, "rasa", "present_hand")) for e in engines.names())
    iou = (a & b).sum() / (a | b).sum()
    assert iou > 0.75


def test_scene_lighting_changes_brightness():
    robot = get_robot("hoap2")
    with engines.make_engine("mujoco") as engine:
        engine.load(robot)
        cam = robot.camera("front")
        dim = engine.render(cam, 80, 60, Scene(BACKGROUND, light_intensity=0.2, ambient=0.1))
        bright = engine.render(cam, 80, 60, Scene(BACKGROUND, light_intensity=1.0, ambient=0.5))
    mask = foreground(dim)
    assert bright[mask].mean() > dim[mask].mean() + 20
