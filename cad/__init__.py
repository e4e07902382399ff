"""hormodular.cad: parametric REPY-2.1 module parts for any servo and board.

Public API (units: mm, g; module frame described in :mod:`hormodular.cad.module`)::

    servo = load_servo("futaba3003s"); pcb = load_pcb("skymega")
    module = REPYModule(servo, pcb, Fit())
    module.lower_mesh(), module.upper_mesh("round"), module.collision_meshes()
    build_parts(servo, pcb, "out/")   # STLs + parts.json

Names are imported on first use (PEP 562), so ``import hormodular.cad`` and the
``hormodular`` command line stay fast; manifold3d and trimesh load only when a
geometry name is touched.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the names as the type checker sees them (loaded lazily at run time)
    from hormodular.cad.errors import CadError as CadError
    from hormodular.cad.errors import PcbSpecError as PcbSpecError
    from hormodular.cad.errors import PrintabilityError as PrintabilityError
    from hormodular.cad.errors import PrintProfileError as PrintProfileError
    from hormodular.cad.errors import ServoSpecError as ServoSpecError
    from hormodular.cad.errors import SlicerError as SlicerError
    from hormodular.cad.export import build_parts as build_parts
    from hormodular.cad.export import module_summary as module_summary
    from hormodular.cad.layout import Fit as Fit
    from hormodular.cad.layout import ModuleLayout as ModuleLayout
    from hormodular.cad.layout import layout_for as layout_for
    from hormodular.cad.module import CONNECTOR_NAMES as CONNECTOR_NAMES
    from hormodular.cad.module import ConnectorFrame as ConnectorFrame
    from hormodular.cad.module import LinkInertial as LinkInertial
    from hormodular.cad.module import REPYModule as REPYModule
    from hormodular.cad.pcb import Pcb as Pcb
    from hormodular.cad.pcb import builtin_pcbs as builtin_pcbs
    from hormodular.cad.pcb import load_pcb as load_pcb
    from hormodular.cad.printplan import (
        print_plan as print_plan,
    )
    from hormodular.cad.servo import Horn as Horn
    from hormodular.cad.servo import Servo as Servo
    from hormodular.cad.servo import builtin_servos as builtin_servos
    from hormodular.cad.servo import load_servo as load_servo

#: public name -> the submodule that defines it
_EXPORTS: dict[str, str] = {
    "CadError": "errors",
    "PcbSpecError": "errors",
    "PrintabilityError": "errors",
    "PrintProfileError": "errors",
    "SlicerError": "errors",
    "print_plan": "printplan",
    "ServoSpecError": "errors",
    "build_parts": "export",
    "module_summary": "export",
    "Fit": "layout",
    "ModuleLayout": "layout",
    "layout_for": "layout",
    "CONNECTOR_NAMES": "module",
    "ConnectorFrame": "module",
    "LinkInertial": "module",
    "REPYModule": "module",
    "Pcb": "pcb",
    "builtin_pcbs": "pcb",
    "load_pcb": "pcb",
    "Horn": "servo",
    "Servo": "servo",
    "builtin_servos": "servo",
    "load_servo": "servo",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    """Import a public name from its submodule on first access."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'hormodular.cad' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"hormodular.cad.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """Public names plus the module's own attributes."""
    return sorted(set(globals()) | set(__all__))
