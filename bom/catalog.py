"""The parts catalog: purchasable items with dated EUR prices, price breaks and kits.

The catalog is a YAML file (``bom/data/catalog.yaml`` by default), read through
:mod:`hormodular.inputs` as a :class:`CatalogFile`. Every money value in it is a quoted
decimal string; :func:`load_catalog` checks each item and raises a
:class:`~hormodular.bom.errors.BomError` naming every item and field that is wrong.
"""

from __future__ import annotations

import datetime as dt
import os
from collections.abc import Mapping
from dataclasses import dataclass
from decimal import Decimal
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import BeforeValidator, Field, ValidationInfo

from hormodular.bom.errors import BomError
from hormodular.bom.money import parse_decimal
from hormodular.inputs import (
    Flag,
    InputModel,
    Integer,
    ScalarText,
    Text,
    load_data,
    parse_yaml,
    raise_problems,
    read_bytes,
    read_text,
    validate,
)

CATALOG_CURRENCY = "EUR"


@dataclass(frozen=True)
class PriceBreak:
    """The unit price that applies when an order needs at least ``min_quantity`` units."""

    min_quantity: int
    unit_price: Decimal
    estimate: bool
    source: str | None


@dataclass(frozen=True)
class CatalogItem:
    """One purchasable item; ``prices`` are its breaks in ascending ``min_quantity``."""

    id: str
    name: str
    currency: str
    price_date: dt.date
    source: str
    prices: tuple[PriceBreak, ...]
    estimate: bool = False
    thesis_price: Decimal | None = None
    thesis_code: str | None = None
    supplier: str | None = None
    manufacturer: str | None = None
    mpn: str | None = None
    servo: str | None = None
    pins_per_unit: int | None = None

    def thesis_codes(self) -> tuple[str, ...]:
        """The appendix A lines this item is (``"1.1.6, 1.3.6"`` -> both)."""
        if not self.thesis_code:
            return ()
        return tuple(code.strip() for code in self.thesis_code.split(","))

    def price_break(self, quantity: Decimal) -> PriceBreak:
        """The break that applies to an order of ``quantity`` units (the highest reached)."""
        chosen = self.prices[0]
        for candidate in self.prices:
            if quantity >= candidate.min_quantity:
                chosen = candidate
        return chosen


@dataclass(frozen=True)
class Filament:
    """The printing material: price per kilogram and density."""

    id: str
    name: str
    material: str
    density_g_cm3: Decimal
    price_per_kg: Decimal
    currency: str
    price_date: dt.date
    estimate: bool
    source: str

    def price_of_mass(self, mass_g: Decimal) -> Decimal:
        """Exact price of ``mass_g`` grams of filament."""
        return mass_g * self.price_per_kg / Decimal(1000)


@dataclass(frozen=True)
class KitPart:
    """``quantity`` units of catalog item ``item`` in a kit."""

    item: str
    quantity: Decimal


@dataclass(frozen=True)
class Kit:
    """A named parts list counted once ``per`` something (board, module, link, robot...)."""

    name: str
    per: str
    parts: tuple[KitPart, ...]
    note: str = ""


@dataclass(frozen=True)
class Catalog:
    """All items, the filament and the kits of one catalog file."""

    currency: str
    items: Mapping[str, CatalogItem]
    filament: Filament
    kits: Mapping[str, Kit]
    source: str

    def item(self, item_id: str) -> CatalogItem:
        """The item ``item_id``; a :class:`BomError` naming it when the catalog lacks it."""
        try:
            return self.items[item_id]
        except KeyError:
            raise BomError(
                "no such item in the catalog (no price for it)", source=self.source, field=item_id
            ) from None

    def kit(self, name: str) -> Kit:
        """The kit ``name``; a :class:`BomError` naming it when missing."""
        try:
            return self.kits[name]
        except KeyError:
            raise BomError("no such kit in the catalog", source=self.source, field=name) from None

    def servo_item(self, servo_name: str) -> CatalogItem:
        """The item that is servo ``servo_name`` (matched on the item's ``servo`` field)."""
        for item in self.items.values():
            if item.servo == servo_name:
                return item
        known = sorted(i.servo for i in self.items.values() if i.servo)
        raise BomError(
            f"the catalog has no price for servo {servo_name!r} "
            f"(priced servos: {', '.join(known)}); add one with 'hormodular bom catalog "
            "--add-servo SERVO_FILE --price EUR --out my-catalog.yaml', then pass "
            "--catalog my-catalog.yaml",
            source=self.source,
            field=servo_name,
        )

    def item_by_thesis_code(self, code: str) -> CatalogItem | None:
        """The item that is appendix A line ``code`` (``"1.2.16"``)."""
        for item in self.items.values():
            if code.strip() in item.thesis_codes():
                return item
        return None

    def item_by_mpn(self, mpn: str) -> CatalogItem | None:
        """The item with manufacturer part number ``mpn`` (case and space insensitive)."""
        wanted = _mpn_key(mpn)
        for item in self.items.values():
            if item.mpn and _mpn_key(item.mpn) == wanted:
                return item
        return None


