"""Glove sessions: a performer signs several signs with pauses and a few bad takes.

Stands in for the paper's private recordings (12 hearing adults, 16 signs, 3 times each in
different orders, Noitom Neuron Lite, Axis Neuron BVH). A session goes rest → sign → rest
→ … ; the glove adds its own faults on top of the person (noise, drift, finger-sensor
calibration, a mis-mounted hand sensor, magnetic glitches) and measures only thumb, index
and middle, so ring and little copy the middle finger as Axis Neuron does for the Lite.
The ground truth of every demonstration (frames, sign, whether and why it is bad) is kept
so segmentation can be scored.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from performers.body import arm_motion
from performers.people import Performer, make_performers, perform
from performers.signs import (
    REST_HANDSHAPE,
    REST_LOCATION,
    REST_PALM,
    SIGNS,
    Sign,
    palm_rotation,
    repeated,
)
from sensors.bvh import BvhMotion, write_bvh

BAD_KINDS = ("aborted", "glitch")


@dataclass(frozen=True)
class DemoTruth:
    """Where one demonstration lies in its session (frames, end exclusive)."""

    sign: str
    start: int
    end: int
    bad: str = ""  # "" for a good demonstration, else one of BAD_KINDS


@dataclass
class GloveSession:
    performer: str
    session: int
    motion: BvhMotion
    demos: list[DemoTruth]

    @property
    def name(self) -> str:
        return f"{self.performer}_S{self.session}"


def _rest(n: int, p: Performer) -> tuple[np.ndarray, Rotation, np.ndarray]:
    loc = np.repeat(np.asarray(REST_LOCATION)[None] * p.arm_cm, n, 0)
    return loc, repeated(palm_rotation(REST_PALM), n), np.tile(REST_HANDSHAPE, (n, 1))


def _blend(a: tuple, b: tuple, n: int) -> tuple[np.ndarray, Rotation, np.ndarray]:
    """n frames moving smoothly from the last state of `a` to the first state of `b`."""
    w = np.linspace(0, 1, n + 2)[1:-1]
    w = w * w * (3 - 2 * w)
    loc = (1 - w)[:, None] * a[0][-1] + w[:, None] * b[0][0]
    ends = Rotation.concatenate([a[1][-1], b[1][0]])
    rot = Slerp([0.0, 1.0], ends)(w)
    flex = (1 - w)[:, None] * a[2][-1] + w[:, None] * b[2][0]
    return loc, rot, flex


def _glove(p: Performer, loc: np.ndarray, rot: Rotation, flex: np.ndarray, fps: float,
           rng: np.random.Generator) -> tuple[np.ndarray, Rotation, np.ndarray]:
    """What the glove reports for the true wrist, hand rotation and flexions."""
    n = len(loc)
    t = np.arange(n) / fps
    step = np.sqrt(1 / fps)
    drift = np.cumsum(rng.normal(0, p.drift_cm_per_s * step, (n, 3)), axis=0)
    phase = rng.uniform(0, 2 * np.pi, 3)
    tremor = p.tremor_cm * np.sin(2 * np.pi * p.tremor_hz * t[:, None] + phase)
    heading = np.cumsum(rng.normal(0, 0.6 * p.noise_deg * step, n))
    noise = Rotation.from_rotvec(np.deg2rad(rng.normal(0, p.noise_deg, (n, 3))))
    yaw = Rotation.from_euler("z", heading[:, None], degrees=True)
    mount = Rotation.from_rotvec(np.deg2rad(p.mount_deg))
    measured_rot = yaw * rot * mount * noise
    gain, offset = np.asarray(p.flex_gain), np.asarray(p.flex_offset)
    measured = offset + gain * flex[:, :3] + rng.normal(0, p.flex_noise, (n, 3))
    measured = np.clip(measured, 0, 1)
    flex_out = np.concatenate([measured, measured[:, 2:3], measured[:, 2:3]], axis=1)
    return loc + drift + tremor, measured_rot, flex_out


@dataclass
class GloveTake:
    """A session as the glove measured it (wrist cm rel. shoulder, hand rotation, five
    flexions, hips cm, per frame), every random draw made: `recorded()` is the rest of
    the way to a BVH, deterministic, so it can run anywhere once the draws are made in
    order (`generate_takes`)."""

    performer: str
    session: int
    height_cm: float
    fps: float
    wrist: np.ndarray
    hand: Rotation
    flexion: np.ndarray
    hips: np.ndarray
    demos: list[DemoTruth]

    def recorded(self) -> GloveSession:
        """The session as Axis Neuron exports it: the whole skeleton's BVH motion."""
        motion = arm_motion(self.height_cm, self.wrist, self.hand, self.flexion,
                            1 / self.fps, self.hips)
        return GloveSession(self.performer, self.session, motion, self.demos)


