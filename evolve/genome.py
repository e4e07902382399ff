"""Genome ↔ gait: the thesis' decoding of genes in ``[-1, 1]`` into oscillator parameters.

Layout (thesis §5.3.3, digest "Evolution in the thesis"): for each distinct final module ID, in
the order of the first module that carries it, three genes ``(A, O, Φ)``; then one gene for the
frequency of the configuration. Decoding, with the bounds of :class:`GaitBounds`::

    A = (g + 1) · A_max / 2        ∈ [0, A_max]
    O = g · O_max                  ∈ [-O_max, O_max]
    Φ = (g + 1) · Φ_max / 2        ∈ [0, 360)   (360 is folded onto 0)
    f = (g + 1) · f_max / 2        ∈ [0, f_max]

Joint range: a joint cannot leave ±90°, and the oscillator clamps its output there. So that the
gait table says what the joint really does, decoding caps the amplitude at
``joint_limit_deg − |O|``: ``|O| + A ≤ 90`` holds for every decoded module. With the defaults
this only ever bites on the tripod (A ≤ 80, |O| ≤ 45); the others (60 + 15 = 75) never reach it.

Keying by FINAL module ID (what the thesis protocol of :func:`hormodular.controller.discover`
assigns) makes the result a gait table the hormone controller can use directly: the thesis
protocol looks it up as it is, the general protocol (the controller's default) after re-keying
it by role (``role_table_from_gait_table``; evolve writes both files). Modules that share an ID
(symmetric positions) share one set of genes, because one gait-table row drives them all.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hormodular.evolve.errors import EvolveError

if TYPE_CHECKING:
    from hormodular.controller import GaitTable
    from hormodular.controller.network import ProtocolName
    from hormodular.robots import Robot


@dataclass(frozen=True)
class GaitBounds:
    """Limits of the decoded oscillator parameters (thesis Table 7.1), degrees and Hz."""

    amplitude_max_deg: float = 60.0
    offset_max_deg: float = 15.0
    phase_max_deg: float = 360.0
    frequency_max_hz: float = 1.5
    joint_limit_deg: float = 90.0

    def __post_init__(self) -> None:
        checks = (
            ("amplitude_max_deg", 0.0 < self.amplitude_max_deg <= 90.0, "in (0, 90]"),
            ("offset_max_deg", 0.0 <= self.offset_max_deg <= 90.0, "in [0, 90]"),
            ("phase_max_deg", 0.0 < self.phase_max_deg <= 360.0, "in (0, 360]"),
            ("frequency_max_hz", 0.0 < self.frequency_max_hz <= 10.0, "in (0, 10]"),
            ("joint_limit_deg", 0.0 < self.joint_limit_deg <= 90.0, "in (0, 90]"),
        )
        for field, ok, expected in checks:
            if not ok:
                raise EvolveError(f"must be {expected}, got {getattr(self, field)}", field=field)

    def to_dict(self) -> dict[str, float]:
        """Plain dict (JSON)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> GaitBounds:
        """Inverse of :meth:`to_dict`; unknown keys are an error."""
        unknown = set(data) - set(cls.__dataclass_fields__)
        if unknown:
            raise EvolveError(f"unknown bound(s) {sorted(unknown)}", field="bounds")
        return cls(**{k: float(v) for k, v in data.items()})

    def replace(self, **overrides: float | None) -> GaitBounds:
        """A copy with the given limits changed (``None`` values are ignored)."""
        values = self.to_dict()
        values.update({k: float(v) for k, v in overrides.items() if v is not None})
        return GaitBounds.from_dict(values)


#: Thesis Table 7.1: the tripod gets wider limits than "the others".
TRIPOD_BOUNDS = GaitBounds(amplitude_max_deg=80.0, offset_max_deg=45.0)
DEFAULT_BOUNDS = GaitBounds(amplitude_max_deg=60.0, offset_max_deg=15.0)
_THESIS_BOUNDS: dict[str, GaitBounds] = {"multidof-7-tripod": TRIPOD_BOUNDS}


def thesis_bounds(robot_name: str) -> GaitBounds:
    """Table 7.1 bounds for a robot: MultiDof-7-tripod A ≤ 80, |O| ≤ 45; others A ≤ 60, |O| ≤ 15."""
    return _THESIS_BOUNDS.get(robot_name.strip().lower(), DEFAULT_BOUNDS)


@dataclass(frozen=True)
class DecodedModule:
    """Oscillator parameters of one gait-table row."""

    module_id: int
    amplitude_deg: float
    offset_deg: float
    phase_deg: float


