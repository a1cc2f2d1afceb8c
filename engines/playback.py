"""Run a trajectory on an engine and collect what happened: joint positions and frames."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engines.base import Engine, Scene
from robots.description import Camera
from robots.trajectory import Trajectory


@dataclass
class Playback:
    """Measured joint positions at `times`, the commanded ones, and frames (if asked)."""

    times: np.ndarray
    positions: np.ndarray
    targets: np.ndarray
    frames: list[np.ndarray] = field(default_factory=list)
    frame_times: list[float] = field(default_factory=list)

    @property
    def tracking_error(self) -> np.ndarray:
        """Absolute error per sample and joint (radians)."""
        return np.abs(self.positions - self.targets)


def play(
    engine: Engine,
    trajectory: Trajectory,
    rate: float = 60.0,
    camera: Camera | None = None,
    fps: float = 10.0,
    width: int = 160,
    height: int = 120,
    scene: Scene | None = None,
    settle: float = 0.0,
) -> Playback:
    """Track `trajectory` (already on the engine's robot's joints) from its first pose.

    Targets are updated every physics step; joint positions are sampled at `rate` Hz and,
    when a `camera` is given, frames rendered at `fps`. `settle` seconds of holding the
    last pose are appended (a sign ends at rest, not mid-motion).
    """
    if list(trajectory.joint_names) != engine.joint_names:
        raise ValueError("trajectory joints do not match the engine's robot; use for_robot()")
    dt = engine.timestep
    engine.reset(trajectory.positions[0])
    n_steps = round((trajectory.duration + settle) / dt)
    step_times = trajectory.times[0] + dt * np.arange(1, n_steps + 1)
    targets = trajectory.sample(step_times)
    sample_every = max(1, round(1.0 / (rate * dt)))
    frame_every = max(1, round(1.0 / (fps * dt))) if camera is not None else 0
    times, positions, commanded = [], [], []
    out = Playback(np.empty(0), np.empty((0, len(engine.joint_names))), np.empty(0))
    for i in range(n_steps):
        engine.set_targets(targets[i])
        engine.step()
        if (i + 1) % sample_every == 0:
            times.append(step_times[i])
            positions.append(engine.joint_positions())
            commanded.append(targets[i])
        if frame_every and (i + 1) % frame_every == 0:
            out.frames.append(engine.render(camera, width, height, scene))
            out.frame_times.append(float(step_times[i]))
    out.times = np.array(times)
    out.positions = np.array(positions)
    out.targets = np.array(commanded)
    return out
