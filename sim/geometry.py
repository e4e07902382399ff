"""One module's rigid bodies in SI units, derived from the CAD module (``hormodular.cad``).

The CAD works in millimetres in the MODULE FRAME (origin on the hinge axis at the
module's centre, +X hinge axis toward the right connector, +Y toward the front
connector, +Z up). Everything here is the same frame in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hormodular.cad import REPYModule, load_pcb, load_servo
from hormodular.sim.inertia import Inertial

MM = 1e-3
HALVES = ("lower", "upper")


@dataclass(frozen=True)
class Connector:
    """A connector face of a module at zero joint angle (module frame, metres)."""

    half: str
    origin_m: np.ndarray
    normal: np.ndarray
    up: np.ndarray


@dataclass(frozen=True)
class Half:
    """One half of a module: a rigid body with its meshes (module frame, metres).

    Attributes:
        name: ``"lower"`` (holds the servo) or ``"upper"`` (carries the horn).
        inertial: mass properties of the half with what it carries.
        visual: the print mesh (``trimesh.Trimesh``).
        collision: convex pieces (``list[trimesh.Trimesh]``).
    """

    name: str
    inertial: Inertial
    visual: object
    collision: tuple[object, ...]


@dataclass(frozen=True)
class ModuleGeometry:
    """Everything the simulators need to know about one module type.

    Attributes:
        servo_name: the servo the module is built around.
        lower, upper: the two bodies; the joint turns ``upper`` relative to ``lower``.
        hinge_origin_m: (3,) point on the hinge axis.
        hinge_axis: (3,) unit axis; a positive angle turns ``upper`` about it.
        connectors: connector index (0 F, 1 R, 2 B, 3 L) -> :class:`Connector`.
        cross_section_m: outer side of the square cross-section.
        length_m: module length along Y.
        stall_torque_nm, no_load_speed_rad_s: servo limits (joint effort and velocity).
    """

    servo_name: str
    lower: Half
    upper: Half
    hinge_origin_m: np.ndarray
    hinge_axis: np.ndarray
    connectors: dict[int, Connector]
    cross_section_m: float
    length_m: float
    stall_torque_nm: float
    no_load_speed_rad_s: float

    def half(self, name: str) -> Half:
        """The half called ``name``."""
        return self.lower if name == "lower" else self.upper


def module_geometry_from_cad(module: object, servo: object) -> ModuleGeometry:
    """Convert a ``hormodular.cad.REPYModule`` to SI units with its mass properties.

    Mass properties are the CAD's own (``link_inertials``: printed halves at the PLA
    density and print fill the BOM uses, the servo as a uniform body of its catalogue
    mass on the lower half), so simulator, BOM and drawings agree.
    """
    lower_mesh = _to_metres(module.lower_mesh())  # type: ignore[attr-defined]
    upper_mesh = _to_metres(module.upper_mesh())  # type: ignore[attr-defined]
    collisions = module.collision_meshes()  # type: ignore[attr-defined]
    inertials = {
        link: Inertial(
            mass_kg=float(value.mass_kg),
            com_m=np.asarray(value.com_m, float),
            inertia_kg_m2=np.asarray(value.inertia_kg_m2, float),
        )
        for link, value in module.link_inertials().items()  # type: ignore[attr-defined]
    }
    lower_inertial, upper_inertial = inertials["lower"], inertials["upper"]
    connectors = {
        int(index): Connector(
            half=str(frame.link),
            origin_m=np.asarray(frame.origin_mm, float) * MM,
            normal=_unit(frame.normal),
            up=_unit(frame.up),
        )
        for index, frame in module.connector_frames().items()  # type: ignore[attr-defined]
    }
    return ModuleGeometry(
        servo_name=str(servo.name),  # type: ignore[attr-defined]
        lower=Half(
            "lower",
            lower_inertial,
            lower_mesh,
            tuple(_to_metres(m) for m in collisions["lower"]),
        ),
        upper=Half(
            "upper",
            upper_inertial,
            upper_mesh,
            tuple(_to_metres(m) for m in collisions["upper"]),
        ),
        hinge_origin_m=np.asarray(module.hinge_origin_mm, float) * MM,  # type: ignore[attr-defined]
        hinge_axis=_unit(module.hinge_axis),  # type: ignore[attr-defined]
        connectors=connectors,
        cross_section_m=float(module.cross_section_mm) * MM,  # type: ignore[attr-defined]
        length_m=float(module.length_mm) * MM,  # type: ignore[attr-defined]
        stall_torque_nm=float(servo.stall_torque_nm),  # type: ignore[attr-defined]
        no_load_speed_rad_s=float(servo.no_load_speed_rad_s),  # type: ignore[attr-defined]
    )


_CACHE: dict[str, ModuleGeometry] = {}


def geometry_for(servo: object, *, pcb: object | None = None) -> ModuleGeometry:
    """The module geometry around ``servo`` (a ``hormodular.cad.Servo`` or a built-in name).

    Computed once per process per (servo, board): the CAD and mass properties take a
    while and every simulated robot of that servo shares them.
    """
    if isinstance(servo, str):
        servo = load_servo(servo)
    if pcb is None:
        pcb = load_pcb(servo.default_pcb)  # type: ignore[attr-defined]
    elif isinstance(pcb, str):
        pcb = load_pcb(pcb)
    key = repr((servo, pcb))
    if key not in _CACHE:
        _CACHE[key] = module_geometry_from_cad(REPYModule(servo, pcb), servo)
    return _CACHE[key]


def _to_metres(mesh: object) -> object:
    copy = mesh.copy()  # type: ignore[attr-defined]
    copy.apply_scale(MM)
    return copy


def _unit(vector: object) -> np.ndarray:
    v = np.asarray(vector, float)
    return v / np.linalg.norm(v)
