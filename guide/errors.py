"""The guide's error class."""

from hormodular.errors import HormodularError


class GuideError(HormodularError):
    """A build guide that cannot be written (a missing tool, an unusable input)."""
