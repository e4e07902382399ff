"""The BOM tree and its pricing: assemblies of parts, flattened into priced lines.

A tree is computed by :mod:`hormodular.bom.compose` (robot -> modules -> printed
halves, servo, fasteners; control boards -> board parts; shared items). Pricing walks
it, multiplies quantities down the tree, adds up how many of each catalog item the
whole order needs (price breaks apply to that total), and extends every line exactly
in :class:`~decimal.Decimal`. Only assembly subtotals are rounded to cents; the total
is the sum of those subtotals, so a reader can add the printed figures up.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass, field
from decimal import Decimal

from hormodular.bom.catalog import Catalog
from hormodular.bom.money import round_cents


@dataclass(frozen=True)
class BomPart:
    """A leaf of the tree: ``quantity`` units of one item per parent assembly.

    ``unit_price`` None means "the catalog's price break for the order quantity";
    a fixed ``unit_price`` is used for computed parts (a printed half priced from its
    mass) and for thesis pricing. ``basis`` says where the price comes from.
    """

    item_id: str
    name: str
    quantity: Decimal
    basis: str
    unit_price: Decimal | None = None
    estimate: bool = False


@dataclass(frozen=True)
class BomAssembly:
    """An inner node: ``quantity`` of these per parent, made of ``children``."""

    name: str
    quantity: int
    children: tuple[BomAssembly | BomPart, ...]
    note: str = ""


@dataclass(frozen=True)
class Line:
    """One priced line: ``quantity`` units for the whole order of ``assembly``.

    ``group`` is the path below the top-level assembly (``"printed halves"``);
    ``total`` = ``quantity`` x ``unit_price`` exactly.
    """

    item_id: str
    item: str
    assembly: str
    group: str
    quantity: Decimal
    unit_price: Decimal
    total: Decimal
    basis: str
    estimate: bool


@dataclass(frozen=True)
class AssemblyTotal:
    """A top-level assembly's subtotal: ``quantity`` units for the whole order."""

    name: str
    quantity: int
    unit_exact: Decimal
    total_exact: Decimal
    note: str = ""

    @property
    def unit(self) -> Decimal:
        """Price of one assembly, rounded to cents."""
        return round_cents(self.unit_exact)

    @property
    def total(self) -> Decimal:
        """Subtotal of the assembly for the whole order, rounded to cents."""
        return round_cents(self.total_exact)


@dataclass(frozen=True)
class PricedBom:
    """Every line and subtotal of one order (``quantity`` robots)."""

    tree: BomAssembly
    lines: tuple[Line, ...]
    assemblies: tuple[AssemblyTotal, ...]
    notes: tuple[str, ...] = field(default=())

    @property
    def total(self) -> Decimal:
        """Order total: the sum of the rounded assembly subtotals."""
        return sum((a.total for a in self.assemblies), Decimal(0))

    @property
    def total_exact(self) -> Decimal:
        """Order total before any rounding."""
        return sum((line.total for line in self.lines), Decimal(0))


def iter_leaves(
    node: BomAssembly, multiplier: int = 1, path: tuple[str, ...] = ()
) -> Iterator[tuple[tuple[str, ...], BomPart, Decimal]]:
    """Yield ``(path, part, quantity for the whole tree)`` for every leaf below ``node``.

    ``path`` lists the assembly names from the node's children down to the leaf's parent.
    """
    count = multiplier * node.quantity
    for child in node.children:
        if isinstance(child, BomPart):
            yield path, child, child.quantity * count
        else:
            yield from iter_leaves(child, count, (*path, child.name))


def price_tree(tree: BomAssembly, catalog: Catalog, *, notes: tuple[str, ...] = ()) -> PricedBom:
    """Price every leaf of ``tree`` (its root quantity = robots ordered).

    Top-level children of the root are the assemblies that get subtotals; a part
    directly below the root forms its own assembly.
    """
    leaves = list(iter_leaves(tree))
    ordered: dict[str, Decimal] = defaultdict(Decimal)
    for _, part, quantity in leaves:
        if part.unit_price is None:
            ordered[part.item_id] += quantity
    lines: list[Line] = []
    for path, part, quantity in leaves:
        estimate = part.estimate
        if part.unit_price is None:
            price_break = catalog.item(part.item_id).price_break(ordered[part.item_id])
            unit_price = price_break.unit_price
            estimate = estimate or price_break.estimate
        else:
            unit_price = part.unit_price
        assembly = path[0] if path else part.name
        lines.append(
            Line(
                item_id=part.item_id,
                item=part.name,
                assembly=assembly,
                group=" / ".join(path[1:]),
                quantity=quantity,
                unit_price=unit_price,
                total=quantity * unit_price,
                basis=part.basis,
                estimate=estimate,
            )
        )
    totals: list[AssemblyTotal] = []
    for child in tree.children:
        count = child.quantity * tree.quantity if isinstance(child, BomAssembly) else tree.quantity
        total = sum((ln.total for ln in lines if ln.assembly == child.name), Decimal(0))
        totals.append(
            AssemblyTotal(
                name=child.name,
                quantity=count,
                unit_exact=total / count,
                total_exact=total,
                note=child.note if isinstance(child, BomAssembly) else "",
            )
        )
    return PricedBom(tree=tree, lines=tuple(lines), assemblies=tuple(totals), notes=notes)
