"""A synthetic signer on video: the `rasa` upper body performs the 20 ISL gestures.

The paper's webcam videos are not public, so a simulated signer stands in. Each gesture's
hand paths (`performers.isl_gestures`) are turned into arm joint angles by inverse
kinematics on the robot description (`robots.kinematics.forward`, solved with scipy's
`least_squares`), played on an engine with its servos (`engines.playback.play`) and
rendered off-screen against a dark background, as the paper prescribes.

Performers differ the way people do: speed, amplitude (how big the sign is), size (how
large they appear, i.e. how far from the camera), signing height and how much the hand-held
camera shakes. Illuminations vary the light's direction, intensity and the ambient level.
Camera jitter is applied as a sub-pixel image shift per frame: for a shake of a few
millimetres that is what the camera sees, and it keeps the renderer's camera fixed.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from functools import cache

import cv2
import numpy as np
from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import least_squares

from common.settings import cache_dir, write_cache_file
from engines import Engine, Scene
from engines.playback import play
from performers.isl_gestures import Gesture, sample_path
from robots import get_robot
from robots.description import Camera, Robot
from robots.kinematics import forward
from robots.trajectory import Trajectory

SIGNER = "rasa"
CHEST = np.array([0.17, 0.0, 0.75])  # world point the gesture paths are relative to
DEPTH_WEIGHT = 0.3  # the hand may give way in depth (unseen) to keep the seen path
REST_WEIGHT = 0.05  # pull toward a relaxed arm, resolving the arm's redundancy
ARM = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow")
KNOTS = 21  # IK solutions per path; the trajectory spline interpolates between them
BACKGROUND = (0.02, 0.02, 0.03)

ILLUMINATIONS: dict[str, Scene] = {
    "bright": Scene(BACKGROUND, (1.0, 0.3, 1.0), 0.9, 0.35),
    "dim": Scene(BACKGROUND, (1.0, 0.3, 1.0), 0.35, 0.12),
    "side": Scene(BACKGROUND, (0.3, -1.0, 0.4), 0.85, 0.1),
    "top": Scene(BACKGROUND, (0.1, 0.0, 1.0), 0.7, 0.2),
}


@dataclass(frozen=True)
class Performer:
    """One simulated person's way of signing (every field multiplies or shifts a default)."""

    index: int
    speed: float  # > 1 signs faster
    amplitude: float  # > 1 makes the hand paths larger
    size: float  # > 1 appears larger (stands closer to the camera)
    height: float  # metres the signing space is raised
    jitter: float  # camera shake, pixels (standard deviation per frame)

    @property
    def name(self) -> str:
        return f"p{self.index}"


def make_performers(count: int, seed: int) -> list[Performer]:
    """`count` distinct performers drawn from the seed (the same seed → the same people)."""
    rng = np.random.default_rng([seed, 4107])
    return [
        Performer(i, round(float(rng.uniform(0.8, 1.25)), 3),
                  round(float(rng.uniform(0.8, 1.2)), 3), round(float(rng.uniform(0.85, 1.15)), 3),
                  round(float(rng.uniform(-0.03, 0.03)), 3), round(float(rng.uniform(0.2, 0.8)), 3))
        for i in range(count)
    ]


def signer_camera(performer: Performer) -> Camera:
    """Upper body framed from the front; a larger performer is a closer camera."""
    return Camera((0.0, 0.0, 0.76), 0.85 / performer.size, 180.0, -5.0)


def _hand_target(path_points: np.ndarray, performer: Performer) -> np.ndarray:
    centre = path_points.mean(axis=0)
    scaled = centre + performer.amplitude * (path_points - centre)
    lateral, up = scaled[:, 0], scaled[:, 1] + performer.height
    return CHEST + np.stack([np.zeros_like(lateral), lateral, up], axis=1)


@cache
def _signer() -> Robot:
    return get_robot(SIGNER)


@cache
def _arm_chain(side: str) -> Robot:
    """The signer cut down to the joints between its root and one wrist.

    Forward kinematics of this chain (8 joints) is five times cheaper than of the whole
    32-joint signer, which is what solving the inverse-kinematics table costs.
    """
    robot = _signer()
    by_child = {j.child: j for j in robot.joints}
    chain, link = [], f"{side[0]}_hand"
    while link in by_child:
        chain.append(by_child[link])
        link = by_child[link].parent
    chain.reverse()
    names = {link} | {j.child for j in chain}
    return Robot(f"{robot.name}-{side}-arm", "one arm of the signer",
                 [lk for lk in robot.links if lk.name in names], chain)


def _base_pose(robot: Robot, gesture: Gesture) -> np.ndarray:
    """Palm toward the camera, the right hand shaped for the sign, the rest relaxed."""
    base = robot.pose(gesture.shape) if gesture.shape in robot.poses else robot.pose("neutral")
    return robot.vector({"r_wrist_yaw": 1.2, "l_wrist_yaw": 1.2}, base)


# the right hand's reachable frontal plane, sampled for the inverse kinematics table
GRID_LATERAL = np.arange(-0.42, 0.3201, 0.025)
GRID_UP = np.arange(-0.30, 0.3001, 0.025)
IK_TABLE_VERSION = 2  # bump when the signer's arms, CHEST, the weights or the kinematics change


