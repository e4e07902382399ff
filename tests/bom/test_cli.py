"""``hormodular bom``: errors name the item and exit with status 2."""

from __future__ import annotations

import json
from decimal import Decimal
from pathlib import Path

import pytest
import yaml

from hormodular.bom import default_catalog_path
from hormodular.cli import main


def test_unknown_servo_exits_2_naming_it(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bom", "report", "MultiDof-11-2", "--servo", "servo-x9", "--format", "json"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hormodular: error:") and "servo-x9" in err


def test_missing_servo_price_exits_2_naming_the_item(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = yaml.safe_load(default_catalog_path().read_text(encoding="utf-8"))
    data["items"]["futaba-s3003"]["prices"] = []
    catalog = tmp_path / "catalog.yaml"
    catalog.write_text(yaml.safe_dump(data), encoding="utf-8")
    code = main(["bom", "report", "MultiDof-11-2", "--catalog", str(catalog), "--format", "md"])
    assert code == 2
    assert "futaba-s3003" in capsys.readouterr().err


def test_quantity_below_one_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bom", "report", "MultiDof-11-2", "--quantity", "0"]) == 2
    assert "--quantity" in capsys.readouterr().err


def test_catalog_listing_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bom", "catalog", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    ids = {item["id"] for item in data["items"]}
    assert {"futaba-s3003", "towerpro-sg90", "atmega328p-au", "lipo-3s-2200"} <= ids
    assert data["filament"]["price_per_kg"] == "20.00"


def test_a_named_parts_json_that_is_missing_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = tmp_path / "parts.json"
    arguments = ["bom", "report", "MultiDof-7-tripod", "--parts-json", str(missing)]
    assert main([*arguments, "--format", "json"]) == 2
    captured = capsys.readouterr()
    assert captured.err.strip() == f"hormodular: error: {missing}: --parts-json: no such file"
    assert captured.out == ""


def test_a_bad_catalog_file_exits_2_naming_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = tmp_path / "catalog.yaml"
    assert main(["bom", "report", "Test-2", "--catalog", str(missing), "--format", "csv"]) == 2
    assert capsys.readouterr().err.startswith(f"hormodular: error: {missing}: ")


def test_an_own_servo_file_is_priced_from_a_catalog_entry_added_by_one_command(
    tmp_path, capsys
) -> None:
    from hormodular.bom.catalog import load_catalog

    servo = tmp_path / "servo.yaml"
    bundled = Path(__file__).resolve().parents[2] / "cad" / "data" / "servos" / "towerpro-sg90.yaml"
    servo.write_text(bundled.read_text().replace("name: towerpro-sg90", "name: my-sg90"))
    argv = ["bom", "report", "Kusanagi-2", "--servo-file", str(servo), "--format", "json"]
    assert main(argv) == 2
    assert "bom catalog --add-servo" in capsys.readouterr().err  # says how to price it
    totals = {}
    for price in ("3.10", "4.10"):
        catalog = tmp_path / f"catalog-{price}.yaml"
        add = ["bom", "catalog", "--add-servo", str(servo), "--price", price, "--out", str(catalog)]
        assert main(add) == 0
        assert load_catalog(catalog).servo_item("my-sg90").prices[0].unit_price == Decimal(price)
        capsys.readouterr()
        assert main([*argv, "--catalog", str(catalog)]) == 0
        totals[price] = Decimal(json.loads(capsys.readouterr().out)["total"])
    # Two modules, one servo each: one euro more per servo is two euros more per robot.
    assert totals["4.10"] - totals["3.10"] == Decimal("2.00")
    assert main([*add[:-1], str(tmp_path / "again.yaml"), "--catalog", str(catalog)]) == 2
    assert "already prices servo 'my-sg90'" in capsys.readouterr().err
