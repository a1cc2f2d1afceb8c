"""Joint-space trajectories: time × joints, with names, interpolation and clamping."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from common.errors import UserError
from robots.description import Robot


@dataclass(frozen=True)
class Trajectory:
    """Joint positions `positions[i]` (radians) at `times[i]` (seconds, increasing)."""

    times: np.ndarray
    positions: np.ndarray
    joint_names: tuple[str, ...]

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=float)
        positions = np.asarray(self.positions, dtype=float)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        if positions.ndim != 2 or positions.shape != (len(times), len(self.joint_names)):
            raise UserError(
                f"trajectory: positions must be (times={len(times)}, "
                f"joints={len(self.joint_names)}), got {positions.shape}")
        if len(times) < 1 or np.any(np.diff(times) <= 0):
            raise UserError("trajectory: times must be strictly increasing")
        if not np.all(np.isfinite(positions)):
            raise UserError("trajectory: positions contain NaN or infinity")

    @classmethod
    def from_keyframes(cls, robot: Robot, keyframes: list[tuple[float, np.ndarray]]
                       ) -> Trajectory:
        """Keyframes `[(t, q), ...]` over the robot's commanded joints."""
        times = np.array([t for t, _ in keyframes])
        return cls(times, np.stack([q for _, q in keyframes]), tuple(robot.joint_names))

    @property
    def duration(self) -> float:
        return float(self.times[-1] - self.times[0])

    def sample(self, t: np.ndarray | float, smooth: bool = True) -> np.ndarray:
        """Positions at time(s) `t`, held constant outside the time range. `smooth` uses
        monotone cubic (PCHIP) interpolation: smooth, and unlike a spline it never
        overshoots a keyframe, so a motion between poses stays within the joint limits."""
        t = np.clip(np.asarray(t, dtype=float), self.times[0], self.times[-1])
        if len(self.times) == 1:
            return np.broadcast_to(self.positions[0], (*t.shape, self.positions.shape[1])).copy()
        if smooth and len(self.times) >= 3:
            return PchipInterpolator(self.times, self.positions, axis=0)(t)
        return np.stack([np.interp(t, self.times, col) for col in self.positions.T], axis=-1)

    def resampled(self, rate: float) -> Trajectory:
        """The same motion at a fixed `rate` (samples per second)."""
        times = np.arange(self.times[0], self.times[-1] + 1e-9, 1.0 / rate)
        return Trajectory(times, self.sample(times), self.joint_names)

    def for_robot(self, robot: Robot) -> Trajectory:
        """Reordered onto `robot.joint_names` (missing joints take the neutral pose) and
        clamped to its joint limits."""
        unknown = set(self.joint_names) - set(robot.joint_names)
        if unknown:
            raise UserError(f"trajectory: joints {sorted(unknown)} are not joints of "
                            f"{robot.name}")
        full = np.tile(robot.pose("neutral"), (len(self.times), 1))
        index = [robot.joint_names.index(n) for n in self.joint_names]
        full[:, index] = self.positions
        return Trajectory(self.times, robot.clamp(full), tuple(robot.joint_names))
