"""hormodular.bom: bills of materials and cost reports per robot and servo.

The catalog (``bom/data/catalog.yaml``) prices every purchasable item of the thesis'
appendix A; :func:`bom_report` computes the BOM tree of a robot (modules, control
boards, shared items) and prices it with ``Decimal`` arithmetic.
"""

from hormodular.bom.catalog import (
    Catalog,
    CatalogItem,
    Filament,
    Kit,
    KitPart,
    PriceBreak,
    default_catalog_path,
    load_catalog,
)
from hormodular.bom.compose import (
    BoardParts,
    CadFacts,
    PrintedPart,
    RobotFacts,
    boards_for,
    robot_tree,
)
from hormodular.bom.errors import BomError
from hormodular.bom.render import FORMATS, render
from hormodular.bom.report import BomReport, bom_report, build_report
from hormodular.bom.sources import board_parts, cad_facts, cad_facts_from_parts, robot_facts
from hormodular.bom.tree import AssemblyTotal, BomAssembly, BomPart, Line, PricedBom, price_tree

__all__ = [
    "FORMATS",
    "AssemblyTotal",
    "BoardParts",
    "BomAssembly",
    "BomError",
    "BomPart",
    "BomReport",
    "CadFacts",
    "Catalog",
    "CatalogItem",
    "Filament",
    "Kit",
    "KitPart",
    "Line",
    "PriceBreak",
    "PricedBom",
    "PrintedPart",
    "RobotFacts",
    "board_parts",
    "boards_for",
    "bom_report",
    "build_report",
    "cad_facts",
    "cad_facts_from_parts",
    "default_catalog_path",
    "load_catalog",
    "price_tree",
    "render",
    "robot_facts",
    "robot_tree",
]