def _mpn_key(mpn: str) -> str:
    """Distributors write one MPN with or without spaces and dashes (``5.0YM5 TR``/``-TR``)."""
    return "".join(ch for ch in mpn.upper() if ch not in " -_\t")


def default_catalog_path() -> Path:
    """The catalog shipped with the package."""
    return Path(str(resources.files("hormodular.bom") / "data" / "catalog.yaml"))


def _decimal(value: object, info: ValidationInfo) -> Decimal:
    return parse_decimal(value, what=info.field_name or "value")


def _currency(value: object) -> str:
    if value != CATALOG_CURRENCY:
        raise ValueError(
            f"currency must be {CATALOG_CURRENCY} (no exchange rates are kept), got {value!r}"
        )
    return CATALOG_CURRENCY


def _iso_date(value: object) -> dt.date:
    if isinstance(value, dt.date):
        return value
    try:
        return dt.date.fromisoformat(str(value))
    except ValueError:
        raise ValueError(f"price_date must be an ISO date (YYYY-MM-DD), got {value!r}") from None


#: A price or other exact amount: a quoted decimal string or an integer, never a float.
Money = Annotated[Decimal, BeforeValidator(_decimal), Field(ge=0)]
#: A quantity of a kit part (> 0), written as Money is.
Quantity = Annotated[Decimal, BeforeValidator(_decimal), Field(gt=0)]
Currency = Annotated[str, BeforeValidator(_currency)]
IsoDate = Annotated[dt.date, BeforeValidator(_iso_date)]
Count = Annotated[Integer, Field(ge=1)]


class PriceBreakEntry(InputModel):
    """One quantity price break of an item."""

    min_quantity: Count
    unit_price: Money
    estimate: Flag = False
    source: ScalarText | None = None


class ItemEntry(InputModel):
    """One purchasable item of ``items``."""

    name: Text
    currency: Currency
    price_date: IsoDate
    source: Text
    prices: list[PriceBreakEntry] | None = None
    estimate: Flag = False
    thesis_price: Money | None = None
    thesis_code: ScalarText | None = None
    supplier: ScalarText | None = None
    manufacturer: ScalarText | None = None
    mpn: ScalarText | None = None
    servo: ScalarText | None = None
    pins_per_unit: Count | None = None


class FilamentEntry(InputModel):
    """``filament``: the printing material."""

    id: Text
    name: Text
    material: Text
    density_g_cm3: Money
    price_per_kg: Money
    currency: Currency
    price_date: IsoDate
    estimate: Flag = False
    source: Text


class KitPartEntry(InputModel):
    """``quantity`` units of catalog item ``item``."""

    item: ScalarText
    quantity: Quantity


class KitEntry(InputModel):
    """A named parts list counted once ``per`` board, module, link, robot..."""

    per: ScalarText = "unit"
    parts: list[KitPartEntry]
    note: ScalarText | None = None


class CatalogFile(InputModel):
    """A parts catalog file (``bom/data/catalog.yaml``; docs/bom.md)."""

    currency: Currency
    filament: FilamentEntry
    items: dict[str, ItemEntry] = Field(min_length=1)
    kits: dict[str, KitEntry] | None = None


def load_catalog(path: str | os.PathLike[str] | None = None) -> Catalog:
    """Read and check a catalog file (the bundled one when ``path`` is None).

    Raises:
        BomError: the file is missing or unreadable, or an item lacks a price, a
            currency, a date... (the message names the item and field).
    """
    file = Path(path) if path is not None else default_catalog_path()
    data = read_bytes(file, error=BomError, what="catalog")
    parsed = load_data(data, suffix=".yaml", source=str(file), error=BomError)
    return parse_catalog(parsed, source=str(file))


