"""Ask whether a Python module can be imported, without importing it."""

from __future__ import annotations

import importlib.util


def module_exists(name: str) -> bool:
    """True when ``name`` (dotted) can be imported; a missing parent counts as missing."""
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:
        return False
