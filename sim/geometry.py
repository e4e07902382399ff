"""One module's rigid bodies in SI units, derived from the CAD module (``hormodular.cad``).

The CAD works in millimetres in the MODULE FRAME (origin on the hinge axis at the
module's centre, +X hinge axis toward the right connector, +Y toward the front
connector, +Z up). Everything here is the same frame in metres.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeAlias

import numpy as np

from hormodular.sim.inertia import Inertial

if TYPE_CHECKING:
    import trimesh

    from hormodular.cad import Pcb, REPYModule, Servo

#: A servo as the simulators take it: a ``hormodular.cad.Servo`` or a built-in name.
ServoChoice: TypeAlias = "Servo | str"
#: A control board: a ``hormodular.cad.Pcb`` or a built-in name or board file.
PcbChoice: TypeAlias = "Pcb | str"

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
    visual: trimesh.Trimesh
    collision: tuple[trimesh.Trimesh, ...]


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


def module_geometry_from_cad(module: REPYModule, servo: Servo) -> ModuleGeometry:
    """Convert a ``hormodular.cad.REPYModule`` to SI units with its mass properties.

    Mass properties are the CAD's own (``link_inertials``: printed halves at the PLA
    density and print fill the BOM uses, the servo as a uniform body of its catalogue
    mass on the lower half), so simulator, BOM and drawings agree.
    """
    lower_mesh = _to_metres(module.lower_mesh())
    upper_mesh = _to_metres(module.upper_mesh())
    collisions = module.collision_meshes()
    inertials = {
        link: Inertial(
            mass_kg=float(value.mass_kg),
            com_m=np.asarray(value.com_m, float),
            inertia_kg_m2=np.asarray(value.inertia_kg_m2, float),
        )
        for link, value in module.link_inertials().items()
    }
    lower_inertial, upper_inertial = inertials["lower"], inertials["upper"]
    connectors = {
        int(index): Connector(
            half=str(frame.link),
            origin_m=np.asarray(frame.origin_mm, float) * MM,
            normal=_unit(frame.normal),
            up=_unit(frame.up),
        )
        for index, frame in module.connector_frames().items()
    }
    return ModuleGeometry(
        servo_name=str(servo.name),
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
        hinge_origin_m=np.asarray(module.hinge_origin_mm, float) * MM,
        hinge_axis=_unit(module.hinge_axis),
        connectors=connectors,
        cross_section_m=float(module.cross_section_mm) * MM,
        length_m=float(module.length_mm) * MM,
        stall_torque_nm=float(servo.stall_torque_nm),
        no_load_speed_rad_s=float(servo.no_load_speed_rad_s),
    )


_CACHE: dict[str, ModuleGeometry] = {}


def geometry_for(servo: ServoChoice, *, pcb: PcbChoice | None = None) -> ModuleGeometry:
    """The module geometry around ``servo`` (a ``hormodular.cad.Servo`` or a built-in name).

    Computed once per process per (servo, board): the CAD and mass properties take a
    while and every simulated robot of that servo shares them.
    """
    from hormodular.cad import REPYModule, load_pcb, load_servo

    if isinstance(servo, str):
        servo = load_servo(servo)
    if pcb is None:
        pcb = load_pcb(servo.default_pcb)
    elif isinstance(pcb, str):
        pcb = load_pcb(pcb)
    key = repr((servo, pcb))
    if key not in _CACHE:
        _CACHE[key] = module_geometry_from_cad(REPYModule(servo, pcb), servo)
    return _CACHE[key]


def stl_data(mesh: trimesh.Trimesh) -> bytes:
    """Binary STL bytes of ``mesh`` (trimesh's own export)."""
    data = mesh.export(file_type="stl")
    if not isinstance(data, bytes):
        raise TypeError(f"trimesh exported STL as {type(data).__name__}, not bytes")
    return data


def _to_metres(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    copy = mesh.copy()
    copy.apply_scale(MM)
    return copy


def _unit(vector: Sequence[float] | np.ndarray) -> np.ndarray:
    v = np.asarray(vector, float)
    return v / np.linalg.norm(v)
