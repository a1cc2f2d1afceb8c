"""HOAP-2 motion files: CSV, one named column per joint, values in motor pulses.

The layout follows the HOAP-2 controller's files as the isl-act paper describes them: 27
columns — `frame`, `time` (seconds) and the 25 joints — one row per control tick. A
joint's value is its position command in pulses, `P = sign × k × θ`, θ in degrees, `k`
the joint's pulses per degree and `sign` its motor direction (see `robots.hoap2`).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from common.errors import UserError
from robots.description import Robot
from robots.hoap2 import PULSES_PER_DEGREE, pulse_signs
from robots.trajectory import Trajectory

HEADER = ("frame", "time")


def _coefficients(robot: Robot) -> np.ndarray:
    signs = pulse_signs(robot)
    return np.array([signs[n] * PULSES_PER_DEGREE for n in robot.joint_names])


def to_pulses(robot: Robot, radians: np.ndarray) -> np.ndarray:
    return np.round(np.degrees(radians) * _coefficients(robot)).astype(np.int64)


def from_pulses(robot: Robot, pulses: np.ndarray) -> np.ndarray:
    return np.radians(np.asarray(pulses, dtype=float) / _coefficients(robot))


def dumps(robot: Robot, trajectory: Trajectory) -> str:
    traj = trajectory.for_robot(robot)
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([*HEADER, *robot.joint_names])
    for i, (t, q) in enumerate(zip(traj.times, traj.positions, strict=True)):
        writer.writerow([i, f"{t:.4f}", *to_pulses(robot, q).tolist()])
    return out.getvalue()


def write(robot: Robot, trajectory: Trajectory, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dumps(robot, trajectory))
    return path


def loads(robot: Robot, text: str, source: str = "<motion>") -> Trajectory:
    """Parse a motion file; every problem names the file, line and column."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise UserError(f"{source}: empty motion file")
    header = [h.strip() for h in rows[0]]
    if tuple(header[:2]) != HEADER:
        raise UserError(f"{source}:1: header must start with 'frame,time', got {header[:2]}")
    joints = header[2:]
    unknown = [j for j in joints if j not in robot.joint_names]
    if unknown:
        raise UserError(f"{source}:1: unknown joint column(s) {unknown} for {robot.name}")
    if len(set(joints)) != len(joints):
        raise UserError(f"{source}:1: duplicate joint columns")
    times, pulses = [], []
    for lineno, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise UserError(f"{source}:{lineno}: expected {len(header)} values, got {len(row)}")
        try:
            values = [float(v) for v in row]
        except ValueError:
            bad = next(c for c, v in zip(header, row, strict=True) if not _is_number(v))
            raise UserError(f"{source}:{lineno}: column {bad!r} is not a number") from None
        if not np.all(np.isfinite(values)):
            raise UserError(f"{source}:{lineno}: NaN or infinity in the row")
        times.append(values[1])
        pulses.append(values[2:])
    if not times:
        raise UserError(f"{source}: no motion rows after the header")
    if np.any(np.diff(times) <= 0):
        raise UserError(f"{source}: the time column must increase strictly")
    full = np.tile(to_pulses(robot, robot.pose("neutral")).astype(float), (len(times), 1))
    index = [robot.joint_names.index(j) for j in joints]
    full[:, index] = np.array(pulses)
    radians = from_pulses(robot, full)
    outside = (radians < robot.lower - 1e-3) | (radians > robot.upper + 1e-3)
    if outside.any():
        row, col = np.argwhere(outside)[0]
        raise UserError(f"{source}:{row + 2}: {robot.joint_names[col]} = "
                        f"{np.degrees(radians[row, col]):.1f}° is outside its limits")
    return Trajectory(np.array(times), radians, tuple(robot.joint_names))


def read(robot: Robot, path: str | Path) -> Trajectory:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise UserError(f"cannot read motion file {str(path)!r}: {exc.strerror}") from None
    return loads(robot, text, str(path))


def _is_number(value: str) -> bool:
    try:
        float(value)
    except ValueError:
        return False
    return True
