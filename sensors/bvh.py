"""BVH motion files as Axis Neuron (and most motion-capture software) writes them.

Own parser rather than a library: the PyPI `bvh` package (0.3, 2017) returns strings and
has no kinematics, `bvhio` builds a Python object per joint per frame (slow for glove
sessions of tens of thousands of frames), and neither reports the line of a malformed
value. This parser is small, keeps line numbers for every error, reads the channel block
with numpy in one go and does forward kinematics vectorised over frames with scipy's
`Rotation` (BVH rotation channels are intrinsic Euler angles in the order listed; the
angles become quaternions here, `intrinsic_euler`, because scipy's `from_euler` was most
of the time it takes to read a glove session back).

Supported: any channel order per joint, position channels on the root only or on every
joint (then they replace the joint's OFFSET), `End Site`s, `Frame Time`, braces on their
own line or not.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from common.errors import UserError

POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
_CANONICAL = {name.lower(): name for name in POSITION_CHANNELS + ROTATION_CHANNELS}


@dataclass(frozen=True)
class BvhJoint:
    """One joint of the hierarchy; `parent` is an index into the joint list (-1: root)."""

    name: str
    parent: int
    offset: np.ndarray
    channels: tuple[str, ...]
    end_site: np.ndarray | None = None

    @property
    def rotation_order(self) -> str:
        """Intrinsic Euler sequence for scipy, e.g. 'ZXY' for Zrotation Xrotation Yrotation."""
        return "".join(c[0] for c in self.channels if c in ROTATION_CHANNELS)


@dataclass
class BvhMotion:
    """A hierarchy plus its motion: `values[frame, channel]` in the file's channel order."""

    joints: list[BvhJoint]
    frame_time: float
    values: np.ndarray
    source: str = "<bvh>"
    _starts: list[int] = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        starts, total = [], 0
        for joint in self.joints:
            starts.append(total)
            total += len(joint.channels)
        self._starts = starts
        if self.values.ndim != 2 or self.values.shape[1] != total:
            raise UserError(
                f"{self.source}: motion has shape {self.values.shape}, expected (frames, {total})"
            )

    @property
    def n_frames(self) -> int:
        return int(self.values.shape[0])

    @property
    def names(self) -> list[str]:
        return [j.name for j in self.joints]

    def index(self, name: str) -> int:
        for i, joint in enumerate(self.joints):
            if joint.name == name:
                return i
        raise UserError(f"{self.source}: no joint {name!r} in the hierarchy")

    def channel_values(self, joint: int, channel: str) -> np.ndarray | None:
        """The column of one channel of one joint, or None if the joint lacks it."""
        channels = self.joints[joint].channels
        if channel not in channels:
            return None
        return self.values[:, self._starts[joint] + channels.index(channel)]

    def ancestors(self, names: list[str] | tuple[str, ...]) -> set[int]:
        """Indices of the named joints and of every joint above them."""
        out: set[int] = set()
        for name in names:
            j = self.index(name)
            while j >= 0 and j not in out:
                out.add(j)
                j = self.joints[j].parent
        return out

    def local_transforms(self, only: set[int] | None = None
                         ) -> tuple[np.ndarray, list[Rotation | None]]:
        """Per-joint translations `(frames, joints, 3)` and local rotations (one per joint);
        with `only`, joints outside that set are skipped (their rotation is None)."""
        n = self.n_frames
        translations = np.zeros((n, len(self.joints), 3))
        rotations: list[Rotation | None] = []
        for j, joint in enumerate(self.joints):
            if only is not None and j not in only:
                rotations.append(None)
                continue
            for axis, name in enumerate(POSITION_CHANNELS):
                column = self.channel_values(j, name)
                translations[:, j, axis] = joint.offset[axis] if column is None else column
            order = joint.rotation_order
            if order:
                angles = np.stack([self.channel_values(j, f"{a}rotation") for a in order], 1)
                rotations.append(intrinsic_euler(order, angles))
            else:
                rotations.append(Rotation.identity(n))
        return translations, rotations


def intrinsic_euler(order: str, degrees: np.ndarray) -> Rotation:
    """`Rotation.from_euler(order, degrees, degrees=True)` for an intrinsic (upper-case)
    `order`, as one Hamilton product of the per-axis quaternions in numpy: the same
    rotations to float rounding, ~10× faster than scipy 1.17's `from_euler` (about 1.4 µs
    a rotation), which was a third of generating and reading back a synthetic session."""
    half = np.radians(np.asarray(degrees, dtype=float)) / 2
    q = np.zeros((len(half), 4))
    q[:, 3] = 1.0
    for k, axis in enumerate(order):
        e = np.zeros_like(q)
        e[:, "XYZ".index(axis)], e[:, 3] = np.sin(half[:, k]), np.cos(half[:, k])
        q = _hamilton(q, e)
    return Rotation.from_quat(q)


