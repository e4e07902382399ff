"""The firmware folder's error family."""

from __future__ import annotations

from hormodular.errors import HormodularError


class FirmwareError(HormodularError):
    """A firmware build, emulator or serial-link problem a user can act on."""


class ToolchainError(FirmwareError):
    """A tool (avr-gcc, simavr library, g++) is missing or a compile step failed."""


class FirmwareSizeError(FirmwareError):
    """The firmware does not fit the chip with the required margin."""


class SerialLinkError(FirmwareError):
    """The board did not answer as the protocol requires (no banner, bad reply...)."""


class BoardResetError(SerialLinkError):
    """The board printed its banner again during a session: it reset (the cause named)."""
