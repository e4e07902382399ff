"""The :class:`REPYModule`: both printed halves of a module for one servo and board.

Units are millimetres throughout (the CAD domain); the simulator scales by 1e-3.
Meshes are returned in the MODULE FRAME (assembly pose at zero joint angle):
origin on the hinge axis at the module's centre, +X along the hinge axis toward the
right connector (1), +Y toward the front connector (0), +Z up. The lower half (servo
holder) carries the back connector (2); the upper half carries the front (0), right
(1) and left (3) connectors; the joint turns the upper half about +X.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import trimesh
from manifold3d import Manifold

from hormodular.cad import parts
from hormodular.cad.geometry import canonical_mesh, to_trimesh
from hormodular.cad.layout import (
    PLA_DENSITY_G_CM3,
    PRINT_SOLID_FRACTION,
    Fit,
    ModuleLayout,
    layout_for,
)
from hormodular.cad.pcb import Pcb, load_pcb
from hormodular.cad.servo import Servo

CONNECTOR_NAMES = {0: "front", 1: "right", 2: "back", 3: "left"}


@dataclass(frozen=True)
class ConnectorFrame:
    """Where a connector sits on its link (module frame, mm).

    Attributes:
        link: ``"lower"`` or ``"upper"``, the half the connector belongs to.
        origin_mm: (3,) centre of the hole square on the mating face.
        normal: (3,) outward unit normal of the mating face.
        up: (3,) unit vector in the face: the module's +Z at orientation 0.
    """

    link: str
    origin_mm: np.ndarray
    normal: np.ndarray
    up: np.ndarray


class REPYModule:
    """A REPY-2.1 module generated from a servo, a board and fit tolerances.

    Solids and meshes are built on first use and cached; returned meshes are copies
    the caller owns. Not thread-safe while caching.

    Args:
        servo: the servo the module holds.
        pcb: the control board that sets the cross-section (default: the servo's
            ``default_pcb``).
        fit: fit tolerances.
    """

    def __init__(self, servo: Servo, pcb: Pcb | None = None, fit: Fit | None = None):
        self.servo = servo
        self.pcb = pcb if pcb is not None else load_pcb(servo.default_pcb)
        self.fit = fit or Fit()
        self.layout: ModuleLayout = layout_for(servo, self.pcb, self.fit)
        self._uppers: dict[str, Manifold] = {}
        self._upper_meshes: dict[str, trimesh.Trimesh] = {}
        self._lower_mesh: trimesh.Trimesh | None = None

    # -- key dimensions -------------------------------------------------------------
    @property
    def cross_section_mm(self) -> float:
        """Side of the square cross-section."""
        return self.layout.side_mm

    @property
    def length_mm(self) -> float:
        """Front face to back face."""
        return self.layout.length_mm

    @property
    def axis_to_end_mm(self) -> float:
        """Hinge axis to either base's outer face."""
        return self.layout.axis_to_end_mm

    @property
    def side_connector_offset_mm(self) -> float:
        """|x| of the right/left connector faces."""
        return self.layout.side_connector_offset_mm

    @property
    def hinge_height_mm(self) -> float:
        """Hinge axis above the floor when the module lies on a base side."""
        return self.layout.hinge_height_mm

    @property
    def hinge_origin_mm(self) -> np.ndarray:
        """(3,) a point on the hinge axis: the module frame origin."""
        return np.zeros(3)

    @property
    def hinge_axis(self) -> np.ndarray:
        """(3,) unit hinge axis, +X (positive angles turn the upper half about it)."""
        return np.array([1.0, 0.0, 0.0])

    @property
    def screw_count(self) -> int:
        """Screws (with nuts) to assemble one module: servo tab screws + the pivot screw.

        Connector screws are counted per robot link, not per module.
        """
        return self.servo.hole_count + 1

    @property
    def horns(self) -> list[str]:
        """Horn variants; one upper half exists per horn."""
        return self.servo.horn_names

    # -- solids ---------------------------------------------------------------------
    @cached_property
    def _lower(self) -> Manifold:
        return parts.lower_half(self.layout)

    def lower(self) -> Manifold:
        """The lower half in assembly pose (mm)."""
        return self._lower

    def upper(self, horn: str | None = None) -> Manifold:
        """The upper half for ``horn`` (default horn when ``None``) in assembly pose (mm)."""
        variant = self.servo.horn(horn)
        if variant.name not in self._uppers:
            self._uppers[variant.name] = parts.upper_half(self.layout, variant)
        return self._uppers[variant.name]

    def lower_mesh(self) -> trimesh.Trimesh:
        """The lower half as a mesh in assembly pose (module frame, mm)."""
        if self._lower_mesh is None:
            self._lower_mesh = to_trimesh(self.lower())
        return self._lower_mesh.copy()

    def upper_mesh(self, horn: str | None = None) -> trimesh.Trimesh:
        """The upper half for ``horn`` as a mesh in assembly pose (module frame, mm)."""
        name = self.servo.horn(horn).name
        if name not in self._upper_meshes:
            self._upper_meshes[name] = to_trimesh(self.upper(name))
        return self._upper_meshes[name].copy()

    def servo_solid(self) -> Manifold:
        """The servo (body, tabs, shaft) in assembly pose."""
        return parts.servo_solid(self.layout)

    def servo_placeholder(self) -> trimesh.Trimesh:
        """The servo as a mesh in assembly pose (module frame, mm)."""
        return to_trimesh(self.servo_solid())

    def horn_mesh(self, horn: str | None = None) -> trimesh.Trimesh:
        """The mounted horn as a mesh in assembly pose (for pictures)."""
        return to_trimesh(parts.horn_solid(self.layout, self.servo.horn(horn)))

    def collision_meshes(self) -> dict[str, list[trimesh.Trimesh]]:
        """Convex pieces per link (``{"lower": [...], "upper": [...]}``), ≤ 200 faces each.

        Assembly pose, module frame, mm. The lower link includes the servo body.
        """
        result: dict[str, list[trimesh.Trimesh]] = {}
        for link, solids in parts.collision_solids(self.layout).items():
            meshes = []
            for solid in solids:
                hull = to_trimesh(solid).convex_hull
                meshes.append(_canonical_copy(hull))
            result[link] = meshes
        return result

    def connector_frames(self) -> dict[int, ConnectorFrame]:
        """Connector frames by index: 0 front, 1 right, 2 back, 3 left."""
        a = self.axis_to_end_mm
        x = self.side_connector_offset_mm
        y_side = self.layout.side_connector_y_mm
        up = np.array([0.0, 0.0, 1.0])
        return {
            0: ConnectorFrame("upper", np.array([0.0, a, 0.0]), np.array([0.0, 1.0, 0.0]), up),
            1: ConnectorFrame(
                "upper", np.array([x, y_side, 0.0]), np.array([1.0, 0.0, 0.0]), up.copy()
            ),
            2: ConnectorFrame(
                "lower", np.array([0.0, -a, 0.0]), np.array([0.0, -1.0, 0.0]), up.copy()
            ),
            3: ConnectorFrame(
                "upper", np.array([-x, y_side, 0.0]), np.array([-1.0, 0.0, 0.0]), up.copy()
            ),
        }

    # -- masses ---------------------------------------------------------------------
    def part_mass_g(self, solid: Manifold) -> float:
        """Printed mass of a solid: volume × PLA density × solid fraction."""
        return float(solid.volume()) / 1000.0 * PLA_DENSITY_G_CM3 * PRINT_SOLID_FRACTION

    def link_masses_g(self, horn: str | None = None) -> dict[str, float]:
        """Mass of each link: lower = lower half + servo, upper = upper half."""
        return {
            "lower": self.part_mass_g(self.lower()) + self.servo.mass_g,
            "upper": self.part_mass_g(self.upper(horn)),
        }

    def link_inertials(self, horn: str | None = None) -> dict[str, LinkInertial]:
        """Mass properties of each link in SI units, about the module frame (m, kg).

        The printed halves count at PLA density × solid fraction, the servo (lower
        link) as a uniform solid of its stated mass.
        """
        printed = PLA_DENSITY_G_CM3 * PRINT_SOLID_FRACTION / 1000.0  # g/mm³
        servo = self.servo_placeholder()
        pieces = {
            "lower": [
                (self.lower_mesh(), printed),
                (servo, self.servo.mass_g / float(servo.volume)),
            ],
            "upper": [(self.upper_mesh(horn), printed)],
        }
        return {link: _combine(parts_) for link, parts_ in pieces.items()}


