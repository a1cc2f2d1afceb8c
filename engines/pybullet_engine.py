"""PyBullet backend: the robot's URDF loaded in DIRECT mode with a fixed base, the
engine's own `POSITION_CONTROL` servo, and the software tiny renderer."""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from engines.base import TIMESTEP, EngineBase, Scene
from robots.description import Camera, Robot

# POSITION_CONTROL's gains act inside the constraint solver, not as N·m/rad, so they
# are set once here (tuned so both engines track the same trajectories equally well).
# The description's joint damping is *not* passed on: PyBullet applies joint damping
# explicitly, which blows up on light finger links (d·dt/I ≫ 1); the servo's velocity
# gain damps implicitly instead, as MuJoCo's implicitfast integrator does.
POSITION_GAIN = 0.35
VELOCITY_GAIN = 1.0
SOLVER_ITERATIONS = 20


class _DirectClient(BulletClient):
    """A DIRECT-mode `BulletClient`. The stock one passes `options=""` to `connect`,
    which makes PyBullet print `argv[0]=` on stdout — and `hri --json` promises stdout
    holds exactly one JSON object."""

    def __init__(self) -> None:
        self._shapes = {}
        self._pid = os.getpid()
        self._client = pybullet.connect(pybullet.DIRECT)


class PybulletEngine(EngineBase):
    name = "pybullet"

    def __init__(self) -> None:
        super().__init__()
        self._client: _DirectClient | None = None

    def load(self, robot: Robot) -> None:
        self.close()
        client = _DirectClient()
        client.setGravity(0.0, 0.0, -9.81)
        client.setTimeStep(TIMESTEP)
        # 20 solver iterations (default 50) track as well here, at 2-3x the speed
        client.setPhysicsEngineParameter(numSolverIterations=SOLVER_ITERATIONS)
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix=f"hri-{robot.name}-")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(robot.to_urdf())
            body = client.loadURDF(path, useFixedBase=True,
                                   flags=pybullet.URDF_USE_INERTIA_FROM_FILE)
        finally:
            os.unlink(path)
        index = {client.getJointInfo(body, i)[1].decode(): i
                 for i in range(client.getNumJoints(body))}
        self._client, self._body = client, body
        self._prepare(robot)
        self._joints = [index[n] for n in robot.all_joint_names]
        self._forces = [j.effort for j in robot.joints]
        n = len(self._joints)
        self._gains = ([0.0] * n, [POSITION_GAIN] * n, [VELOCITY_GAIN] * n)
        for joint, j in zip(robot.joints, self._joints, strict=True):
            client.changeDynamics(body, j, linearDamping=0.0, angularDamping=0.0,
                                  jointDamping=0.0, jointLowerLimit=joint.lower,
                                  jointUpperLimit=joint.upper)
        self.reset()

    def reset(self, q: np.ndarray | None = None) -> None:
        robot = self._robot()
        q = robot.pose("neutral") if q is None else q
        full = self._checked_targets(q)
        for j, value in zip(self._joints, full, strict=True):
            self._client.resetJointState(self._body, j, float(value), 0.0)
        self._command(full)

    def _command(self, full: np.ndarray) -> None:
        velocities, kp, kd = self._gains
        self._client.setJointMotorControlArray(
            self._body, self._joints, pybullet.POSITION_CONTROL,
            targetPositions=full.tolist(), targetVelocities=velocities,
            positionGains=kp, velocityGains=kd, forces=self._forces)

    def set_targets(self, q: np.ndarray) -> None:
        self._command(self._checked_targets(q))

    def step(self, n: int = 1) -> None:
        for _ in range(int(n)):
            self._client.stepSimulation()

    def joint_positions(self) -> np.ndarray:
        states = self._client.getJointStates(self._body, self._joints)
        return np.array([s[0] for s in states])[self._commanded]

    def render(self, camera: Camera, width: int, height: int,
               scene: Scene | None = None) -> np.ndarray:
        scene = scene or Scene()
        view = self._client.computeViewMatrix(
            cameraEyePosition=camera.eye().tolist(), cameraTargetPosition=list(camera.target),
            cameraUpVector=[0.0, 0.0, 1.0])
        proj = self._client.computeProjectionMatrixFOV(
            fov=camera.fovy, aspect=width / height, nearVal=0.02, farVal=20.0)
        _, _, rgba, _, seg = self._client.getCameraImage(
            int(width), int(height), view, proj, renderer=pybullet.ER_TINY_RENDERER,
            shadow=0, lightDirection=list(scene.light_direction), lightColor=[1.0, 1.0, 1.0],
            lightAmbientCoeff=scene.ambient, lightDiffuseCoeff=scene.light_intensity,
            lightSpecularCoeff=0.1)
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()
        background = np.asarray(seg).reshape(height, width) < 0
        rgb[background] = np.round(np.asarray(scene.background) * 255).astype(np.uint8)
        return rgb

    def close(self) -> None:
        if self._client is not None:
            self._client.disconnect()
        self._client = None
        self.robot = None