class GaitGenome:
    """Codec between genes in ``[-1, 1]^dim`` and a gait table plus one frequency.

    Args:
        ids: final module ID of each module, in module-index order
            (``discover(robot, protocol="thesis").ids`` values sorted by index).
        bounds: limits of the decoded parameters.
        configuration_id: the configuration ID the modules discover (keys the frequency table).
    """

    def __init__(
        self, ids: Sequence[int], bounds: GaitBounds, *, configuration_id: int | None = None
    ) -> None:
        if not ids:
            raise EvolveError("a robot needs at least one module", field="ids")
        self.module_ids = [int(i) for i in ids]
        self.ids: list[int] = list(dict.fromkeys(self.module_ids))  # distinct, first-seen order
        self.bounds = bounds
        self.configuration_id = configuration_id

    @classmethod
    def for_robot(
        cls, robot: Robot, bounds: GaitBounds | None = None, *, protocol: ProtocolName = "thesis"
    ) -> GaitGenome:
        """Genome of ``robot`` keyed by the final IDs its modules discover (``protocol``).

        The thesis protocol by default, although the controller's default is the general
        one: its final IDs are the keys of ``gait-table.txt`` (issue 6) and give the
        thesis' gene layout; the general protocol reads the same gait re-keyed by role
        (``role-gait-table.txt``).
        """
        from hormodular.controller import discover

        discovery = discover(robot, protocol=protocol)
        ordered = [discovery.ids[index] for index in sorted(discovery.ids)]
        return cls(
            ordered,
            bounds or thesis_bounds(robot.name),
            configuration_id=discovery.configuration_id,
        )

    @property
    def dim(self) -> int:
        """Number of genes: 3 per distinct ID plus the frequency."""
        return 3 * len(self.ids) + 1

    def _genes(self, genes: Sequence[float] | np.ndarray) -> np.ndarray:
        values = np.asarray(genes, dtype=float).reshape(-1)
        if values.shape != (self.dim,):
            raise EvolveError(f"expected {self.dim} genes, got {values.size}", field="genome")
        if not np.all(np.isfinite(values)):
            raise EvolveError("genes must be finite", field="genome")
        clipped: np.ndarray = np.clip(values, -1.0, 1.0)
        return clipped

    def decode_parameters(
        self, genes: Sequence[float] | np.ndarray
    ) -> tuple[list[DecodedModule], float]:
        """Decode into one :class:`DecodedModule` per distinct ID and the frequency in Hz."""
        g = self._genes(genes)
        b = self.bounds
        rows = []
        for k, module_id in enumerate(self.ids):
            ga, go, gp = g[3 * k : 3 * k + 3]
            offset = float(go * b.offset_max_deg)
            amplitude = float((ga + 1.0) * b.amplitude_max_deg / 2.0)
            amplitude = min(amplitude, max(b.joint_limit_deg - abs(offset), 0.0))
            phase = float((gp + 1.0) * b.phase_max_deg / 2.0) % 360.0
            rows.append(DecodedModule(module_id, amplitude, offset, phase))
        frequency = float((g[-1] + 1.0) * b.frequency_max_hz / 2.0)
        return rows, frequency

    def decode(self, genes: Sequence[float] | np.ndarray) -> tuple[GaitTable, float]:
        """Decode into a :class:`~hormodular.controller.GaitTable` and a frequency in Hz."""
        from hormodular.controller import GaitParameters, GaitTable

        rows, frequency = self.decode_parameters(genes)
        entries = {
            row.module_id: GaitParameters(
                amplitude_deg=row.amplitude_deg, offset_deg=row.offset_deg, phase_deg=row.phase_deg
            )
            for row in rows
        }
        return GaitTable(entries=entries), frequency

    def encode(
        self, rows: Mapping[int, tuple[float, float, float]], frequency_hz: float
    ) -> np.ndarray:
        """Genes for ``{id: (A, O, Φ)}`` and a frequency (inverse of decoding, within bounds).

        Raises:
            EvolveError: an ID is missing or a value is outside the bounds.
        """
        b = self.bounds
        genes = np.empty(self.dim)
        for k, module_id in enumerate(self.ids):
            if module_id not in rows:
                raise EvolveError(f"no parameters for module id {module_id}", field="gait_table")
            amplitude, offset, phase = rows[module_id]
            genes[3 * k] = 2.0 * amplitude / b.amplitude_max_deg - 1.0
            genes[3 * k + 1] = offset / b.offset_max_deg if b.offset_max_deg else 0.0
            genes[3 * k + 2] = 2.0 * (phase % 360.0) / b.phase_max_deg - 1.0
        genes[-1] = 2.0 * frequency_hz / b.frequency_max_hz - 1.0
        if np.any(np.abs(genes) > 1.0 + 1e-9):
            raise EvolveError("parameters outside the bounds", field="gait_table")
        return np.clip(genes, -1.0, 1.0)

    def to_dict(self) -> dict[str, Any]:
        """Plain dict (JSON): module IDs and bounds."""
        return {
            "module_ids": self.module_ids,
            "bounds": self.bounds.to_dict(),
            "configuration_id": self.configuration_id,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> GaitGenome:
        """Inverse of :meth:`to_dict`."""
        return cls(
            list(data["module_ids"]),
            GaitBounds.from_dict(data["bounds"]),
            configuration_id=data.get("configuration_id"),
        )
