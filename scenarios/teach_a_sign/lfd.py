"""One-shot learning from demonstration: teach, recognise and perform one sign.

The pieces the `hri teach / recognize / perform` commands and the scenario's episodes
share: turn a glove file into a demonstration, embed it, retarget it to the robot, store
both in the sign library, look a new demonstration up (with open-set rejection), and play
a stored sign on an engine.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
from scipy.spatial.transform import Rotation

from common.errors import UserError
from engines import make_engine
from engines.playback import Playback, play
from recognizers.hand_track import HandTrack, track_from_bvh
from recognizers.segmentation import bad_reasons, segment
from recognizers.state_image import state_image
from robots import get_robot
from robots.retarget import Retargeted, retarget
from robots.trajectory import Trajectory
from scenarios.teach_a_sign.library import Example, Match, SignLibrary
from scenarios.teach_a_sign.reading import NEURON, GloveReading
from sensors.sources import glove_motion


class Embedder(Protocol):
    """What teaching and recognising need of an embedder (any registered recognizer with
    `transform`, e.g. `triplet-cnn` or `raw-1nn`)."""

    def transform(self, X: np.ndarray) -> np.ndarray: ...


#: where Auslan's tracker positions (metres, arbitrary origin) land in the signing space
AUSLAN_SPACE = (np.array([0.55, 0.1, -0.15]), 1.0 / 0.6)


def demonstration_from_file(path: str | Path, seconds: float = 5.0,
                            reading: GloveReading = NEURON) -> HandTrack:
    """A BVH file — or a live glove address (`live:glove://127.0.0.1:7001`, listened to
    for `seconds`) — as one demonstration: the longest good segment if the recording
    holds a session with rests, else the whole recording. A library whose embedder
    learned Auslan's glove (`reading`) reads `.tsd` files instead, a sign each."""
    reading.check(path)
    if reading.glove == "auslan":
        return reading.read_auslan(path)
    track = track_from_bvh(glove_motion(str(path), seconds=seconds))
    segments = segment(track)
    good = [s for s, r in zip(segments, bad_reasons(track, segments), strict=True) if not r]
    if len(good) > 1 or (good and good[0][1] - good[0][0] < 0.8 * len(track)):
        start, end = max(good, key=lambda s: s[1] - s[0])
        track = track.cut(start, end)
    if len(track) < 2:
        raise UserError(f"{path}: fewer than 2 frames of motion")
    return track


def imitation_inputs(track: HandTrack) -> tuple[np.ndarray, Rotation, np.ndarray]:
    """Location in arm lengths from the shoulder, hand rotation, flexions."""
    if track.arm_length:
        location = track.location / track.arm_length
    else:
        offset, scale = AUSLAN_SPACE
        location = (track.location - track.location.mean(axis=0)) * scale + offset
    return location, Rotation.from_quat(track.quaternion), track.flexion


def imitate(track: HandTrack, robot_name: str = "rasa") -> Retargeted:
    location, rotation, flexion = imitation_inputs(track)
    return retarget(get_robot(robot_name), location, rotation, flexion, track.fps)


@dataclass(frozen=True)
class Taught:
    name: str
    examples: int
    imitation: Retargeted


def teach(library: SignLibrary, model: Embedder, name: str, track: HandTrack,
          source: str, robot_name: str = "rasa", mode: str = "add",
          image: np.ndarray | None = None) -> Taught:
    """Embed `track` (or `image`, the state image the embedder reads when it is not the
    track's own: a run's velocity images), store it and the robot's imitation of it."""
    image = state_image(track.channels) if image is None else image
    embedding = model.transform(image[None])[0]
    imitation = imitate(track, robot_name)
    traj = imitation.trajectory
    count = library.teach(name, Example(name, embedding, image, traj.joint_names, traj.times,
                                        traj.positions, source), mode)
    return Taught(name, count, imitation)


def recognize(library: SignLibrary, model: Embedder, track: HandTrack) -> Match:
    return library.recognize(model.transform(state_image(track.channels)[None])[0])


def stored_trajectory(library: SignLibrary, name: str) -> Trajectory:
    examples = library.examples(name)
    if not examples:
        raise UserError(f"no sign {name!r} in {library.path} (signs: "
                        f"{', '.join(library.names()) or 'none'})")
    e = examples[-1]
    return Trajectory(e.times.astype(float), e.positions.astype(float), e.joint_names)


def perform(trajectory: Trajectory, robot_name: str, engine_name: str, width: int = 320,
            height: int = 240, fps: float = 8.0, camera: str = "front") -> Playback:
    """Play a sign on an engine from the robot's rest pose and back, rendering frames."""
    robot = get_robot(robot_name)
    traj = trajectory.for_robot(robot)
    rest = robot.pose("neutral")
    lead = 0.6
    times = np.concatenate([[0.0], traj.times + lead, [traj.times[-1] + 2 * lead]])
    positions = np.vstack([rest, traj.positions, rest])
    full = Trajectory(times, positions, traj.joint_names)
    with make_engine(engine_name) as engine:
        engine.load(robot)
        return play(engine, full, camera=robot.camera(camera), fps=fps, width=width,
                    height=height, settle=0.2)