def act_session(p: Performer, signs: list[Sign], session: int, rng: np.random.Generator,
                fps: float = 60.0, bad_rate: float = 0.12) -> GloveTake:
    """One session's draws: `signs` in the given order, each once, with rests between
    them, as the glove measures them."""
    pieces: list[tuple[np.ndarray, Rotation, np.ndarray]] = [_rest(int(fps * 1.0), p)]
    demos, glitches, frame = [], [], len(pieces[0][0])
    for s in signs:
        bad = str(rng.choice(BAD_KINDS)) if rng.random() < bad_rate else ""
        aborted = bad == "aborted"  # starts, stops early and drops the hand quickly
        take = perform(p, s, fps, rng, abort_at=rng.uniform(0.15, 0.3) if aborted else 1.0)
        rest = _rest(int(fps * rng.uniform(1.0, 2.0)), p)  # people pause 1–2 s
        ramp = (0.5 if aborted else 1.0) * fps / p.speed
        ramp_in = _blend(pieces[-1], take, max(int(ramp * rng.uniform(0.3, 0.45)), 2))
        ramp_out = _blend(take, rest, max(int(ramp * rng.uniform(0.3, 0.45)), 2))
        length = sum(len(x[0]) for x in (ramp_in, take, ramp_out))
        demos.append(DemoTruth(s.name, frame, frame + length, bad))
        if bad == "glitch":
            glitches.append(frame + len(ramp_in[0]) + int(rng.integers(0, len(take[0]))))
        pieces += [ramp_in, take, ramp_out, rest]
        frame += length + len(rest[0])
    loc = np.concatenate([x[0] for x in pieces])
    rot = Rotation.concatenate([x[1] for x in pieces])
    flex = np.concatenate([x[2] for x in pieces])
    loc, rot, flex = _glove(p, loc, rot, flex, fps, rng)
    for at in glitches:  # magnetic interference: the hand estimate jumps for a few frames
        span = slice(at, at + int(rng.integers(3, 7)))
        loc[span] += rng.normal(0, 1, 3) / np.sqrt(3) * 0.6 * p.arm_cm
    hips = np.array([0.0, 90.0 * p.height_cm / 170.0, 0.0]) + np.cumsum(
        rng.normal(0, 0.02, (len(loc), 3)), axis=0)
    return GloveTake(p.ident, session, p.height_cm, fps, loc, rot, flex, hips, demos)


def record_session(p: Performer, signs: list[Sign], session: int, rng: np.random.Generator,
                   fps: float = 60.0, bad_rate: float = 0.12) -> GloveSession:
    """One session (`act_session`) recorded as BVH."""
    return act_session(p, signs, session, rng, fps, bad_rate).recorded()


def generate_takes(performers: int = 12, repeats: int = 3, seed: int = 0, fps: float = 60.0,
                   bad_rate: float = 0.12, variability: float = 1.0,
                   signs: tuple[Sign, ...] = SIGNS, per_session: int = 0
                   ) -> list[GloveTake]:
    """Every performer signs every sign `repeats` times in a shuffled order per repeat,
    cut into sessions of `per_session` signs (0: one session per repeat); a long
    vocabulary needs the cut, or the glove's drift would wander for an hour. One random
    stream in order, so the sessions are the same however their recording is spread
    over processes afterwards."""
    rng = np.random.default_rng(seed)
    people = make_performers(performers, rng, variability)
    takes = []
    for p in people:
        for k in range(repeats):
            order = [signs[i] for i in rng.permutation(len(signs))]
            size = per_session if per_session > 0 else len(order)
            for j in range(0, len(order), size):
                number = k * -(-len(order) // size) + j // size + 1
                takes.append(act_session(p, order[j:j + size], number, rng, fps, bad_rate))
    return takes


def generate_corpus(performers: int = 12, repeats: int = 3, seed: int = 0, fps: float = 60.0,
                    bad_rate: float = 0.12, variability: float = 1.0,
                    signs: tuple[Sign, ...] = SIGNS, per_session: int = 0
                    ) -> list[GloveSession]:
    """`generate_takes`' sessions recorded as BVH, here."""
    return [t.recorded() for t in generate_takes(performers, repeats, seed, fps, bad_rate,
                                                 variability, signs, per_session)]


def write_corpus(sessions: list[GloveSession], out_dir: str | Path, split: bool = False
                 ) -> list[Path]:
    """One BVH per session plus `labels.csv` (ground truth); `split` also writes every
    demonstration as its own BVH under `demos/`."""
    out = Path(out_dir)
    written = []
    rows = []
    for s in sessions:
        written.append(write_bvh(s.motion, out / f"{s.name}.bvh"))
        for k, d in enumerate(s.demos):
            rows.append({"session": s.name, "performer": s.performer, "index": k,
                         "sign": d.sign, "start_frame": d.start, "end_frame": d.end,
                         "bad": d.bad})
            if split:
                cut = BvhMotion(s.motion.joints, s.motion.frame_time,
                                s.motion.values[d.start:d.end])
                bad = f"_{d.bad}" if d.bad else ""
                written.append(write_bvh(cut, out / "demos" /
                                         f"{s.name}_{k:02d}_{d.sign}{bad}.bvh"))
    with (out / "labels.csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["session"])
        writer.writeheader()
        writer.writerows(rows)
    written.append(out / "labels.csv")
    return written
