"""The PyBullet engine: a REPY-module robot as a ``RobotInterface``.

One DIRECT-mode physics client per robot (so one per process in normal use, and no
shared GUI server); fixed step and solver settings from ``SimSettings`` (measured in
``docs/performance.md``), bolted halves merged into one body where that is exact,
self-collision between non-adjacent bodies, ground friction from the settings.

Servo model: PyBullet's joint motor in position mode solves, inside the constraint
solver, for the joint speed ``kp/dt * error + (1 - kd) * speed`` limited by
``maxVelocity`` and the force limit (checked in ``tests/sim/test_bullet.py``). With
``kd = 1`` and ``kp = gain * dt`` that is exactly the original P-loop (speed =
8.3 · error, clamped to the no-load speed, torque at most the stall torque), with no
Python work per physics step.
"""

from __future__ import annotations

import ctypes
import os
import sys
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hormodular.controller import RobotInterface
from hormodular.sim.assembly import Assembly
from hormodular.sim.merging import merging_is_exact
from hormodular.sim.perturb import World
from hormodular.sim.recorder import SteppedEpisode
from hormodular.sim.settings import SimSettings
from hormodular.sim.urdf import urdf_text, write_meshes

if TYPE_CHECKING:
    from hormodular.robots import Robot
    from hormodular.sim.geometry import PcbChoice, ServoChoice

_URDF_CACHE: dict[str, Path] = {}
_LIBC = ctypes.CDLL(None)


@contextmanager
def quiet_stdout(*, stderr: bool = False) -> Iterator[None]:
    """Silence C-level writes to stdout (keeps ``--json`` output clean), and stderr too."""
    sys.stdout.flush()
    sys.stderr.flush()
    fds = (1, 2) if stderr else (1,)
    saved = [os.dup(fd) for fd in fds]
    try:
        with open(os.devnull, "wb") as null:
            for fd in fds:
                os.dup2(null.fileno(), fd)
            try:
                yield
            finally:
                _LIBC.fflush(None)  # C stdio buffers flush into /dev/null, not later
    finally:
        for fd, copy in zip(fds, saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)


_URDF_DIR: tempfile.TemporaryDirectory[str] | None = None


def cached_urdf(assembly: Assembly, *, collision: str = "pieces", merged: bool = False) -> Path:
    """Write the assembly's URDF (and meshes) once per process into a temporary folder."""
    global _URDF_DIR
    text = urdf_text(assembly, collision=collision, merged=merged)
    if text not in _URDF_CACHE:
        if _URDF_DIR is None:
            _URDF_DIR = tempfile.TemporaryDirectory(prefix="hormodular-urdf-")
        folder = Path(_URDF_DIR.name) / assembly.geometry.servo_name
        write_meshes(assembly.geometry, folder)
        path = folder / f"{assembly.name}-{len(_URDF_CACHE)}.urdf"
        path.write_text(text, encoding="utf-8")
        _URDF_CACHE[text] = path
    return _URDF_CACHE[text]


def import_pybullet():
    """Import pybullet without its build banner (this build writes it to stderr)."""
    if "pybullet" not in sys.modules:
        with quiet_stdout(stderr=True):
            import pybullet  # noqa: F401
    return sys.modules["pybullet"]


@contextmanager
def scratch_body(urdf_path: Path) -> Iterator[tuple[Any, int, int]]:
    """``(pybullet, client, body)``: the URDF loaded with a fixed base in its own client.

    For geometric checks (no stepping); the client is disconnected afterwards.
    """
    p = import_pybullet()
    with quiet_stdout():
        client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(
            str(urdf_path),
            flags=p.URDF_USE_INERTIA_FROM_FILE,
            useFixedBase=True,
            physicsClientId=client,
        )
        yield p, client, body
    finally:
        p.disconnect(client)


