"""The parts catalog: purchasable items with dated EUR prices, price breaks and kits.

The catalog is a YAML file (``bom/data/catalog.yaml`` by default). Every money value
in it is a quoted decimal string; :func:`load_catalog` checks each item and raises a
:class:`~hormodular.bom.errors.BomError` naming the item and field that is wrong.
"""

from __future__ import annotations

import datetime as dt
import os
from collections.abc import Mapping
from dataclasses import dataclass
from decimal import Decimal
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from hormodular.bom.errors import BomError
from hormodular.bom.money import parse_decimal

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


def load_catalog(path: str | os.PathLike[str] | None = None) -> Catalog:
    """Read and check a catalog file (the bundled one when ``path`` is None).

    Raises:
        BomError: the file is missing or unreadable, or an item lacks a price, a
            currency, a date... (the message names the item and field).
    """
    file = Path(path) if path is not None else default_catalog_path()
    source = str(file)
    try:
        # libyaml's loader when present: the pure-Python one takes ~0.3 s for this file.
        loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
        data = yaml.load(file.read_text(encoding="utf-8"), Loader=loader)
    except OSError as error:
        raise BomError(f"cannot read the catalog: {error.strerror}", source=source) from None
    except yaml.YAMLError as error:
        raise BomError(f"not valid YAML: {error}", source=source) from None
    return parse_catalog(data, source=source)


def parse_catalog(data: Any, *, source: str) -> Catalog:
    """Build a :class:`Catalog` from the parsed YAML mapping ``data``."""
    if not isinstance(data, Mapping):
        raise BomError("a catalog is a mapping with items, filament and kits", source=source)
    currency = data.get("currency")
    if currency != CATALOG_CURRENCY:
        raise BomError(
            f"catalog currency must be {CATALOG_CURRENCY}, got {currency!r}",
            source=source,
            field="currency",
        )
    raw_items = data.get("items")
    if not isinstance(raw_items, Mapping) or not raw_items:
        raise BomError("the catalog has no items", source=source, field="items")
    items = {
        str(item_id): _parse_item(str(item_id), raw, source=source)
        for item_id, raw in raw_items.items()
    }
    filament = _parse_filament(data.get("filament"), source=source)
    raw_kits = data.get("kits") or {}
    if not isinstance(raw_kits, Mapping):
        raise BomError("kits must be a mapping", source=source, field="kits")
    kits = {
        str(name): _parse_kit(str(name), raw, items, source=source)
        for name, raw in raw_kits.items()
    }
    return Catalog(currency=currency, items=items, filament=filament, kits=kits, source=source)


def _parse_item(item_id: str, raw: Any, *, source: str) -> CatalogItem:
    where = f"items.{item_id}"
    if not isinstance(raw, Mapping):
        raise BomError("an item is a mapping", source=source, field=where)
    name = _required_text(raw, "name", where, source)
    currency = _currency(raw, where, source)
    price_date = _date(raw, where, source)
    raw_prices = raw.get("prices")
    if not raw_prices:
        raise BomError(f"item {item_id!r} has no price", source=source, field=f"{where}.prices")
    if not isinstance(raw_prices, list):
        raise BomError("prices must be a list of breaks", source=source, field=f"{where}.prices")
    breaks = tuple(
        _parse_break(entry, f"{where}.prices[{i}]", source) for i, entry in enumerate(raw_prices)
    )
    minimums = [b.min_quantity for b in breaks]
    if minimums[0] != 1 or minimums != sorted(set(minimums)):
        raise BomError(
            "price breaks must start at min_quantity 1 and strictly increase",
            source=source,
            field=f"{where}.prices",
        )
    thesis_price = None
    if raw.get("thesis_price") is not None:
        thesis_price = _money(raw["thesis_price"], f"{where}.thesis_price", source)
    return CatalogItem(
        id=item_id,
        name=name,
        currency=currency,
        price_date=price_date,
        source=_required_text(raw, "source", where, source),
        prices=breaks,
        estimate=bool(raw.get("estimate", False)),
        thesis_price=thesis_price,
        thesis_code=_optional_text(raw, "thesis_code"),
        supplier=_optional_text(raw, "supplier"),
        manufacturer=_optional_text(raw, "manufacturer"),
        mpn=_optional_text(raw, "mpn"),
        servo=_optional_text(raw, "servo"),
        pins_per_unit=_optional_count(raw, "pins_per_unit", where, source),
    )