def _hamilton(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise quaternion product a·b (scalar-last, as scipy stores them)."""
    ax, ay, az, aw = a.T
    bx, by, bz, bw = b.T
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=1)


@dataclass(frozen=True)
class BvhPose:
    """World positions `(frames, joints, 3)` and rotations (quaternions xyzw) of every joint."""

    names: list[str]
    positions: np.ndarray
    quaternions: np.ndarray

    def position(self, name: str) -> np.ndarray:
        return self.positions[:, self.names.index(name)]

    def rotation(self, name: str) -> Rotation:
        return Rotation.from_quat(self.quaternions[:, self.names.index(name)])


def forward_kinematics(motion: BvhMotion, joints: tuple[str, ...] | None = None) -> BvhPose:
    """World pose of every joint in every frame (parents precede children in a BVH).

    With `joints`, only those and their ancestors are computed (the others are left at
    zero position and identity rotation), which is much faster for long sessions.
    """
    only = None if joints is None else motion.ancestors(joints)
    translations, local = motion.local_transforms(only)
    n, count = motion.n_frames, len(motion.joints)
    positions = np.zeros((n, count, 3))
    world: list[Rotation] = []
    for j, joint in enumerate(motion.joints):
        if local[j] is None:
            world.append(Rotation.identity(n))
        elif joint.parent < 0:
            positions[:, j] = translations[:, j]
            world.append(local[j])
        else:
            parent = world[joint.parent]
            positions[:, j] = positions[:, joint.parent] + parent.apply(translations[:, j])
            world.append(parent * local[j])
    quaternions = np.stack([r.as_quat() for r in world], axis=1) if count else np.empty((n, 0, 4))
    return BvhPose(motion.names, positions, quaternions)


def encode_rotations(joint: BvhJoint, rotation: Rotation) -> np.ndarray:
    """Euler angles (degrees, frames × 3) of `rotation` in the joint's channel order."""
    return rotation.as_euler(joint.rotation_order, degrees=True)


# -- reading ---------------------------------------------------------------------------------

class _Tokens:
    """Whitespace tokens of the HIERARCHY section, each with its 1-based line number."""

    def __init__(self, lines: list[str], source: str) -> None:
        self.source = source
        self.items: list[tuple[str, int]] = []
        self.motion_line = None
        for number, line in enumerate(lines, start=1):
            if line.strip().upper() == "MOTION":
                self.motion_line = number
                break
            self.items.extend((tok, number) for tok in line.replace("{", " { ").replace(
                "}", " } ").split())
        self.pos = 0

    def error(self, message: str, line: int | None = None) -> UserError:
        if line is None:
            line = self.items[min(self.pos, len(self.items) - 1)][1] if self.items else 1
        return UserError(f"{self.source}: line {line}: {message}")

    def next(self, word: str = "", what: str = "") -> tuple[str, int]:
        """The next token; with `word`, it must be that keyword (case-insensitive)."""
        if self.pos >= len(self.items):
            last = self.items[-1][1] if self.items else 1
            raise self.error(f"hierarchy ends early, expected {what or repr(word)}", last)
        tok = self.items[self.pos]
        self.pos += 1
        if word and tok[0].upper() != word.upper():
            raise self.error(f"expected {word!r}, got {tok[0]!r}", tok[1])
        return tok

    def number(self) -> float:
        tok, line = self.next(what="a number")
        try:
            value = float(tok)
        except ValueError:
            raise self.error(f"{tok!r} is not a number", line) from None
        if not np.isfinite(value):
            raise self.error(f"{tok!r} is not a finite number", line)
        return value


def _parse_joint(tokens: _Tokens, name: str, parent: int, joints: list[BvhJoint]) -> None:
    tokens.next("{")
    tok, line = tokens.next("OFFSET")
    offset = np.array([tokens.number() for _ in range(3)])
    tok, line = tokens.next("CHANNELS")
    count_tok, count_line = tokens.next(what="a channel count")
    if not count_tok.isdigit():
        raise tokens.error(f"channel count {count_tok!r} is not an integer", count_line)
    channels = []
    for _ in range(int(count_tok)):
        tok, line = tokens.next(what="a channel name")
        if tok.lower() not in _CANONICAL:
            raise tokens.error(
                f"unknown channel {tok!r} (expected one of "
                f"{', '.join(POSITION_CHANNELS + ROTATION_CHANNELS)})", line)
        channels.append(_CANONICAL[tok.lower()])
    if len(set(channels)) != len(channels):
        raise tokens.error(f"joint {name!r} repeats a channel", line)
    index = len(joints)
    joints.append(BvhJoint(name, parent, offset, tuple(channels)))
    while True:
        tok, line = tokens.next(what="JOINT, End Site or }")
        word = tok.upper()
        if word == "}":
            return
        if word == "JOINT":
            child, _ = tokens.next(what="a joint name")
            _parse_joint(tokens, child, index, joints)
        elif word == "END":
            tokens.next("Site")
            tokens.next("{")
            tokens.next("OFFSET")
            end = np.array([tokens.number() for _ in range(3)])
            tokens.next("}")
            joints[index] = BvhJoint(name, parent, offset, tuple(channels), end)
        else:
            raise tokens.error(f"expected JOINT, End Site or '}}', got {tok!r}", line)


def _header_value(lines: list[str], number: int, key: str, source: str) -> str:
    if number > len(lines):
        raise UserError(f"{source}: line {number}: file ends before '{key}'")
    line = lines[number - 1].strip()
    if not line.lower().startswith(key.lower()):
        raise UserError(f"{source}: line {number}: expected '{key} ...', got {line[:40]!r}")
    return line[len(key):].strip()


def parse_bvh(text: str, source: str = "<bvh>") -> BvhMotion:
    """Parse BVH text; every problem raises `UserError` naming `source` and the line."""
    lines = text.splitlines()
    tokens = _Tokens(lines, source)
    tokens.next("HIERARCHY")
    tokens.next("ROOT")
    root, _ = tokens.next(what="a root name")
    joints: list[BvhJoint] = []
    _parse_joint(tokens, root, -1, joints)
    if tokens.pos != len(tokens.items):
        raise tokens.error(f"unexpected {tokens.items[tokens.pos][0]!r} after the root joint")
    if tokens.motion_line is None:
        raise UserError(f"{source}: no MOTION section")
    m = tokens.motion_line
    frames_text = _header_value(lines, m + 1, "Frames:", source)
    if not frames_text.isdigit():
        raise UserError(f"{source}: line {m + 1}: frame count {frames_text!r} is not an integer")
    time_text = _header_value(lines, m + 2, "Frame Time:", source)
    try:
        frame_time = float(time_text)
    except ValueError:
        raise UserError(f"{source}: line {m + 2}: frame time {time_text!r} is not a number") \
            from None
    if not frame_time > 0:
        raise UserError(f"{source}: line {m + 2}: frame time must be positive")
    values = _parse_frames(lines, m + 3, int(frames_text), sum(len(j.channels) for j in joints),
                           source)
    return BvhMotion(joints, frame_time, values, source)


def _parse_frames(lines: list[str], first: int, n_frames: int, width: int,
                  source: str) -> np.ndarray:
    rows = [(first + i, lines[first - 1 + i]) for i in range(len(lines) - first + 1)]
    rows = [(n, line) for n, line in rows if line.strip()]
    if len(rows) < n_frames:
        last = rows[-1][0] if rows else first - 1
        raise UserError(f"{source}: line {last}: motion is truncated: header says {n_frames} "
                        f"frames, file has {len(rows)}")
    if len(rows) > n_frames:
        raise UserError(f"{source}: line {rows[n_frames][0]}: more frames than the "
                        f"{n_frames} the header says")
    parts = []
    for number, line in rows:
        fields = line.split()
        if len(fields) != width:
            raise UserError(f"{source}: line {number}: expected {width} values, "
                            f"got {len(fields)}")
        parts.append(fields)
    try:
        values = np.array(parts, dtype=float).reshape(n_frames, width)
    except ValueError:
        for number, fields in zip((n for n, _ in rows), parts, strict=True):
            for tok in fields:
                try:
                    float(tok)
                except ValueError:
                    raise UserError(f"{source}: line {number}: {tok!r} is not a number") \
                        from None
        raise
    if not np.isfinite(values).all():
        bad = int(np.nonzero(~np.isfinite(values).all(axis=1))[0][0])
        raise UserError(f"{source}: line {rows[bad][0]}: NaN or infinite value")
    return values


def read_bvh(path: str | Path) -> BvhMotion:
    """Read a BVH file; a missing, unreadable or malformed file raises `UserError`."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="strict")
    except FileNotFoundError:
        raise UserError(f"BVH file {str(path)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: cannot read as BVH text ({exc})") from None
    return parse_bvh(text, str(path))


# -- writing ---------------------------------------------------------------------------------

def format_bvh(motion: BvhMotion) -> str:
    """BVH text of `motion` (4 decimals, like Axis Neuron), readable back by `parse_bvh`."""
    children: dict[int, list[int]] = {}
    for j, joint in enumerate(motion.joints):
        children.setdefault(joint.parent, []).append(j)
    out = ["HIERARCHY"]

    def emit(j: int, depth: int) -> None:
        joint, pad = motion.joints[j], "\t" * depth
        out.append(f"{pad}{'ROOT' if joint.parent < 0 else 'JOINT'} {joint.name}")
        out.append(pad + "{")
        out.append(f"{pad}\tOFFSET {_fmt(joint.offset)}")
        out.append(f"{pad}\tCHANNELS {len(joint.channels)} {' '.join(joint.channels)}")
        for child in children.get(j, []):
            emit(child, depth + 1)
        if joint.end_site is not None:
            out.extend([f"{pad}\tEnd Site", f"{pad}\t{{",
                        f"{pad}\t\tOFFSET {_fmt(joint.end_site)}", f"{pad}\t}}"])
        out.append(pad + "}")

    for root in children.get(-1, []):
        emit(root, 0)
    out += ["MOTION", f"Frames: {motion.n_frames}", f"Frame Time: {motion.frame_time:.6f}"]
    out += [_fmt(row) for row in motion.values]
    return "\n".join(out) + "\n"


def _fmt(values: np.ndarray) -> str:
    return " ".join(f"{v:.4f}" for v in values)


def write_bvh(motion: BvhMotion, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(format_bvh(motion), encoding="utf-8")
    return path
