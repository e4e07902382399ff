"""The MuJoCo engine: a REPY-module robot as a ``RobotInterface``, built from the assembly.

The model is the MJCF of :mod:`hormodular.sim.mjcf` (the CAD's convex pieces and mass
properties, one body per bolted group, self-collision between non-adjacent bodies, the
servo as a stiff velocity loop limited to the stall torque), compiled in memory with
the meshes passed as assets. The same drop, settle, trajectory and distance as the
PyBullet engine (:class:`hormodular.sim.recorder.SteppedEpisode`). Deterministic:
``reset()`` rebuilds the state from the compiled model.

Servo: the actuator follows ``gain * (ctrl - angle)``. While every joint's error is
within ``no-load speed / gain`` the target is ``ctrl`` and MuJoCo steps a whole stretch
in one ``mj_step`` call (with the target fixed the error only shrinks, so the clamp
stays idle); otherwise the engine steps one at a time with ``ctrl = angle +
clip(error)``, the commanded speed clamped to the no-load speed exactly.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from hormodular.controller import RobotInterface
from hormodular.sim.bullet import cached_urdf
from hormodular.sim.errors import SimError
from hormodular.sim.merging import merging_is_exact
from hormodular.sim.mjcf import ROOT_JOINT, MjcfPhysics, mesh_assets, mjcf_text
from hormodular.sim.recorder import SteppedEpisode
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    from hormodular.robots import Robot
    from hormodular.sim.geometry import PcbChoice, ServoChoice


def import_mujoco():
    """Import mujoco; headless rendering goes through EGL unless the user chose."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    import mujoco  # here, not at the top: MUJOCO_GL must be set before the import

    return mujoco


