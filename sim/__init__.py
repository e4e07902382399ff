"""hormodular.sim: simulation models from the CAD modules and the gait simulators.

``build_urdf`` / ``build_mjcf`` write a robot's URDF / MJCF; ``SimulatedRobot``
(PyBullet), ``MujocoRobot`` (MuJoCo) and ``PlanarRobot`` (pymunk, all-parallel hinge
robots) implement the controller's ``RobotInterface``;
``evaluate_gait`` runs one episode and returns an :class:`Episode`.

Names are loaded on first use, so ``import hormodular.sim`` stays cheap (no pybullet,
mujoco, pymunk or scipy until a simulator is made).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the names as the type checker sees them (loaded lazily at run time)
    from hormodular.sim.assembly import Assembly as Assembly
    from hormodular.sim.assembly import assemble as assemble
    from hormodular.sim.bullet import (
        SimulatedRobot as SimulatedRobot,
    )
    from hormodular.sim.episode import ENGINES as ENGINES
    from hormodular.sim.episode import Episode as Episode
    from hormodular.sim.episode import evaluate_gait as evaluate_gait
    from hormodular.sim.episode import simulated_robot as simulated_robot
    from hormodular.sim.errors import (
        SimError as SimError,
    )
    from hormodular.sim.gaits import default_gait as default_gait
    from hormodular.sim.gaits import wave_gait as wave_gait
    from hormodular.sim.geometry import ModuleGeometry as ModuleGeometry
    from hormodular.sim.geometry import geometry_for as geometry_for
    from hormodular.sim.inertia import (
        Inertial as Inertial,
    )
    from hormodular.sim.mjcf import (
        build_mjcf as build_mjcf,
    )
    from hormodular.sim.mujoco_engine import (
        MujocoRobot as MujocoRobot,
    )
    from hormodular.sim.perturb import PerturbationModel as PerturbationModel
    from hormodular.sim.perturb import PerturbedInterface as PerturbedInterface
    from hormodular.sim.perturb import World as World
    from hormodular.sim.planar import (
        PlanarRobot as PlanarRobot,
    )
    from hormodular.sim.robustness import (
        robustness_report as robustness_report,
    )
    from hormodular.sim.servo_model import (
        ServoModel as ServoModel,
    )
    from hormodular.sim.settings import (
        SimSettings as SimSettings,
    )
    from hormodular.sim.urdf import (
        build_urdf as build_urdf,
    )
    from hormodular.sim.validate import (
        urdf_problems as urdf_problems,
    )

_EXPORTS = {
    "Assembly": "hormodular.sim.assembly",
    "assemble": "hormodular.sim.assembly",
    "Episode": "hormodular.sim.episode",
    "evaluate_gait": "hormodular.sim.episode",
    "simulated_robot": "hormodular.sim.episode",
    "ENGINES": "hormodular.sim.episode",
    "SimError": "hormodular.sim.errors",
    "ModuleGeometry": "hormodular.sim.geometry",
    "geometry_for": "hormodular.sim.geometry",
    "wave_gait": "hormodular.sim.gaits",
    "default_gait": "hormodular.sim.gaits",
    "Inertial": "hormodular.sim.inertia",
    "PlanarRobot": "hormodular.sim.planar",
    "PerturbationModel": "hormodular.sim.perturb",
    "PerturbedInterface": "hormodular.sim.perturb",
    "World": "hormodular.sim.perturb",
    "robustness_report": "hormodular.sim.robustness",
    "MujocoRobot": "hormodular.sim.mujoco_engine",
    "build_mjcf": "hormodular.sim.mjcf",
    "ServoModel": "hormodular.sim.servo_model",
    "SimSettings": "hormodular.sim.settings",
    "SimulatedRobot": "hormodular.sim.bullet",
    "build_urdf": "hormodular.sim.urdf",
    "urdf_problems": "hormodular.sim.validate",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'hormodular.sim' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return __all__
