"""hormodular.pcb: the SkyMegaSMD-style control board as a generated, checked KiCad 9 project.

``pcb/data/skymega_smd.yaml`` describes the circuit and placement; ``hormodular pcb generate``
writes the KiCad project in ``pcb/project/`` (schematic, routed board, project library) and
``hormodular pcb build`` checks it (ERC, DRC) and exports the manufacturing files.
"""

from hormodular.pcb.circuit import Circuit, Electrical, NetClass, Part, Pour, Supply, load_circuit
from hormodular.pcb.errors import PcbError
from hormodular.pcb.outline import BoardOutline, board_outline
from hormodular.pcb.parts import BoardPart, board_bom

__all__ = [
    "BoardOutline",
    "BoardPart",
    "Circuit",
    "Electrical",
    "NetClass",
    "Part",
    "PcbError",
    "Pour",
    "Supply",
    "board_bom",
    "board_outline",
    "load_circuit",
]
