"""The MuJoCo layer's fast command path: it must do exactly what the full check does.

`MujocoEngine.set_targets` skips `EngineBase._checked_targets` when every target is
finite and the shape is right (the per-step case); everything else must still go through
the full check, and the fast path must write the same `ctrl` the full check would.
"""

from __future__ import annotations

import numpy as np
import pytest

import engines
from engines.base import EngineBase
from engines.mujoco_engine import MujocoEngine, _as_slice
from robots import get_robot, names


@pytest.fixture(params=names())
def engine(request):
    with engines.make_engine("mujoco") as engine:
        engine.load(get_robot(request.param))
        yield engine


def full_check(engine: MujocoEngine, q) -> np.ndarray:
    """What the base class's check would write (a copy: it may return a reused buffer)."""
    return np.array(EngineBase._checked_targets(engine, q), dtype=float)


def test_finite_targets_take_the_fast_path_and_write_what_the_full_check_writes(
        engine, monkeypatch):
    robot = engine.robot
    rng = np.random.default_rng(0)
    span = robot.upper - robot.lower
    targets = [robot.lower + rng.uniform(-0.2, 1.2, size=span.shape) * span
               for _ in range(5)]  # some beyond the limits: MuJoCo's ctrlrange clamps
    expected = [full_check(engine, q) for q in targets]

    def refuse(q):
        raise AssertionError("a finite, well-shaped command went through the full check")

    monkeypatch.setattr(engine, "_checked_targets", refuse)
    for q, want in zip(targets, expected, strict=True):
        engine.set_targets(q)
        assert np.array_equal(engine.data.ctrl, want)  # couplings too: bit for bit
    engine.set_targets(list(targets[0]))  # a list is a command too
    assert np.array_equal(engine.data.ctrl, expected[0])


@pytest.mark.filterwarnings("ignore:overflow encountered")  # 1e200² (the base check too)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 1e200])
def test_non_finite_or_overflowing_targets_go_through_the_full_check(engine, bad):
    robot = engine.robot
    engine.set_targets(robot.pose("neutral"))
    before = engine.data.ctrl.copy()
    q = robot.pose("neutral").astype(float)
    q[len(q) // 2] = bad
    if np.isnan(bad):
        with pytest.raises(ValueError, match="NaN"):
            engine.set_targets(q)
        assert np.array_equal(engine.data.ctrl, before)  # nothing half-written
        return
    engine.set_targets(q)  # ±inf and huge values: clamped onto the limits
    assert np.array_equal(engine.data.ctrl, full_check(engine, q))
    assert np.all(np.isfinite(engine.data.ctrl))


def test_wrong_shapes_and_unloaded_engines_still_raise(engine):
    with pytest.raises(ValueError, match="expected"):
        engine.set_targets(np.zeros(len(engine.joint_names) + 1))
    q = engine.robot.pose("neutral")
    engine.close()
    with pytest.raises(RuntimeError, match="load a robot first"):
        engine.set_targets(q)
    with pytest.raises(RuntimeError, match="load a robot first"):
        MujocoEngine().set_targets(q)


def test_joint_positions_are_fresh_arrays_of_the_commanded_joints(engine):
    engine.set_targets(engine.robot.lower + 0.3 * (engine.robot.upper - engine.robot.lower))
    first = engine.joint_positions()
    kept = first.copy()
    engine.step(20)
    second = engine.joint_positions()
    assert np.array_equal(first, kept)  # the caller's array is not a view into MjData
    assert np.array_equal(second, engine.data.qpos[engine._commanded_qadr])
    assert not np.array_equal(first, second)


@pytest.mark.parametrize(("index", "expected"), [
    ([0, 3, 6, 9, 12], slice(0, 13, 3)), ([4], slice(4, 5, 1)), ([2, 3, 4], slice(2, 5, 1)),
    ([0, 1, 5], None), ([3, 2, 1], None), ([1, 1], None), ([], None)])
def test_evenly_spaced_addresses_become_slices(index, expected):
    assert _as_slice(np.array(index, dtype=int)) == expected