@cache
def reach_table() -> RegularGridInterpolator:
    """The right arm's inverse-kinematics table (see `_solve_reach_table`), kept in the
    user cache folder after the first process that needed it (a plain .npy, no pickle)."""
    path = cache_dir() / f"isl-signer-ik-v{IK_TABLE_VERSION}.npy"
    shape = (len(GRID_LATERAL), len(GRID_UP), len(ARM))
    table = None
    if path.is_file():
        try:
            table = np.load(path, allow_pickle=False)
        except (OSError, ValueError):
            table = None  # a damaged cache file is solved again, not trusted
    if table is None or table.shape != shape or not np.all(np.isfinite(table)):
        table = _solve_reach_table()
        buffer = io.BytesIO()
        np.save(buffer, table)
        write_cache_file(path, buffer.getvalue())
    return RegularGridInterpolator((GRID_LATERAL, GRID_UP), table)


def _solve_reach_table() -> np.ndarray:
    """Right-arm joint angles (shoulder pitch, roll, yaw, elbow) over the frontal plane.

    Inverse kinematics is solved once per grid point (`least_squares` on the chain's
    forward kinematics, warm-started along a snake path so neighbours get neighbouring
    solutions) and interpolated for every path point after that: a whole data set's
    hand paths then cost a table look-up instead of thousands of solves. The left arm is
    the right arm's mirror image (its roll and yaw axes are mirrored in the description),
    so it reads the table at the mirrored lateral position.
    """
    robot, chain = _signer(), _arm_chain("right")
    index = [robot.joint_names.index(f"r_{j}") for j in ARM]
    in_chain = [chain.joint_names.index(f"r_{j}") for j in ARM]
    rest = robot.pose("present_hand")[index]
    lo, hi = robot.lower[index], robot.upper[index]
    q_chain = np.array([robot.pose("neutral")[robot.joint_names.index(n)]
                        for n in chain.joint_names])
    weights = np.array([DEPTH_WEIGHT, 1.0, 1.0])
    table = np.zeros((len(GRID_LATERAL), len(GRID_UP), len(ARM)))
    x = np.clip(rest, lo + 1e-6, hi - 1e-6)
    for i, lateral in enumerate(GRID_LATERAL):
        ups = range(len(GRID_UP)) if i % 2 == 0 else reversed(range(len(GRID_UP)))
        for j in ups:
            target = CHEST + np.array([0.0, lateral, GRID_UP[j]])

            def residual(v: np.ndarray, target: np.ndarray = target) -> np.ndarray:
                q_chain[in_chain] = v
                wrist = forward(chain, q_chain)["r_hand"][:3, 3]
                return np.concatenate([weights * (wrist - target), REST_WEIGHT * (v - rest)])

            x = least_squares(residual, x, bounds=(lo, hi), xtol=1e-4, ftol=1e-4).x
            table[i, j] = x
    return table


def arm_path(gesture: Gesture, side: str, performer: Performer) -> np.ndarray:
    """Arm joint angles `[KNOTS, 4]` (shoulder pitch, roll, yaw, elbow) along a hand path."""
    targets = _hand_target(
        sample_path(gesture.hands()[side], _ease(np.linspace(0, 1, KNOTS))), performer)
    lateral = targets[:, 1] if side == "right" else -targets[:, 1]
    up = targets[:, 2] - CHEST[2]
    points = np.stack([np.clip(lateral, GRID_LATERAL[0], GRID_LATERAL[-1]),
                       np.clip(up, GRID_UP[0], GRID_UP[-1])], axis=1)
    return reach_table()(points)


def _ease(u: np.ndarray) -> np.ndarray:
    """Smoothstep: a sign starts and ends at rest."""
    return 3 * u**2 - 2 * u**3


def gesture_trajectory(gesture: Gesture, performer: Performer, duration: float) -> Trajectory:
    """The signer's joint trajectory for one performance, `duration / speed` seconds long."""
    robot = _signer()
    q = _base_pose(robot, gesture)
    positions = np.tile(q, (KNOTS, 1))
    for side in gesture.hands():
        prefix = side[0]
        index = [robot.joint_names.index(f"{prefix}_{j}") for j in ARM]
        positions[:, index] = arm_path(gesture, side, performer)
    times = np.linspace(0.0, duration / performer.speed, KNOTS)
    return Trajectory(times, robot.clamp(positions), tuple(robot.joint_names))


def shake(frames: list[np.ndarray], pixels: float, rng: np.random.Generator) -> np.ndarray:
    """Camera jitter: each frame shifted by a random sub-pixel offset (std `pixels`)."""
    out = []
    for frame in frames:
        dx, dy = rng.normal(0.0, pixels, 2)
        m = np.array([[1.0, 0.0, dx], [0.0, 1.0, dy]])
        out.append(cv2.warpAffine(frame, m, (frame.shape[1], frame.shape[0]),
                                  flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE))
    return np.stack(out)


def perform(engine: Engine, gesture: Gesture, performer: Performer, illumination: str,
            rng: np.random.Generator, width: int = 320, height: int = 240, fps: float = 15.0,
            duration: float = 2.0) -> np.ndarray:
    """Render one performance → `uint8[frames, height, width, 3]` RGB.

    `engine` must have the signer loaded (`engine.load(get_robot("rasa"))`); it is reused
    across performances because loading costs more than a whole video.
    """
    trajectory = gesture_trajectory(gesture, performer, duration)
    played = play(engine, trajectory, camera=signer_camera(performer), fps=fps, width=width,
                  height=height, scene=ILLUMINATIONS[illumination], settle=0.2)
    return shake(played.frames, performer.jitter, rng)