@dataclass(frozen=True)
class LinkInertial:
    """Mass properties of a link (SI): mass, centre of mass and inertia about it.

    Attributes:
        mass_kg: total mass.
        com_m: (3,) centre of mass in the module frame.
        inertia_kg_m2: (3, 3) inertia tensor about the centre of mass, module axes.
    """

    mass_kg: float
    com_m: np.ndarray
    inertia_kg_m2: np.ndarray


def _combine(pieces: list[tuple[trimesh.Trimesh, float]]) -> LinkInertial:
    """Combine meshes (mm) with densities (g/mm³) into one :class:`LinkInertial`."""
    masses, centres, inertias = [], [], []
    for mesh, density in pieces:
        mesh = mesh.copy()
        mesh.density = density
        masses.append(float(mesh.mass))
        centres.append(np.asarray(mesh.center_mass))
        inertias.append(np.asarray(mesh.moment_inertia))  # about its own centre of mass
    total = sum(masses)
    com = sum((m * c for m, c in zip(masses, centres, strict=True)), np.zeros(3)) / total
    inertia = np.zeros((3, 3))
    for m, c, i in zip(masses, centres, inertias, strict=True):
        d = c - com
        inertia += i + m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    # g -> kg, mm -> m, g·mm² -> kg·m²
    return LinkInertial(mass_kg=total / 1000.0, com_m=com / 1000.0, inertia_kg_m2=inertia * 1e-9)


def _canonical_copy(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Re-order a trimesh canonically (deterministic bytes on export)."""
    return canonical_mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces))
