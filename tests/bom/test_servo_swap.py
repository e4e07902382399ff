"""Changing the servo: the cost difference computed by hand from catalog and parts.json."""

from __future__ import annotations

import json
from decimal import Decimal
from pathlib import Path

import yaml

from hormodular.bom import bom_report, default_catalog_path


def _unit(catalog: dict, item: str) -> Decimal:
    return Decimal(catalog["items"][item]["prices"][0]["unit_price"])


def _printed_mass_g(path: Path, catalog_density: Decimal) -> Decimal:
    """Lower half + heaviest upper half, in grams of the catalog's filament."""
    data = json.loads(path.read_text())
    parts = {p["name"]: Decimal(repr(p["mass_g"])) for p in data["parts"]}
    upper = max(mass for name, mass in parts.items() if name.startswith("upper"))
    cad_density = Decimal(repr(data["material"]["density_g_cm3"]))
    return (parts["lower"] + upper) * catalog_density / cad_density


def _hardware_cost(catalog: dict, path: Path, robot: str) -> Decimal:
    """Screws, nuts and washers of one robot from the CAD's fastener list, catalog prices.

    Each module takes its own (tab, pivot) fasteners; each link the four fasteners of
    the face joined to the other module's back (connector 2 when both are backs).
    """
    from hormodular.robots import load_robot

    entries = json.loads(path.read_text())["fasteners"]

    def cost(entry: dict) -> Decimal:
        ids = [f"{entry['kind']}-{entry['size'].lower()}x{entry['length_mm']:g}"]
        for what, standard in (("nut", "iso4032"), ("washer", "iso7089")):
            if entry.get(what):
                size = entry[what]["size"].lower()
                ids.append(f"m3-{what}" if size == "m3" else f"{standard}-{size}")
        return sum((_unit(catalog, i) for i in ids), Decimal(0))

    model = load_robot(robot)
    total = len(model.modules) * sum(
        (cost(e) for e in entries if e.get("connector") is None), Decimal(0)
    )
    for link in model.links:
        face = link.connector if link.remote_connector == 2 else link.remote_connector
        total += sum(cost(e) for e in entries if e.get("connector") == face)
    return total


def test_sg90_lowers_cost_by_servo_difference_plus_filament_saved(parts_json) -> None:
    catalog = yaml.safe_load(default_catalog_path().read_text(encoding="utf-8"))
    futaba = bom_report("MultiDof-7-tripod", parts_json=parts_json["futaba3003s"])
    sg90 = bom_report(
        "MultiDof-7-tripod", servo="towerpro-sg90", parts_json=parts_json["towerpro-sg90"]
    )
    # 7 modules: below every price break (10 servos, 100 screws/nuts/washers); the
    # hardware comes from each servo's CAD fastener list (the fastener audit).
    servo_saving = _unit(catalog, "futaba-s3003") - _unit(catalog, "towerpro-sg90")
    density = Decimal(catalog["filament"]["density_g_cm3"])
    grams_saved = _printed_mass_g(parts_json["futaba3003s"], density) - _printed_mass_g(
        parts_json["towerpro-sg90"], density
    )
    filament_saving = grams_saved * Decimal(catalog["filament"]["price_per_kg"]) / 1000
    fastener_saving = _hardware_cost(
        catalog, parts_json["futaba3003s"], "MultiDof-7-tripod"
    ) - _hardware_cost(catalog, parts_json["towerpro-sg90"], "MultiDof-7-tripod")
    expected = 7 * (servo_saving + filament_saving) + fastener_saving
    assert grams_saved > 0
    assert abs(futaba.priced.total_exact - sg90.priced.total_exact - expected) < Decimal("1e-15")
    assert abs((futaba.total - sg90.total) - expected) <= Decimal("0.01")