def _parse_break(raw: Any, where: str, source: str) -> PriceBreak:
    if not isinstance(raw, Mapping):
        raise BomError("a price break is {min_quantity, unit_price}", source=source, field=where)
    minimum = raw.get("min_quantity")
    if isinstance(minimum, bool) or not isinstance(minimum, int) or minimum < 1:
        raise BomError(
            "min_quantity must be a whole number >= 1", source=source, field=f"{where}.min_quantity"
        )
    if raw.get("unit_price") is None:
        raise BomError("missing price", source=source, field=f"{where}.unit_price")
    return PriceBreak(
        min_quantity=minimum,
        unit_price=_money(raw["unit_price"], f"{where}.unit_price", source),
        estimate=bool(raw.get("estimate", False)),
        source=_optional_text(raw, "source"),
    )


def _parse_filament(raw: Any, *, source: str) -> Filament:
    where = "filament"
    if not isinstance(raw, Mapping):
        raise BomError("the catalog needs a filament entry", source=source, field=where)
    density = _money(raw.get("density_g_cm3"), f"{where}.density_g_cm3", source)
    if raw.get("price_per_kg") is None:
        raise BomError("missing price", source=source, field=f"{where}.price_per_kg")
    return Filament(
        id=_required_text(raw, "id", where, source),
        name=_required_text(raw, "name", where, source),
        material=_required_text(raw, "material", where, source),
        density_g_cm3=density,
        price_per_kg=_money(raw["price_per_kg"], f"{where}.price_per_kg", source),
        currency=_currency(raw, where, source),
        price_date=_date(raw, where, source),
        estimate=bool(raw.get("estimate", False)),
        source=_required_text(raw, "source", where, source),
    )


def _parse_kit(name: str, raw: Any, items: Mapping[str, CatalogItem], *, source: str) -> Kit:
    where = f"kits.{name}"
    if not isinstance(raw, Mapping) or not isinstance(raw.get("parts"), list):
        raise BomError("a kit is {per, parts: [...]}", source=source, field=where)
    parts = []
    for i, entry in enumerate(raw["parts"]):
        field = f"{where}.parts[{i}]"
        if not isinstance(entry, Mapping) or "item" not in entry:
            raise BomError("a kit part is {item, quantity}", source=source, field=field)
        item_id = str(entry["item"])
        if item_id not in items:
            raise BomError(
                f"kit part {item_id!r} is not a catalog item (no price for it)",
                source=source,
                field=field,
            )
        try:
            quantity = parse_decimal(entry.get("quantity"), what="quantity")
        except ValueError as error:
            raise BomError(str(error), source=source, field=f"{field}.quantity") from None
        if quantity <= 0:
            raise BomError("quantity must be positive", source=source, field=f"{field}.quantity")
        parts.append(KitPart(item=item_id, quantity=quantity))
    return Kit(
        name=name,
        per=str(raw.get("per", "unit")),
        parts=tuple(parts),
        note=" ".join(str(raw.get("note", "")).split()),
    )


def _money(value: Any, field: str, source: str) -> Decimal:
    if value is None:
        raise BomError("missing value", source=source, field=field)
    try:
        amount = parse_decimal(value, what=field.rsplit(".", 1)[-1])
    except ValueError as error:
        raise BomError(str(error), source=source, field=field) from None
    if amount < 0:
        raise BomError("must not be negative", source=source, field=field)
    return amount


def _currency(raw: Mapping[str, Any], where: str, source: str) -> str:
    currency = raw.get("currency")
    if currency != CATALOG_CURRENCY:
        raise BomError(
            f"currency must be {CATALOG_CURRENCY} (no exchange rates are kept), got {currency!r}",
            source=source,
            field=f"{where}.currency",
        )
    return currency


def _date(raw: Mapping[str, Any], where: str, source: str) -> dt.date:
    value = raw.get("price_date")
    if isinstance(value, dt.date):
        return value
    try:
        return dt.date.fromisoformat(str(value))
    except ValueError:
        raise BomError(
            f"price_date must be an ISO date (YYYY-MM-DD), got {value!r}",
            source=source,
            field=f"{where}.price_date",
        ) from None


def _required_text(raw: Mapping[str, Any], key: str, where: str, source: str) -> str:
    value = raw.get(key)
    if not isinstance(value, str) or not value.strip():
        raise BomError("missing text", source=source, field=f"{where}.{key}")
    return value


def _optional_count(raw: Mapping[str, Any], key: str, where: str, source: str) -> int | None:
    value = raw.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise BomError("must be a whole number >= 1", source=source, field=f"{where}.{key}")
    return value


def _optional_text(raw: Mapping[str, Any], key: str) -> str | None:
    value = raw.get(key)
    return None if value is None else str(value)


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
    data = yaml.safe_load(file.read_text(encoding="utf-8"))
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
    parse_catalog(yaml.safe_load(text), source=f"{file} + servo {servo}")
    return text
