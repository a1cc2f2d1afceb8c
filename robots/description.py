"""One description per robot, from which every engine's model is generated.

A robot is a tree of links joined by revolute joints, each link drawn with primitive
shapes (box, cylinder, sphere). `Robot.to_urdf()` writes the URDF that both engines load:
PyBullet natively, MuJoCo through `MjSpec` (the `<mujoco>` block keeps visual geoms).
Nothing is maintained twice: gains, damping and armature live here and each engine reads
them from the description.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

import numpy as np

from common.errors import UserError, choices_message

Vec3 = tuple[float, float, float]
RGBA = tuple[float, float, float, float]

DENSITY = 600.0  # kg/m³: light plastic shells; keeps small links from being too stiff
# a link with no shapes sits between two joints of one multi-DoF joint: it stands for the
# motor housing there. Near-zero values here leave PyBullet's solver ill-conditioned
# (the shoulder lagged 12° in a sweep); a housing's real mass keeps both engines tracking.
HOUSING_MASS = 0.1
HOUSING_INERTIA = 1e-4


@dataclass(frozen=True)
class Geom:
    """A primitive shape in its link's frame. Sizes: box (x, y, z) full lengths;
    cylinder (radius, length) along local z; sphere (radius,)."""

    shape: str
    size: tuple[float, ...]
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)
    rgba: RGBA = (0.7, 0.7, 0.7, 1.0)

    def volume(self) -> float:
        if self.shape == "box":
            return float(np.prod(self.size))
        if self.shape == "cylinder":
            r, length = self.size
            return float(np.pi * r * r * length)
        (r,) = self.size
        return float(4.0 / 3.0 * np.pi * r**3)

    def inertia_diag(self, mass: float) -> np.ndarray:
        """Principal moments about the geom's own centre (axes of the geom frame)."""
        if self.shape == "box":
            x, y, z = self.size
            return mass / 12.0 * np.array([y * y + z * z, x * x + z * z, x * x + y * y])
        if self.shape == "cylinder":
            r, h = self.size
            side = mass * (3 * r * r + h * h) / 12.0
            return np.array([side, side, 0.5 * mass * r * r])
        (r,) = self.size
        return np.full(3, 0.4 * mass * r * r)


@dataclass(frozen=True)
class Link:
    name: str
    geoms: tuple[Geom, ...] = ()


@dataclass(frozen=True)
class Joint:
    """A revolute joint; `lower`/`upper` in radians; `axis` in the child link's frame."""

    name: str
    parent: str
    child: str
    xyz: Vec3
    axis: Vec3
    lower: float
    upper: float
    rpy: Vec3 = (0.0, 0.0, 0.0)
    effort: float = 60.0
    velocity: float = 6.0


@dataclass(frozen=True)
class Camera:
    """A free camera looking at `target` (MuJoCo's convention for azimuth/elevation, in
    degrees: azimuth 180 looks along −x, elevation < 0 looks down)."""

    target: Vec3
    distance: float
    azimuth: float
    elevation: float
    fovy: float = 45.0

    def forward(self) -> np.ndarray:
        az, el = np.radians(self.azimuth), np.radians(self.elevation)
        return np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])

    def eye(self) -> np.ndarray:
        return np.asarray(self.target) - self.distance * self.forward()


@dataclass(frozen=True)
class Servo:
    """Position-servo settings shared by both engines: stiffness (N·m/rad), joint damping
    (N·m·s/rad) and armature (kg·m², reflected rotor inertia)."""

    kp: float = 30.0
    damping: float = 1.5
    armature: float = 0.01


