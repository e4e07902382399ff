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

    The defaults are the *fast* settings measured in ``docs/performance.md``: a 4 ms
    step (1/250 s, inside PyBullet's 1/240 s; a 20 ms controller step is exactly 5
    physics steps), 100 solver iterations (at 4 ms, 30-70 left MultiDof-11-2's thesis
    gait 16-23 % fast; 100 iterations at 4 ms cost less than 30 at 2 ms), contact
    points kept up to 2 mm apart, and the bolted halves merged into one body where that
    is exact. :meth:`accurate` (1 kHz, 100 iterations run to PyBullet's 1e-7 residual,
    separate links, 2 cm contacts) is the reference of the fidelity check.

    Attributes:
        time_step_s: fixed PyBullet step (s), at most 1/240.
        planar_time_step_s: fixed pymunk step (s) of the planar engine, at most 1/50.
        planar_solver_iterations: pymunk solver iterations per step.
        solver_iterations: constraint-solver iterations per step.
        solver_residual_threshold: the solver stops iterating once no constraint's
            velocity correction exceeds this (m/s; PyBullet's default 1e-7). 1e-4 lets a
            robot at rest stop after a few iterations instead of all of them (3-5x
            faster lying still, as during the settle and for gaits that do not move)
            and passes the fidelity check (docs/performance.md).
        friction: Coulomb friction coefficient between robot and ground.
        drop_height_m: gap between the robot's lowest point and the ground at release.
        settle_s: time the robot is left to settle (joints at 0) before timing starts.
        trajectory_rate_hz: how often the centre of mass is recorded.
        servo_p_gain: servo P-gain (1/s): commanded joint speed = gain * error, clamped
            to the servo's no-load speed (8.3 in the original OpenMR servo controller).
        servo_deadband_deg: errors smaller than this are not corrected (0 = off).
        merge_fixed_links: merge the bolted halves of neighbouring modules into one body
            (PyBullet only): half the bodies, about twice the speed. Done only when a
            sweep of every hinge proves that the link pairs a merged body stops
            checking never touch (``hormodular.sim.merging``); otherwise the robot is
            simulated with separate links.
        collision: ``"pieces"`` (the CAD's convex pieces, as in the URDF files) or
            ``"hull"`` (one convex hull per half: fewer contacts, but it bulges into
            side-mounted neighbours; measured wrong for them, so not the default).
        contact_breaking_threshold_m: contact points farther apart than this are dropped
            (PyBullet's default 0.02 m keeps up to 2 cm-distant points as constraints:
            several times the contacts, slower for the same gait speeds). The value
            moved MultiDof-11-2's speeds at 4 ms by a few per cent; the iteration count
            is what decides the fidelity check (docs/performance.md).
        mujoco_time_step_s: fixed MuJoCo step (s; the implicitfast integrator). 4 ms
            agrees with 0.5-1 ms (docs/performance.md).
        mujoco_iterations: MuJoCo constraint-solver (Newton) iterations per step, at most.
        mujoco_tolerance: MuJoCo's solver stops once the cost improves by less than this.
            1e-8 gives the same speeds as 1e-10 and costs no more; 1e-6 (10 iterations)
            left MultiDof-11-2's 60/0/120 wave 34 % fast (docs/performance.md).
        mujoco_cone: MuJoCo's friction cone, ``"pyramidal"`` (as PyBullet's) or
            ``"elliptic"``.
        mujoco_noslip_iterations: MuJoCo's extra no-slip iterations (0 = off).
        seed: when set, the drop pose is jittered (±1 mm, ±1° about Z) with
            ``numpy.random.default_rng(seed)``; ``None`` drops the robot exactly.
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
    mujoco_cone: Literal["pyramidal", "elliptic"] = "pyramidal"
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
