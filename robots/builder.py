"""A small builder that keeps robot modules short: limbs, multi-DoF joints, fingers."""

from __future__ import annotations

import numpy as np

from robots.description import RGBA, Geom, Joint, Link, Vec3

# Along which local axis a limb points: the geom offset and the rotation that turns a
# URDF cylinder (local z) onto that axis.
_DIRECTIONS: dict[str, tuple[Vec3, Vec3]] = {
    "-z": ((0.0, 0.0, -1.0), (0.0, 0.0, 0.0)),
    "+z": ((0.0, 0.0, 1.0), (0.0, 0.0, 0.0)),
    "+x": ((1.0, 0.0, 0.0), (0.0, np.pi / 2, 0.0)),
    "-y": ((0.0, -1.0, 0.0), (np.pi / 2, 0.0, 0.0)),
    "+y": ((0.0, 1.0, 0.0), (np.pi / 2, 0.0, 0.0)),
}


def limb(length: float, radius: float, rgba: RGBA, direction: str = "-z",
         start: float = 0.0) -> Geom:
    """A cylinder from the link origin (plus `start`) along `direction`."""
    unit, rpy = _DIRECTIONS[direction]
    centre = tuple(float(u * (start + length / 2)) for u in unit)
    return Geom("cylinder", (radius, length), centre, rpy, rgba)


def sphere(radius: float, rgba: RGBA, xyz: Vec3 = (0.0, 0.0, 0.0)) -> Geom:
    return Geom("sphere", (radius,), xyz, (0.0, 0.0, 0.0), rgba)


def box(size: Vec3, rgba: RGBA, xyz: Vec3 = (0.0, 0.0, 0.0)) -> Geom:
    return Geom("box", size, xyz, (0.0, 0.0, 0.0), rgba)


class Builder:
    """Collects links and joints in order; `dof` chains several joints at one point."""

    def __init__(self) -> None:
        self.links: list[Link] = []
        self.joints: list[Joint] = []

    def link(self, name: str, *geoms: Geom) -> str:
        self.links.append(Link(name, tuple(geoms)))
        return name

    def dof(
        self,
        parent: str,
        child: str,
        xyz: Vec3,
        axes: list[tuple[str, Vec3, float, float]],
        geoms: tuple[Geom, ...] = (),
        rpy: Vec3 = (0.0, 0.0, 0.0),
    ) -> str:
        """Joints `axes` = [(name, axis, lower, upper), ...] at one point, last one
        carrying `child` with its geoms; the ones in between get small massless-looking
        links (a sphere each, so the chain stays well conditioned in both engines)."""
        current = parent
        for i, (name, axis, lower, upper) in enumerate(axes):
            last = i == len(axes) - 1
            link_name = child if last else f"{child}_{name}_link"
            self.link(link_name, *(geoms if last else ()))
            self.joints.append(
                Joint(name, current, link_name, xyz if i == 0 else (0.0, 0.0, 0.0),
                      axis, lower, upper, rpy if i == 0 else (0.0, 0.0, 0.0))
            )
            current = link_name
        return current

    def finger(
        self,
        parent: str,
        prefix: str,
        xyz: Vec3,
        lengths: tuple[float, ...],
        radius: float,
        rgba: RGBA,
        axis: Vec3,
        names: tuple[str, ...],
        upper: tuple[float, ...],
        rpy: Vec3 = (0.0, 0.0, 0.0),
        direction: str = "-z",
    ) -> list[str]:
        """A chain of phalanges, each a cylinder with a knuckle sphere, one flexion joint
        each; returns the joint names."""
        unit = np.array(_DIRECTIONS[direction][0])
        current, offset, rot = parent, xyz, rpy
        joint_names = []
        for length, name, hi in zip(lengths, names, upper, strict=True):
            link_name = f"{prefix}_{name}_link"
            self.link(link_name, limb(length, radius, rgba, direction),
                      sphere(radius * 1.1, rgba))
            joint_name = f"{prefix}_{name}"
            self.joints.append(Joint(joint_name, current, link_name, offset, axis, 0.0, hi,
                                     rot, effort=2.0))
            joint_names.append(joint_name)
            current, offset, rot = link_name, tuple(float(v) for v in unit * length), (0, 0, 0)
        return joint_names
