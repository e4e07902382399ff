"""``hormodular bom``: cost reports (``report``) and the parts catalog (``catalog``)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``bom`` command group."""
    parser = subparsers.add_parser("bom", help="bill of materials and cost reports")
    commands = parser.add_subparsers(dest="bom_command", metavar="COMMAND", required=True)

    report = commands.add_parser("report", help="price a robot: line items, subtotals, total")
    report.add_argument("robot", help="bundled robot name or robot file")
    servo = report.add_mutually_exclusive_group()
    servo.add_argument("--servo", default="futaba3003s", help="servo model (default futaba3003s)")
    servo.add_argument(
        "--servo-file",
        type=Path,
        help="servo description file (priced by the catalog item for its name; see "
        "'bom catalog --add-servo')",
    )
    report.add_argument(
        "--quantity", type=int, default=1, metavar="N", help="price N robots (price breaks)"
    )
    report.add_argument(
        "--pricing",
        choices=("catalog", "thesis"),
        default="catalog",
        help="catalog: CAD masses and catalog prices (default); thesis: appendix A exactly",
    )
    report.add_argument("--format", choices=("json", "md", "csv", "html"), default="md")
    report.add_argument("--out", type=Path, default=None, help="write here instead of stdout")
    report.add_argument(
        "--catalog", type=Path, default=None, help="catalog YAML (default: bundled)"
    )
    report.add_argument(
        "--chart", type=Path, default=None, help="also write the cost-share chart as SVG here"
    )
    report.add_argument(
        "--parts-json",
        type=Path,
        default=None,
        help="CAD parts.json of the servo (default: build the CAD parts)",
    )
    masses = report.add_mutually_exclusive_group()
    masses.add_argument(
        "--print-plan",
        type=Path,
        default=None,
        help="weigh the printed halves with PrusaSlicer's grams from this print.json "
        "(hormodular cad print) or its folder",
    )
    masses.add_argument(
        "--slice",
        action="store_true",
        help="slice the printed halves with PrusaSlicer now (CAD estimate without it)",
    )
    report.set_defaults(func=run_report)

    catalog = commands.add_parser("catalog", help="list the catalog's items and prices")
    catalog.add_argument(
        "--catalog", type=Path, default=None, help="catalog YAML (default: bundled)"
    )
    catalog.add_argument("--json", action="store_true", help="one JSON object on stdout")
    catalog.add_argument(
        "--path", action="store_true", help="print the catalog file's path (to copy and edit it)"
    )
    catalog.add_argument(
        "--add-servo",
        type=Path,
        metavar="SERVO_FILE",
        help="write the catalog plus a price for this servo file's servo to --out",
    )
    catalog.add_argument("--price", metavar="EUR", help="--add-servo: unit price in EUR")
    catalog.add_argument(
        "--price-date", metavar="YYYY-MM-DD", help="--add-servo: date of the price (today)"
    )
    catalog.add_argument(
        "--source", default="entered by the user", help="--add-servo: where the price is from"
    )
    catalog.add_argument("--out", type=Path, help="--add-servo: catalog file to write")
    catalog.set_defaults(func=run_catalog)