def empty_world(p: Any, client: int | None, settings: SimSettings) -> int:
    """Reset ``client`` to gravity, ``settings``' physics and a ground plane; its body id."""
    p.resetSimulation(physicsClientId=client)
    p.setPhysicsEngineParameter(
        fixedTimeStep=settings.time_step_s,
        numSolverIterations=settings.solver_iterations,
        solverResidualThreshold=settings.solver_residual_threshold,
        numSubSteps=0,
        deterministicOverlappingPairs=1,
        # Pyramid friction: measured ~1.5x faster than the cone, same gait speeds
        # within the fidelity check (docs/performance.md).
        enableConeFriction=0,
        contactBreakingThreshold=settings.contact_breaking_threshold_m,
        physicsClientId=client,
    )
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    ground = p.createMultiBody(0, plane, physicsClientId=client)
    p.changeDynamics(ground, -1, lateralFriction=settings.friction, physicsClientId=client)
    return ground


class SimulatedRobot(SteppedEpisode, RobotInterface):
    """A robot of REPY modules simulated in PyBullet.

    Angles at the interface are degrees (0 = straight, limits ±90), time in s, distance
    in m. ``start()``/``reset()`` rebuild the world with the robot at its settled rest pose (dropped
    from ``settings.drop_height_m`` and left ``settings.settle_s`` with joints at 0) and
    restart the clock; the travelled distance is the XY distance of the centre of mass
    from that pose. Not thread-safe; one instance owns one physics client.

    Args:
        robot: a ``hormodular.robots.Robot``.
        servo: built-in servo name or a ``hormodular.cad.Servo``.
        settings: physics settings (fast defaults).
        pcb: control board (default: the CAD's choice for the servo).
        with_visuals: load the print meshes too (needed only for rendering).
        world: a perturbed world (``hormodular.sim.perturb``): its friction, deadband,
            servo limits, gravity and mass scale are simulated here; latency,
            calibration and IMU noise are the ``PerturbedInterface``'s job.
    """

    engine = "bullet"

    def __init__(
        self,
        robot: Robot,
        *,
        servo: ServoChoice = "futaba3003s",
        settings: SimSettings | None = None,
        pcb: PcbChoice | None = None,
        with_visuals: bool = False,
        world: World | None = None,
    ):
        pybullet = import_pybullet()
        self.world = (world or World()).validated()
        self._set_up(robot, servo, self.world.applied_settings(settings or SimSettings()), pcb)
        self.servo = self.world.applied_servo(self.servo)
        self._p = pybullet
        with quiet_stdout():  # pybullet prints its build banner on connect
            self._client: int | None = pybullet.connect(pybullet.DIRECT)
        self._with_visuals = with_visuals
        self._dt = self.settings.time_step_s
        self._steps = 0
        self._targets = [0.0] * self.joint_count
        # Chosen once: every reset loads the same file. Bolted halves are one body when
        # the pairs that stops checking were swept over their hinge's range and never
        # touch (hormodular.sim.merging). Merged in our own URDF: PyBullet's
        # URDF_MERGE_FIXED_LINKS sums the masses but leaves the merged centre of mass
        # off by up to 1.4 mm (measured on the tripod).
        collision = self.settings.collision
        self._urdf = cached_urdf(self.assembly, collision=collision)
        self.merged = self.settings.merge_fixed_links and merging_is_exact(
            self.assembly, self._urdf
        )
        if self.merged:
            self._urdf = cached_urdf(self.assembly, collision=collision, merged=True)
        self.reset()

    # ----------------------------------------------------------------- set-up
    def _load(self) -> None:
        """Empty world, ground, robot dropped and settled with joints at 0."""
        p, cid, s = self._p, self._client, self.settings
        self._ground = empty_world(p, cid, s)
        p.setGravity(*self.world.gravity_m_s2(), physicsClientId=cid)
        flags = (
            p.URDF_USE_INERTIA_FROM_FILE
            | p.URDF_USE_SELF_COLLISION
            | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        )
        if not self._with_visuals:
            flags |= p.URDF_IGNORE_VISUAL_SHAPES
        lowest = float(self.assembly.collision_vertices_world()[:, 2].min())
        dx, dy, yaw = s.drop_jitter()
        # The URDF's root frame is the root body's hinge point of the assembly.
        root = self.assembly.body_origin(self.assembly.root)
        with quiet_stdout():  # PyBullet may print URDF warnings on C stdout
            self._body = p.loadURDF(
                str(self._urdf),
                basePosition=(root + np.array([dx, dy, s.drop_height_m - lowest])).tolist(),
                baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]),
                flags=flags,
                physicsClientId=cid,
            )
        if self._with_visuals:
            self._add_floor_tiles()
        self._joint_ids = self._find_joints()
        links = list(range(p.getNumJoints(self._body, physicsClientId=cid)))
        self._links = links
        if self.world.mass_scale != 1.0:
            self._scale_masses(self.world.mass_scale)
        self._masses = np.array(
            [p.getDynamicsInfo(self._body, i, physicsClientId=cid)[0] for i in [-1, *links]]
        )
        for i in [-1, *links]:
            # Bullet multiplies the two friction coefficients: robot 1 x ground = setting.
            p.changeDynamics(self._body, i, lateralFriction=1.0, physicsClientId=cid)
        self._set_speed_limits()
        self._apply_targets([0.0] * self.joint_count)
        self._step(round(s.settle_s / s.time_step_s))

    def _scale_masses(self, scale: float) -> None:
        """Every body's mass and inertia times ``scale`` (a world's mass error)."""
        p, cid = self._p, self._client
        for i in [-1, *self._links]:
            info = p.getDynamicsInfo(self._body, i, physicsClientId=cid)
            p.changeDynamics(
                self._body,
                i,
                mass=info[0] * scale,
                localInertiaDiagonal=[v * scale for v in info[2]],
                physicsClientId=cid,
            )

    def _find_joints(self) -> list[int]:
        p, cid = self._p, self._client
        by_name = {}
        for j in range(p.getNumJoints(self._body, physicsClientId=cid)):
            info = p.getJointInfo(self._body, j, physicsClientId=cid)
            by_name[info[1].decode()] = j
        try:
            return [by_name[f"joint{i}"] for i in range(self.joint_count)]
        except KeyError as missing:  # a bug in the URDF writer, not user input
            raise RuntimeError(f"URDF lost hinge {missing}") from None

    # -------------------------------------------------------- RobotInterface
    def start(self) -> None:
        """Begin an episode at the settled rest pose (same as :meth:`reset`)."""
        self.reset()

    def stop(self) -> None:
        """End the episode (the world stays loaded until :meth:`close`)."""

    def reset(self) -> None:
        """Rebuild the world, drop and settle the robot; clock 0, empty trajectory.

        A full rebuild rather than ``restoreState``: restored worlds keep the previous
        episode's contact caches, and the same gait then gives slightly different
        numbers. Rebuilding makes every episode bit-for-bit repeatable.
        """
        self._load()
        self._apply_targets([0.0] * self.joint_count)
        self._begin_episode()

    def base_pose(self) -> tuple[list[float], list[float]]:
        """World pose of the root link's frame (its hinge point): ``(xyz m, xyzw)``.

        PyBullet reports the base's inertial frame; the link frame sits at minus the
        URDF's inertial offset (no rotation) from it.
        """
        p, cid = self._p, self._client
        position, orientation = p.getBasePositionAndOrientation(self._body, physicsClientId=cid)
        local = p.getDynamicsInfo(self._body, -1, physicsClientId=cid)[3:5]
        inverse = p.invertTransform(local[0], local[1])
        frame = p.multiplyTransforms(position, orientation, inverse[0], inverse[1])
        return [float(v) for v in frame[0]], [float(v) for v in frame[1]]

    # --------------------------------------------------------------- helpers
    def centre_of_mass(self) -> np.ndarray:
        """(3,) float world centre of mass (m)."""
        p, cid = self._p, self._client
        base = p.getBasePositionAndOrientation(self._body, physicsClientId=cid)[0]
        points = [base]
        if self._links:
            states = p.getLinkStates(self._body, self._links, physicsClientId=cid)
            points.extend(state[0] for state in states)
        return self._masses @ np.asarray(points, float) / float(self._masses.sum())

    def close(self) -> None:
        """Disconnect the physics client."""
        client, self._client = self._client, None
        if client is not None and self._p.isConnected(client):
            self._p.disconnect(client)

    def __del__(self) -> None:  # pragma: no cover - best effort at interpreter exit
        try:
            self.close()
        except Exception:
            pass

    @property
    def client(self) -> int:
        """The PyBullet client id (for rendering and tests)."""
        if self._client is None:
            raise RuntimeError("simulated robot is closed")
        return self._client

    @property
    def body(self) -> int:
        """The robot's PyBullet body id."""
        return self._body

    def render_frame(self, width: int, height: int) -> np.ndarray:
        """(height, width, 3) uint8 picture, camera following the centre of mass."""
        p, cid = self._p, self._client
        com = self.centre_of_mass()
        vertices = self.assembly.collision_vertices_world()
        extent = float(np.ptp(vertices[:, :2], axis=0).max())
        view = p.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=[float(com[0]), float(com[1]), 0.02],
            distance=max(0.35, 1.5 * extent),
            yaw=35.0,
            pitch=-30.0,
            roll=0.0,
            upAxisIndex=2,
            physicsClientId=cid,
        )
        projection = p.computeProjectionMatrixFOV(
            fov=50.0, aspect=width / height, nearVal=0.02, farVal=10.0, physicsClientId=cid
        )
        image = p.getCameraImage(
            width,
            height,
            view,
            projection,
            renderer=p.ER_TINY_RENDERER,
            lightDirection=[0.4, -0.6, 1.0],
            shadow=0,
            physicsClientId=cid,
        )[2]
        return np.asarray(image, np.uint8).reshape(height, width, 4)[:, :, :3].copy()

    def _add_floor_tiles(self) -> None:
        """A visual checkerboard (10 cm tiles, 3 x 3 m) so motion shows; no physics."""
        p, cid = self._p, self._client
        for shade, rgba in ((0, [0.85, 0.86, 0.82, 1]), (1, [0.55, 0.60, 0.55, 1])):
            vertices: list[list[float]] = []
            indices: list[int] = []
            for i in range(-15, 15):
                for j in range(-15, 15):
                    if (i + j) % 2 != shade:
                        continue
                    x, y, base = 0.1 * i, 0.1 * j, len(vertices)
                    vertices += [
                        [x, y, 0.0],
                        [x + 0.1, y, 0.0],
                        [x + 0.1, y + 0.1, 0.0],
                        [x, y + 0.1, 0.0],
                    ]
                    indices += [base, base + 1, base + 2, base, base + 2, base + 3]
            shape = p.createVisualShape(
                p.GEOM_MESH,
                vertices=vertices,
                indices=indices,
                rgbaColor=rgba,
                physicsClientId=cid,
            )
            p.createMultiBody(0, -1, shape, basePosition=[0, 0, 0.0002], physicsClientId=cid)

    def _measured_rad(self) -> list[float]:
        states = self._p.getJointStates(self._body, self._joint_ids, physicsClientId=self._client)
        return [state[0] for state in states]

    def _apply_targets(self, targets_rad: Sequence[float]) -> None:
        """All servo targets in one call (the speed clamp was set once at load)."""
        p, dt, n = self._p, self.settings.time_step_s, self.joint_count
        self._targets = list(targets_rad)
        p.setJointMotorControlArray(
            self._body,
            self._joint_ids,
            p.POSITION_CONTROL,
            targetPositions=self._targets,
            targetVelocities=[0.0] * n,
            forces=[self.servo.stall_torque_nm] * n,
            positionGains=[self.servo.p_gain * dt] * n,
            velocityGains=[1.0] * n,
            physicsClientId=self._client,
        )

    def _set_speed_limits(self) -> None:
        """The no-load speed clamp; the motor keeps it across later array commands."""
        p, dt = self._p, self.settings.time_step_s
        for joint in self._joint_ids:
            p.setJointMotorControl2(
                self._body,
                joint,
                p.POSITION_CONTROL,
                targetPosition=0.0,
                targetVelocity=0.0,
                positionGain=self.servo.p_gain * dt,
                velocityGain=1.0,
                force=self.servo.stall_torque_nm,
                maxVelocity=self.servo.no_load_speed_rad_s,
                physicsClientId=self._client,
            )

    def _step(self, count: int) -> None:
        p, cid = self._p, self._client
        for _ in range(count):
            p.stepSimulation(physicsClientId=cid)
        self._steps += count