def _catalog_conflicts(spec: CatalogFile) -> list[tuple[str, str]]:
    """Problems a schema cannot state: missing or unordered breaks, unknown kit items."""
    found = []
    for item_id, item in spec.items.items():
        where = f"items.{item_id}.prices"
        if not item.prices:
            found.append((where, f"item {item_id!r} has no price"))
            continue
        minimums = [b.min_quantity for b in item.prices]
        if minimums[0] != 1 or minimums != sorted(set(minimums)):
            found.append((where, "price breaks must start at min_quantity 1 and strictly increase"))
    for name, kit in (spec.kits or {}).items():
        for index, part in enumerate(kit.parts):
            if part.item not in spec.items:
                found.append(
                    (
                        f"kits.{name}.parts[{index}]",
                        f"kit part {part.item!r} is not a catalog item (no price for it)",
                    )
                )
    return found


def parse_catalog(data: Any, *, source: str) -> Catalog:
    """Build a :class:`Catalog` from the parsed YAML mapping ``data``.

    Raises:
        BomError: every bad field at once; else the first problem between fields.
    """
    spec = validate(CatalogFile, data, source=source, error=BomError)
    raise_problems(_catalog_conflicts(spec)[:1], source=source, error=BomError)
    items = {
        item_id: CatalogItem(
            id=item_id,
            name=item.name,
            currency=item.currency,
            price_date=item.price_date,
            source=item.source,
            prices=tuple(
                PriceBreak(b.min_quantity, b.unit_price, b.estimate, b.source)
                for b in item.prices or ()
            ),
            estimate=item.estimate,
            thesis_price=item.thesis_price,
            thesis_code=item.thesis_code,
            supplier=item.supplier,
            manufacturer=item.manufacturer,
            mpn=item.mpn,
            servo=item.servo,
            pins_per_unit=item.pins_per_unit,
        )
        for item_id, item in spec.items.items()
    }
    f = spec.filament
    filament = Filament(
        id=f.id,
        name=f.name,
        material=f.material,
        density_g_cm3=f.density_g_cm3,
        price_per_kg=f.price_per_kg,
        currency=f.currency,
        price_date=f.price_date,
        estimate=f.estimate,
        source=f.source,
    )
    kits = {
        name: Kit(
            name=name,
            per=kit.per,
            parts=tuple(KitPart(p.item, p.quantity) for p in kit.parts),
            note=" ".join((kit.note or "").split()),
        )
        for name, kit in (spec.kits or {}).items()
    }
    return Catalog(currency=spec.currency, items=items, filament=filament, kits=kits, source=source)


def catalog_with_servo(
    base: str | os.PathLike[str] | None,
    *,
    servo: str,
    description: str,
    unit_price: str,
    price_date: str,
    source: str,
) -> str:
    """The YAML text of catalog ``base`` (bundled when None) plus an item pricing ``servo``.

    The new item is ``servo-<servo>`` with one price break at 1. The result is checked by
    parsing it as a catalog. Comments of ``base`` are not kept (it is re-written).

    Raises:
        BomError: ``base`` is unreadable, ``servo`` is already priced, or the price or
            date is malformed.
    """
    file = Path(base) if base is not None else default_catalog_path()
    catalog = load_catalog(file)
    if any(item.servo == servo for item in catalog.items.values()):
        raise BomError(f"the catalog already prices servo {servo!r}", source=str(file))
    data = parse_yaml(
        read_text(file, error=BomError, what="catalog"), source=str(file), error=BomError
    )
    data["items"][f"servo-{servo}"] = {
        "name": f"Servo {description or servo}",
        "servo": servo,
        "currency": catalog.currency,
        "price_date": price_date,
        "source": source,
        "prices": [{"min_quantity": 1, "unit_price": unit_price}],
    }
    text = (
        f"# hormodular parts catalog: {file.name} plus servo {servo} "
        "(written by 'hormodular bom catalog --add-servo')\n"
        + yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    )
    checked = f"{file} + servo {servo}"
    parse_catalog(parse_yaml(text, source=checked, error=BomError), source=checked)
    return text
