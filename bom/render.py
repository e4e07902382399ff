"""Render a :class:`~hormodular.bom.report.BomReport` as JSON, Markdown or CSV."""

from __future__ import annotations

import csv
import io
import json
from decimal import Decimal

from hormodular.bom.money import format_money, format_quantity
from hormodular.bom.report import BomReport

FORMATS = ("json", "md", "csv", "html")
CSV_COLUMNS = ("kind", "assembly", "group", "item", "quantity", "unit_price", "total", "basis")


def render(report: BomReport, fmt: str) -> str:
    """The report as text in format ``fmt`` (one of :data:`FORMATS`)."""
    if fmt == "json":
        return render_json(report)
    if fmt == "md":
        return render_markdown(report)
    if fmt == "csv":
        return render_csv(report)
    if fmt == "html":
        from hormodular.bom.html import render_html

        return render_html(report)
    raise ValueError(f"unknown format {fmt!r}")


def render_json(report: BomReport) -> str:
    """One JSON object (the report document of docs/bom.md) and a newline."""
    return json.dumps(report.to_json(), indent=2) + "\n"


def title(report: BomReport) -> str:
    """One-line headline of the report."""
    robots = "1 robot" if report.quantity == 1 else f"{report.quantity} robots"
    return f"BOM of {report.robot} ({robots}, servo {report.servo}, {report.pricing} pricing)"


def share(part: Decimal, whole: Decimal) -> str:
    """``part`` as a percentage of ``whole`` with one decimal."""
    if whole == 0:
        return "0.0 %"
    return f"{(part * 100 / whole).quantize(Decimal('0.1'))} %"


def item_label(item: str, estimate: bool) -> str:
    """An item name, marked when its price is an estimate."""
    return f"{item} (estimate)" if estimate else item


def render_markdown(report: BomReport) -> str:
    """A Markdown document: summary table, one table per assembly, notes."""
    cur = report.currency
    out = [f"# {title(report)}", "", f"**Total: {format_money(report.total)} {cur}**", ""]
    out += [
        f"| assembly | quantity | unit ({cur}) | total ({cur}) | share |",
        "|---|---:|---:|---:|---:|",
    ]
    for a in report.priced.assemblies:
        out.append(
            f"| {a.name} | {a.quantity} | {format_money(a.unit)} | {format_money(a.total)} "
            f"| {share(a.total, report.total)} |"
        )
    out.append(f"| **total** | | | **{format_money(report.total)}** | 100.0 % |")
    for a in report.priced.assemblies:
        out += ["", f"## {a.name} x {a.quantity}", ""]
        if a.note:
            out += [f"_{a.note}_", ""]
        out += [
            f"| group | item | quantity | unit price ({cur}) | total ({cur}) | price basis |",
            "|---|---|---:|---:|---:|---|",
        ]
        for line in report.priced.lines:
            if line.assembly != a.name:
                continue
            out.append(
                f"| {line.group} | {item_label(line.item, line.estimate)} "
                f"| {format_quantity(line.quantity)} | {format_money(line.unit_price)} "
                f"| {format_money(line.total)} | {line.basis} |"
            )
        out.append(f"| | **subtotal** | | | **{format_money(a.total)}** | |")
    out += ["", "## Notes", ""]
    out += [f"- {note}" for note in report.notes]
    return "\n".join(out) + "\n"


def render_csv(report: BomReport) -> str:
    """CSV with one row per line, one ``subtotal`` row per assembly, a ``total`` and notes."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for line in report.priced.lines:
        writer.writerow(
            (
                "line",
                line.assembly,
                line.group,
                item_label(line.item, line.estimate),
                format_quantity(line.quantity),
                format_money(line.unit_price),
                format_money(line.total),
                line.basis,
            )
        )
    for a in report.priced.assemblies:
        writer.writerow(
            (
                "subtotal",
                a.name,
                "",
                "",
                a.quantity,
                format_money(a.unit),
                format_money(a.total),
                "",
            )
        )
    writer.writerow(
        ("total", "", "", report.robot, report.quantity, "", format_money(report.total), "")
    )
    for note in report.notes:
        writer.writerow(("note", "", "", note, "", "", "", ""))
    return buffer.getvalue()