class MujocoRobot(SteppedEpisode, RobotInterface):
    """A robot of REPY modules simulated in MuJoCo.

    Angles at the interface are degrees (0 = straight, limits ±90), time in s, distance
    in m, as :class:`hormodular.sim.bullet.SimulatedRobot`. ``start()``/``reset()``
    restore the compiled model's initial state, drop the robot from
    ``settings.drop_height_m`` and let it settle ``settings.settle_s`` with joints at 0;
    the travelled distance is the XY distance of the centre of mass from that pose. Not
    thread-safe; one instance owns one ``MjModel``/``MjData`` pair.

    Args:
        robot: a ``hormodular.robots.Robot``.
        servo: built-in servo name or a ``hormodular.cad.Servo``.
        settings: physics settings (the ``mujoco_*`` fields, friction, drop, servo).
        pcb: control board (default: the CAD's choice for the servo).
        with_visuals: add the print meshes (needed only for rendering).
    """

    engine = "mujoco"

    def __init__(
        self,
        robot: Robot,
        *,
        servo: ServoChoice = "futaba3003s",
        settings: SimSettings | None = None,
        pcb: PcbChoice | None = None,
        with_visuals: bool = False,
    ):
        mujoco = import_mujoco()
        self._mj = mujoco
        geometry = self._set_up(robot, servo, settings, pcb)
        # One body per bolted group always; the pairs that skips get explicit contacts
        # unless the sweep proves they never touch (hormodular.sim.merging).
        self.merged = merging_is_exact(self.assembly, cached_urdf(self.assembly))
        self.mjcf = mjcf_text(
            self.assembly,
            MjcfPhysics.from_settings(self.settings),
            exact_merge=self.merged,
            with_visuals=with_visuals,
        )
        self.model = mujoco.MjModel.from_xml_string(
            self.mjcf, mesh_assets(geometry, with_visuals=with_visuals)
        )
        self.data = mujoco.MjData(self.model)
        model = self.model
        joints = [
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"joint{i}")
            for i in range(self.joint_count)
        ]
        self._qpos = np.array([model.jnt_qposadr[j] for j in joints], int)
        self._qvel = np.array([model.jnt_dofadr[j] for j in joints], int)
        # Actuator k drives hinge coordinate 7 + k (mjcf writes them in that order):
        # the servo loop then works on views of qpos and ctrl, no gathering per step.
        self._order = self._qpos - 7
        if sorted(self._order.tolist()) != list(range(self.joint_count)) or any(
            model.actuator_trnid[k, 0] != joints[i] for i, k in enumerate(self._order)
        ):
            raise RuntimeError("MJCF actuators are not in hinge order")  # a writer bug
        self._hinges = self.data.qpos[7:]
        self._error = np.zeros(self.joint_count)
        self._clipped = np.zeros(self.joint_count)
        self._root_body = int(
            model.jnt_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, ROOT_JOINT)]
        )
        self._lowest = float(self.assembly.collision_vertices_world()[:, 2].min())
        self._dt = float(model.opt.timestep)
        self._targets = np.zeros(self.joint_count)
        #: Largest error whose commanded speed is within the no-load speed (rad).
        self._clip_rad = self.servo.no_load_speed_rad_s / self.servo.p_gain
        self._steps = 0
        self._renderer: Any = None  # a mujoco.Renderer once a frame is drawn
        self.reset()

    # -------------------------------------------------------- RobotInterface
    def start(self) -> None:
        """Begin an episode at the settled rest pose (same as :meth:`reset`)."""
        self.reset()

    def stop(self) -> None:
        """End the episode (the model stays loaded)."""

    def reset(self) -> None:
        """Initial state, robot dropped and settled with joints at 0; clock 0."""
        mj, model, data, s = self._mj, self.model, self.data, self.settings
        mj.mj_resetData(model, data)
        dx, dy, yaw = s.drop_jitter()
        root = self.assembly.body_origin(self.assembly.root)
        data.qpos[0:3] = root + np.array([dx, dy, s.drop_height_m - self._lowest])
        data.qpos[3:7] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        self._apply_targets(np.zeros(self.joint_count))
        mj.mj_forward(model, data)
        self._step(round(s.settle_s / self._dt))
        self._begin_episode()

    def _measured_rad(self) -> list[float]:
        return self.data.qpos[self._qpos].tolist()

    def base_pose(self) -> tuple[list[float], list[float]]:
        """World pose of the root body's frame (its hinge point): ``(xyz m, xyzw)``.

        The free joint's coordinates are that frame's pose (MuJoCo stores the quaternion
        as wxyz; the interface speaks xyzw).
        """
        x, y, z, w, qx, qy, qz = (float(v) for v in self.data.qpos[0:7])
        return [x, y, z], [qx, qy, qz, w]

    # --------------------------------------------------------------- helpers
    def centre_of_mass(self) -> np.ndarray:
        """(3,) float world centre of mass (m) of the current state."""
        # mj_step leaves the position-dependent fields at the state before its last
        # integration; recompute them for the state the clock shows.
        self._mj.mj_kinematics(self.model, self.data)
        self._mj.mj_comPos(self.model, self.data)
        return self.data.subtree_com[self._root_body].copy()

    def joint_speeds(self) -> list[float]:
        """Joint speeds (rad/s), index = module."""
        return self.data.qvel[self._qvel].tolist()

    def close(self) -> None:
        """Release the renderer (the model and data are freed with the object)."""
        renderer, self._renderer = self._renderer, None
        if renderer is not None:
            renderer.close()

    def render_frame(self, width: int, height: int) -> np.ndarray:
        """(height, width, 3) uint8 picture, camera following the centre of mass."""
        mj = self._mj
        if self._renderer is None or (self._renderer.width, self._renderer.height) != (
            width,
            height,
        ):
            self.close()
            try:
                self._renderer = mj.Renderer(self.model, height, width)
            except mj.FatalError as error:  # mujoco imported before MUJOCO_GL was set
                raise SimError(
                    f"MuJoCo cannot render here ({error}); set MUJOCO_GL=egl before "
                    "mujoco is first imported",
                    field="MUJOCO_GL",
                ) from None
        com = self.centre_of_mass()
        vertices = self.assembly.collision_vertices_world()
        extent = float(np.ptp(vertices[:, :2], axis=0).max())
        camera = mj.MjvCamera()
        camera.lookat[:] = [float(com[0]), float(com[1]), 0.02]
        camera.distance = max(0.35, 1.5 * extent)
        camera.azimuth, camera.elevation = 125.0, -30.0
        self._renderer.update_scene(self.data, camera)
        return np.asarray(self._renderer.render(), np.uint8).copy()

    def _apply_targets(self, targets_rad: Sequence[float] | np.ndarray) -> None:
        """All servo targets (radians, index = module) at once, as the replay sets them."""
        self._targets = np.empty(self.joint_count)
        self._targets[self._order] = targets_rad

    def _step(self, count: int) -> None:
        """``count`` physics steps with the servo model (see the module docstring)."""
        mj, model, data, clip = self._mj, self.model, self.data, self._clip_rad
        targets, angles, ctrl = self._targets, self._hinges, data.ctrl
        error, clipped, left = self._error, self._clipped, count
        while left > 0:
            np.subtract(targets, angles, out=error)
            np.minimum(error, clip, out=clipped)
            np.maximum(clipped, -clip, out=clipped)
            if np.array_equal(error, clipped):
                ctrl[:] = targets
                mj.mj_step(model, data, nstep=left)
                break
            np.add(angles, clipped, out=ctrl)
            mj.mj_step(model, data)
            left -= 1
        self._steps += count
