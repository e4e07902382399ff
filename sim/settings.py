"""Physics settings shared by the engines."""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import Annotated, Any, Literal

from pydantic import Field

from hormodular.inputs import Flag, Integer, NonNegative, Positive, validate
from hormodular.sim.errors import SimError


@dataclass(frozen=True)
class SimSettings:
    """How an episode is simulated. SI units.

    The defaults are the *fast* settings; :meth:`accurate` is the reference of the
    fidelity check. Why each default is what it is, with the measurements, is in
    docs/performance.md ("Why the defaults").

    Attributes:
        time_step_s: fixed PyBullet step (s), at most 1/240.
        planar_time_step_s: fixed pymunk step (s) of the planar engine, at most 1/50.
        planar_solver_iterations: pymunk solver iterations per step.
        solver_iterations: constraint-solver iterations per step.
        solver_residual_threshold: the solver stops iterating once no constraint's
            velocity correction exceeds this (m/s; PyBullet's default 1e-7).
        friction: Coulomb friction coefficient between robot and ground.
        drop_height_m: gap between the robot's lowest point and the ground at release.
        settle_s: time the robot is left to settle (joints at 0) before timing starts.
        trajectory_rate_hz: how often the centre of mass is recorded.
        servo_p_gain: servo P-gain (1/s): commanded joint speed = gain * error, clamped
            to the servo's no-load speed (8.3 in the original OpenMR servo controller).
        servo_deadband_deg: errors smaller than this are not corrected (0 = off).
        merge_fixed_links: merge the bolted halves of neighbouring modules into one body
            (PyBullet only), where a sweep of every hinge proves the link pairs a merged
            body stops checking never touch (``hormodular.sim.merging``).
        collision: ``"pieces"`` (the CAD's convex pieces, as in the URDF files) or
            ``"hull"`` (one convex hull per half).
        contact_breaking_threshold_m: contact points farther apart than this are dropped
            (PyBullet's default 0.02 m).
        mujoco_time_step_s: fixed MuJoCo step (s; the implicitfast integrator).
        mujoco_iterations: MuJoCo constraint-solver (Newton) iterations per step, at most.
        mujoco_tolerance: MuJoCo's solver stops once the cost improves by less than this.
        mujoco_cone: MuJoCo's friction cone: ``"elliptic"`` (Coulomb's, the same in
            every direction) or ``"pyramidal"`` (four edges along the world's X and Y
            axes, so a gait's speed depends on its heading).
        mujoco_impratio: MuJoCo's ratio of friction to normal constraint impedance
            (elliptic cone only): above 1, friction holds with less creep.
        mujoco_noslip_iterations: MuJoCo's extra no-slip iterations (0 = off).
        seed: when set, the drop pose is jittered (±1 mm, ±1° about Z) with
            ``numpy.random.default_rng(seed)``; ``None`` drops the robot exactly. With
            MuJoCo's elliptic cone that is a symmetry of the world: the speed is the same.
    """

    time_step_s: Annotated[Positive, Field(le=1.0 / 240.0 + 1e-12)] = 1.0 / 250.0
    planar_time_step_s: Annotated[Positive, Field(le=1.0 / 50.0 + 1e-12)] = 1.0 / 50.0
    planar_solver_iterations: Annotated[Integer, Field(ge=1)] = 30
    solver_iterations: Annotated[Integer, Field(ge=1)] = 100
    solver_residual_threshold: Annotated[Positive, Field(le=0.01)] = 1e-4
    friction: NonNegative = 0.5
    drop_height_m: NonNegative = 0.005
    settle_s: NonNegative = 1.0
    trajectory_rate_hz: Positive = 10.0
    servo_p_gain: Positive = 8.3
    servo_deadband_deg: NonNegative = 0.0
    merge_fixed_links: Flag = True
    collision: Literal["pieces", "hull"] = "pieces"
    contact_breaking_threshold_m: Annotated[Positive, Field(le=0.1)] = 0.002
    mujoco_time_step_s: Annotated[Positive, Field(le=0.01)] = 0.004
    mujoco_iterations: Annotated[Integer, Field(ge=1)] = 100
    mujoco_tolerance: Annotated[NonNegative, Field(le=0.01)] = 1e-8
    mujoco_cone: Literal["pyramidal", "elliptic"] = "elliptic"
    mujoco_impratio: Annotated[Positive, Field(ge=1.0, le=1000.0)] = 1.0
    mujoco_noslip_iterations: Annotated[Integer, Field(ge=0)] = 0
    seed: Annotated[Integer, Field(ge=0, lt=2**32)] | None = None

    def drop_jitter(self) -> tuple[float, float, float]:
        """``(dx_m, dy_m, yaw_rad)`` added to the drop pose (zeros without a seed)."""
        if self.seed is None:
            return (0.0, 0.0, 0.0)
        import numpy as np

        rng = np.random.default_rng(self.seed)
        dx, dy = rng.uniform(-1e-3, 1e-3, size=2)
        yaw = rng.uniform(-1.0, 1.0) * np.pi / 180.0
        return (float(dx), float(dy), float(yaw))

    @classmethod
    def accurate(cls, **changes: Any) -> SimSettings:
        """High-accuracy reference: 1 kHz, 100 iterations, PyBullet's contact threshold.

        MuJoCo: 1 kHz, 100 iterations to a 1e-10 tolerance (the same model otherwise).
        """
        return replace(
            cls(
                time_step_s=1.0 / 1000.0,
                solver_iterations=100,
                solver_residual_threshold=1e-7,
                planar_solver_iterations=100,
                merge_fixed_links=False,
                collision="pieces",
                contact_breaking_threshold_m=0.02,
                mujoco_time_step_s=1.0 / 1000.0,
                mujoco_iterations=100,
                mujoco_tolerance=1e-10,
            ),
            **changes,
        )

    def validated(self) -> SimSettings:
        """Return self, or raise :class:`SimError` naming every field out of its range.

        The ranges are the ones declared on the fields (checked by pydantic through
        :func:`hormodular.inputs.validate`).
        """
        validate(SimSettings, asdict(self), source="SimSettings", error=SimError)
        return self