@dataclass
class Robot:
    """A fixed-base robot: links, joints (in a stable order), poses, cameras, servo."""

    name: str
    summary: str
    links: list[Link]
    joints: list[Joint]
    poses: dict[str, np.ndarray] = field(default_factory=dict)
    cameras: dict[str, Camera] = field(default_factory=dict)
    servo: Servo = field(default_factory=Servo)
    servo_overrides: dict[str, Servo] = field(default_factory=dict)
    couplings: dict[str, tuple[str, float]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        names = [link.name for link in self.links]
        if len(set(names)) != len(names):
            raise ValueError(f"{self.name}: duplicate link names")
        for joint in self.joints:
            if joint.parent not in names or joint.child not in names:
                raise ValueError(f"{self.name}: joint {joint.name} links unknown links")
        all_names = [j.name for j in self.joints]
        for follower, (leader, _) in self.couplings.items():
            if follower not in all_names or leader not in self.joint_names:
                raise ValueError(f"{self.name}: coupling {follower} <- {leader} is invalid")
        # the expansion matrix maps commanded joints onto every physical joint
        self.expansion = np.zeros((len(all_names), len(self.joint_names)))
        leaders = {n: i for i, n in enumerate(self.joint_names)}
        for row, name in enumerate(all_names):
            if name in self.couplings:
                leader, ratio = self.couplings[name]
                self.expansion[row, leaders[leader]] = ratio
            else:
                self.expansion[row, leaders[name]] = 1.0
        for pose_name, q in self.poses.items():
            if len(q) != len(self.joint_names):
                raise ValueError(f"{self.name}: pose {pose_name} has {len(q)} values")

    # -- joints --------------------------------------------------------------------------
    @property
    def joint_names(self) -> list[str]:
        """The commanded joints (servos), in order; coupled followers are not listed."""
        return [j.name for j in self.joints if j.name not in self.couplings]

    @property
    def all_joint_names(self) -> list[str]:
        """Every physical joint, commanded or coupled, in the description's order."""
        return [j.name for j in self.joints]

    def expand(self, q: np.ndarray) -> np.ndarray:
        """Commanded joint values → every physical joint's value (couplings applied)."""
        return self.expansion @ np.asarray(q, dtype=float)

    @property
    def lower(self) -> np.ndarray:
        return np.array([j.lower for j in self.joints if j.name not in self.couplings])

    @property
    def upper(self) -> np.ndarray:
        return np.array([j.upper for j in self.joints if j.name not in self.couplings])

    @property
    def root(self) -> str:
        children = {j.child for j in self.joints}
        return next(link.name for link in self.links if link.name not in children)

    def servo_for(self, joint_name: str) -> Servo:
        """Servo settings of one joint: an override by name prefix, else the default."""
        for prefix, servo in self.servo_overrides.items():
            if joint_name.startswith(prefix):
                return servo
        return self.servo

    def clamp(self, q: np.ndarray) -> np.ndarray:
        return np.clip(q, self.lower, self.upper)

    def pose(self, name: str) -> np.ndarray:
        if name not in self.poses:
            raise UserError(choices_message(f"pose of {self.name}", name, list(self.poses)))
        return self.poses[name].copy()

    def camera(self, name: str) -> Camera:
        if name not in self.cameras:
            raise UserError(choices_message(f"camera of {self.name}", name, list(self.cameras)))
        return self.cameras[name]

    def vector(self, values: dict[str, float], base: str | np.ndarray = "neutral") -> np.ndarray:
        """A joint vector from `{joint: radians}`, starting from a named pose or a vector."""
        q = self.pose(base) if isinstance(base, str) else np.array(base, float)
        index = {n: i for i, n in enumerate(self.joint_names)}
        for name, value in values.items():
            if name not in index:
                raise UserError(choices_message(f"joint of {self.name}", name, list(index)))
            q[index[name]] = value
        return q

    # -- URDF ----------------------------------------------------------------------------
    def to_urdf(self) -> str:
        out = [
            f"<robot name={quoteattr(self.name)}>",
            '  <mujoco><compiler discardvisual="false" fusestatic="false" '
            'balanceinertia="true" strippath="false"/></mujoco>',
        ]
        for link in self.links:
            out.extend(_link_urdf(link))
        for joint in self.joints:
            out.append(
                f"  <joint name={quoteattr(joint.name)} type=\"revolute\">"
                f"<parent link={quoteattr(joint.parent)}/><child link={quoteattr(joint.child)}/>"
                f"<origin xyz=\"{_v(joint.xyz)}\" rpy=\"{_v(joint.rpy)}\"/>"
                f"<axis xyz=\"{_v(joint.axis)}\"/>"
                f"<limit lower=\"{joint.lower:.6f}\" upper=\"{joint.upper:.6f}\" "
                f"effort=\"{joint.effort}\" velocity=\"{joint.velocity}\"/>"
                f"<dynamics damping=\"{self.servo_for(joint.name).damping}\"/></joint>"
            )
        out.append("</robot>")
        return "\n".join(out)


def _v(values: tuple[float, ...]) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _link_urdf(link: Link) -> list[str]:
    masses = [max(g.volume() * DENSITY, 1e-3) for g in link.geoms] or [HOUSING_MASS]
    total = float(sum(masses))
    if link.geoms:
        com = sum(m * np.asarray(g.xyz) for m, g in zip(masses, link.geoms, strict=True)) / total
        inertia = np.zeros(3)
        for m, g in zip(masses, link.geoms, strict=True):
            d = np.asarray(g.xyz) - com
            # diagonal approximation: rotated primitives keep their principal moments
            inertia += g.inertia_diag(m) + m * (np.dot(d, d) - d * d)
    else:
        com, inertia = np.zeros(3), np.full(3, HOUSING_INERTIA)
    inertia = np.maximum(inertia, 1e-6)
    lines = [
        f"  <link name={quoteattr(link.name)}>",
        f"    <inertial><origin xyz=\"{_v(tuple(com))}\"/><mass value=\"{total:.6g}\"/>"
        f"<inertia ixx=\"{inertia[0]:.6g}\" iyy=\"{inertia[1]:.6g}\" izz=\"{inertia[2]:.6g}\" "
        "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
    ]
    for i, g in enumerate(link.geoms):
        lines.append(
            f"    <visual><origin xyz=\"{_v(g.xyz)}\" rpy=\"{_v(g.rpy)}\"/>"
            f"<geometry>{_shape(g)}</geometry>"
            f"<material name=\"{link.name}_m{i}\"><color rgba=\"{_v(g.rgba)}\"/></material>"
            "</visual>"
        )
    lines.append("  </link>")
    return lines


def _shape(g: Geom) -> str:
    if g.shape == "box":
        return f'<box size="{_v(g.size)}"/>'
    if g.shape == "cylinder":
        return f'<cylinder radius="{g.size[0]:.6g}" length="{g.size[1]:.6g}"/>'
    if g.shape == "sphere":
        return f'<sphere radius="{g.size[0]:.6g}"/>'
    raise ValueError(f"unknown geom shape {g.shape!r}")