def run_report(args: argparse.Namespace) -> int:
    """Compute one report and print or write it."""
    from hormodular.bom.catalog import load_catalog
    from hormodular.bom.errors import BomError
    from hormodular.bom.render import render
    from hormodular.bom.report import bom_report
    from hormodular.fileio import write_text_atomic

    if args.quantity < 1:
        raise BomError("must be at least 1", field="--quantity")
    if args.parts_json is not None and not args.parts_json.is_file():
        # Only the build stage may fall back to building the CAD; a file the user names
        # must exist, or the report would silently weigh other parts.
        raise BomError("no such file", source=str(args.parts_json), field="--parts-json")
    if args.print_plan is not None and not args.print_plan.exists():
        raise BomError("no such file or folder", source=str(args.print_plan), field="--print-plan")
    if args.servo_file is not None and not args.servo_file.is_file():
        raise BomError("no such file", source=str(args.servo_file), field="--servo-file")
    catalog = load_catalog(args.catalog)
    report = bom_report(
        args.robot,
        servo=str(args.servo_file) if args.servo_file else args.servo,
        quantity=args.quantity,
        pricing=args.pricing,
        catalog=catalog,
        parts_json=args.parts_json,
        print_plan=args.print_plan,
        slice_parts=args.slice,
    )
    text = render(report, args.format)
    if args.chart is not None:
        from hormodular.bom.html import cost_share_svg

        write_text_atomic(args.chart, cost_share_svg(report) + "\n")
    if args.out is None:
        sys.stdout.write(text)
    else:
        write_text_atomic(args.out, text)
        print(f"wrote {args.out} (total {report.total} {report.currency})", file=sys.stderr)
    return 0


def run_catalog(args: argparse.Namespace) -> int:
    """Print every catalog item with its price breaks."""
    from hormodular.bom.catalog import load_catalog
    from hormodular.bom.money import format_money

    if args.add_servo is not None:
        return _add_servo(args)
    catalog = load_catalog(args.catalog)
    if args.path:
        print(catalog.source)
        return 0
    rows: list[dict[str, Any]] = [
        {
            "id": item.id,
            "name": item.name,
            "mpn": item.mpn,
            "supplier": item.supplier,
            "currency": item.currency,
            "price_date": item.price_date.isoformat(),
            "estimate": item.estimate,
            "prices": [
                {
                    "min_quantity": b.min_quantity,
                    "unit_price": format_money(b.unit_price),
                    "estimate": b.estimate or item.estimate,
                }
                for b in item.prices
            ],
            "thesis_price": None if item.thesis_price is None else format_money(item.thesis_price),
        }
        for item in catalog.items.values()
    ]
    filament = catalog.filament
    if args.json:
        print(
            json.dumps(
                {
                    "currency": catalog.currency,
                    "filament": {
                        "name": filament.name,
                        "price_per_kg": format_money(filament.price_per_kg),
                        "density_g_cm3": f"{filament.density_g_cm3:f}",
                        "price_date": filament.price_date.isoformat(),
                        "estimate": filament.estimate,
                    },
                    "items": rows,
                }
            )
        )
        return 0
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"parts catalog ({catalog.source})")
    for column in ("id", "name", "MPN", "price breaks (EUR)", "date"):
        table.add_column(column)
    for row in rows:
        breaks = ", ".join(
            f"{p['min_quantity']}+: {p['unit_price']}{'*' if p['estimate'] else ''}"
            for p in row["prices"]
        )
        table.add_row(row["id"], row["name"], row["mpn"] or "", breaks, row["price_date"])
    table.add_row(
        filament.id,
        filament.name,
        "",
        f"{format_money(filament.price_per_kg)}/kg{'*' if filament.estimate else ''}",
        filament.price_date.isoformat(),
    )
    console = Console(file=sys.stdout, width=160)
    console.print(table)
    console.print("* estimate, not a quote")
    return 0


def _add_servo(args: argparse.Namespace) -> int:
    """``bom catalog --add-servo FILE --price EUR --out CATALOG``."""
    import datetime as dt

    from hormodular.bom.catalog import catalog_with_servo
    from hormodular.bom.errors import BomError
    from hormodular.cad import load_servo
    from hormodular.fileio import write_text_atomic

    if args.price is None or args.out is None:
        raise BomError("--add-servo needs --price EUR and --out CATALOG", field="--add-servo")
    servo = load_servo(args.add_servo)
    text = catalog_with_servo(
        args.catalog,
        servo=servo.name,
        description=servo.description,
        unit_price=args.price,
        price_date=args.price_date or dt.date.today().isoformat(),
        source=args.source,
    )
    write_text_atomic(args.out, text)
    print(f"wrote {args.out} (servo {servo.name} at {args.price} EUR)")
    return 0
