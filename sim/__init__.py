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
from typing import Any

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
