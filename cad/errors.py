"""The error family of ``hormodular.cad``: bad servo or board files and failed checks."""

from __future__ import annotations

from hormodular.errors import HormodularError


class CadError(HormodularError):
    """Any problem the CAD package reports to the user."""


class ServoSpecError(CadError):
    """A servo description (built-in name or user file) is missing or has a bad field."""


class PcbSpecError(CadError):
    """A board description (built-in name or user file) is missing or has a bad field."""


class PrintabilityError(CadError):
    """A generated part fails a printability check (``field`` names the part and check)."""


class SlicerError(CadError):
    """PrusaSlicer is missing, or rejected a plate (the message is the slicer's)."""


class PrintProfileError(CadError):
    """A slicer profile has an unknown key or a bad value, or its bed cannot hold a part."""
