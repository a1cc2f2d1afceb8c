"""MuJoCo backend: the robot's URDF compiled through `MjSpec`, position actuators,
the `implicitfast` integrator, off-screen rendering through `mujoco.Renderer` (EGL).

Contacts are disabled: the robots are fixed-base and only gesture, and MuJoCo's default
collisions between non-adjacent links of a hand triple the tracking error.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np

from engines.base import TIMESTEP, EngineBase, Scene
from robots.description import Camera, Robot


class MujocoEngine(EngineBase):
    name = "mujoco"
    clamps_natively = True  # actuator ctrlrange = the joint's limits

    def __init__(self) -> None:
        super().__init__()
        self.model: mujoco.MjModel | None = None
        self.data: mujoco.MjData | None = None
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}
        self._shape: tuple[int] | None = None  # no fast path until a robot is loaded

    def load(self, robot: Robot) -> None:
        self.close()
        spec = mujoco.MjSpec.from_string(robot.to_urdf())
        spec.option.timestep = TIMESTEP
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        spec.option.gravity = (0.0, 0.0, -9.81)
        spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        for joint in spec.joints:
            servo = robot.servo_for(joint.name)
            joint.damping = [servo.damping, 0.0, 0.0]
            joint.armature = servo.armature
        for name in robot.all_joint_names:
            actuator = spec.add_actuator()
            actuator.name = name
            actuator.target = name
            actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
            actuator.set_to_position(kp=robot.servo_for(name).kp)
            joint = next(j for j in robot.joints if j.name == name)
            actuator.ctrllimited = 1
            actuator.ctrlrange = (joint.lower, joint.upper)
            actuator.forcelimited = 1
            actuator.forcerange = (-joint.effort, joint.effort)
        light = spec.worldbody.add_light()
        light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
        light.castshadow = False
        spec.visual.headlight.active = 0
        spec.visual.quality.shadowsize = 0
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self._prepare(robot)
        self._qadr = np.array([self.model.joint(n).qposadr[0] for n in robot.all_joint_names])
        self._commanded_qadr = self._qadr[self._commanded]
        self._read = _as_slice(self._commanded_qadr)
        self._shape = (self._n,)
        # views into MjData, made once: `data.ctrl` builds a new array object per access
        # (a microsecond, a tenth of a physics step)
        self._ctrl, self._qpos = self.data.ctrl, self.data.qpos
        self.reset()

    def reset(self, q: np.ndarray | None = None) -> None:
        robot = self._robot()
        q = robot.pose("neutral") if q is None else q
        full = self._clamped(self._checked_targets(q))
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self._qadr] = full
        self.data.ctrl[:] = full
        mujoco.mj_forward(self.model, self.data)

    def set_targets(self, q: np.ndarray) -> None:
        """Checked (shape, NaN) once here; `step` then runs the C loop untouched.

        A controller may command every physics step, so the usual case — the right
        length, every target finite — costs three numpy calls and writes straight into
        MuJoCo's `ctrl` (its ctrlrange clamps in C). NaN or ±inf anywhere (or values
        whose squares overflow) make the targets' dot product with themselves NaN or
        inf; those targets, a wrong shape or no robot take the full check, which raises
        or clamps.
        """
        q = np.asarray(q, dtype=float)
        if q.shape == self._shape and q.dot(q) < math.inf:
            if self._expansion is None:
                self._ctrl[:] = q
            else:  # coupled joints: the full check's own product, straight into ctrl
                np.dot(self._expansion, q, self._ctrl)
            return
        self._ctrl[:] = self._checked_targets(q)

    def step(self, n: int = 1) -> None:
        if n == 1:
            mujoco.mj_step(self.model, self.data)
        else:
            mujoco.mj_step(self.model, self.data, nstep=int(n))

    def joint_positions(self) -> np.ndarray:
        """A new array each call (callers keep them); a strided copy when the commanded
        joints sit evenly spaced in `qpos`, else `take` (both cheaper than indexing)."""
        if self._read is not None:
            return self._qpos[self._read].copy()
        return self._qpos.take(self._commanded_qadr)

    def render(self, camera: Camera, width: int, height: int,
               scene: Scene | None = None) -> np.ndarray:
        scene = scene or Scene()
        key = (int(width), int(height))
        if key not in self._renderers:
            self.model.vis.global_.offwidth = max(self.model.vis.global_.offwidth, key[0])
            self.model.vis.global_.offheight = max(self.model.vis.global_.offheight, key[1])
            self._renderers[key] = mujoco.Renderer(self.model, height=key[1], width=key[0])
        renderer = self._renderers[key]
        direction = -np.asarray(scene.light_direction, dtype=float)
        direction = direction / np.linalg.norm(direction)
        # the light hangs on the world body: set its world direction too, since
        # `light_xdir` is only recomputed at the next physics step
        self.model.light_dir[0] = direction
        self.data.light_xdir[0] = direction
        self.model.light_diffuse[0] = [scene.light_intensity] * 3
        # a floor of ambient light keeps every robot pixel off pure black (see below)
        self.model.light_ambient[0] = [max(scene.ambient, 0.05)] * 3
        self.model.light_specular[0] = [0.15] * 3
        self.model.vis.global_.fovy = camera.fovy
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = camera.target
        cam.distance = camera.distance
        cam.azimuth = camera.azimuth
        cam.elevation = camera.elevation
        renderer.update_scene(self.data, cam)
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = 0
        rgb = renderer.render()
        # nothing but the robot is drawn and the clear colour is black: paint it over
        background = np.all(rgb == 0, axis=2)
        rgb[background] = np.round(np.asarray(scene.background) * 255).astype(np.uint8)
        return rgb

    def close(self) -> None:
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()
        self.model = self.data = None
        self.robot = None
        self._shape = None


def _as_slice(index: np.ndarray) -> slice | None:
    """`index` as an equivalent slice when it steps evenly upward, else None."""
    if len(index) == 0:
        return None
    stride = int(index[1] - index[0]) if len(index) > 1 else 1
    if stride < 1 or not np.array_equal(index, index[0] + stride * np.arange(len(index))):
        return None
    return slice(int(index[0]), int(index[-1]) + 1, stride)
