"""The guide as one HTML page: a ``<section class="step">`` per step, no scripts.

The same page is printed to PDF; its print version (``for_print=True``) writes links to
files as plain names, since a printed link to a local file leads nowhere (links inside
the page stay links: Chromium keeps them in the PDF).
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from dataclasses import dataclass

from hormodular.guide.content import GuideContent
from hormodular.robots.model import CONNECTOR_NAMES

#: Serial port the example commands use.
PORT = "/dev/ttyUSB0"


@dataclass(frozen=True)
class Pictures:
    """The guide's pictures, relative to its folder."""

    exploded: str
    robot: str
    steps: tuple[str, ...]


@dataclass(frozen=True)
class Section:
    """One step of the guide."""

    id: str
    kind: str
    title: str
    body: str


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def plural(count: int, word: str) -> str:
    """``"1 plate"``, ``"2 plates"``."""
    return f"{count} {word}{'' if count == 1 else 's'}"


class _Writer:
    """Renders the content into sections; file links become plain names for print."""

    def __init__(self, content: GuideContent, pictures: Pictures, *, for_print: bool):
        self.c = content
        self.p = pictures
        self.for_print = for_print

    def file(self, path: str, label: str | None = None) -> str:
        text = _e(label or path)
        if self.for_print:
            return f'<span class="file">{text}</span>'
        return f'<a href="{_e(path)}">{text}</a>'

    @staticmethod
    def figure(src: str, alt: str, caption: str) -> str:
        return (
            f'<figure><img src="{_e(src)}" alt="{_e(alt)}">'
            f"<figcaption>{_e(caption)}</figcaption></figure>"
        )

    @staticmethod
    def table(head: Sequence[str], rows: Sequence[Sequence[str]], *, numeric: set[int]) -> str:
        cells = "".join(
            f"<th{' class=n' if i in numeric else ''}>{h}</th>" for i, h in enumerate(head)
        )
        body = "".join(
            "<tr>"
            + "".join(
                f"<td{' class=n' if i in numeric else ''}>{cell}</td>" for i, cell in enumerate(row)
            )
            + "</tr>"
            for row in rows
        )
        return f'<div class="wide"><table><tr>{cells}</tr>{body}</table></div>'

    @staticmethod
    def commands(lines: Sequence[str]) -> str:
        return "<pre><code>" + _e("\n".join(lines)) + "</code></pre>"

    # -- sections ---------------------------------------------------------------------
    def print_section(self) -> Section:
        pr = self.c.printing
        rows = []
        for part in pr.parts:
            hours = f"{part.hours:.2f}" if part.hours is not None else "—"
            rows.append(
                [
                    self.file(part.file, f"{part.name}.stl"),
                    str(part.count),
                    f"{part.grams:.1f}",
                    hours,
                    f"{part.cad_grams:.1f}",
                    _e(f"yes: {part.supports}") if part.supports else "no",
                ]
            )
        body = [
            f"<p>Every module is one lower half and one upper half for the {_e(self.c.horn)} "
            f"horn: {self.c.module_count} of each. Figures: {_e(pr.source_text)}.</p>",
            self.table(
                ["part (STL, print pose)", "copies", "g each", "h each", "CAD g", "supports"],
                rows,
                numeric={1, 2, 3, 4},
            ),
        ]
        total = f"<p><strong>Total: {pr.total_grams:.0f} g of PLA"
        if pr.plates:
            total += f" on {plural(len(pr.plates), 'plate')}, {pr.total_hours:.1f} h of printing"
        body.append(total + ".</strong></p>")
        if pr.plates:
            plate_rows = [
                [
                    str(p.index),
                    _e(", ".join(p.parts)),
                    f"{p.grams:.1f}",
                    f"{p.hours:.2f}",
                    f"{self.file(p.gcode, 'G-code')} · {self.file(p.model, '3MF')} · "
                    f"{self.file(p.picture, 'picture')}",
                ]
                for p in pr.plates
            ]
            body.append(
                self.table(["plate", "parts", "g", "h", "files"], plate_rows, numeric={0, 2, 3})
            )
        body.append(
            f"<p>The module's measurements are in {self.file('parts/parts.json')}. "
            "Print the parts flat on their base as the STL files lie; parts marked "
            "“supports” need support material under the overhang named.</p>"
        )
        return Section("print", "print", "Print the parts", "".join(body))

    def buy_section(self) -> Section:
        cur = _e(self.c.currency)
        rows = [
            [_e(line.assembly), _e(line.item), line.quantity, line.total] for line in self.c.buy
        ]
        body = [
            f"<p>Catalog pricing of one robot with {_e(self.c.servo)} servos, the screws, nuts "
            "and washers from the CAD's fastener list. The full report with every board part "
            f"and where each price comes from: {self.file('bom.html')} "
            f"({self.file('bom.csv', 'CSV')}).</p>",
            self.table(["for", "item", "quantity", f"total ({cur})"], rows, numeric={2, 3}),
            f"<p><strong>Total: {_e(self.c.total)} {cur}</strong> (lines marked “estimate” "
            "are not quotes).</p>",
        ]
        return Section("buy", "buy", "Buy the parts", "".join(body))

    def tools_section(self) -> Section:
        rows = [[_e(t.tool), _e(t.purpose)] for t in self.c.tools]
        body = self.table(["tool", "for"], rows, numeric=set())
        return Section("tools", "tools", "Get the tools", body)

    def module_section(self) -> Section:
        items = []
        for step in self.c.module_steps:
            moves = "".join(f"<li>{_e(move)}</li>" for move in step.moves)
            note = f"<p class=note>{_e(step.note)}</p>" if step.note else ""
            items.append(
                f"<li><strong>{_e(step.action)}</strong>{note}"
                + (f"<ul>{moves}</ul>" if moves else "")
                + "</li>"
            )
        body = [
            self.figure(
                self.p.exploded,
                f"exploded {self.c.servo} module with every fastener",
                "Exploded module, each part drawn back along its insertion path: lower "
                "half (grey), servo (blue) with its tab screws and nuts, upper half (orange) "
                "with the horn and the pivot screw, the connector screws out of their holes.",
            ),
            f"<p>Build all {self.c.module_count} modules the same way (modules are identical "
            "until they are joined):</p>",
            "<ol>" + "".join(items) + "</ol>",
            "<p>Screws of one module, as listed in the steps:</p><ul>"
            + "".join(
                f"<li>{n} × {_e(label)}</li>"
                for step in self.c.module_steps
                for n, label in step.fasteners
            )
            + "</ul>",
        ]
        return Section(
            "module", "module", f"Assemble the {self.c.module_count} modules", "".join(body)
        )

    def connection_section(self, index: int) -> Section:
        joining = self.c.joinings[index]
        step = joining.connection
        screws = "".join(f"<li>{n} × {_e(label)}</li>" for n, label in joining.screws.fasteners)
        half = {0: "upper", 1: "upper", 2: "lower", 3: "upper"}
        body = [
            '<div class="split"><div>',
            f"<p><strong>Module {step.child}</strong> joins <strong>module {step.parent}"
            "</strong>: ",
            f"the <strong>{CONNECTOR_NAMES[step.parent_connector]}</strong> face of module "
            f"{step.parent} ({half[step.parent_connector]} half) meets the "
            f"<strong>{CONNECTOR_NAMES[step.child_connector]}</strong> face of module "
            f"{step.child} ({half[step.child_connector]} half).</p>",
            f"<p>Orientation: module {step.child} goes on with {_e(step.orientation_words)} "
            f"(relative orientation {step.relative_orientation}: quarter turns about the "
            f"connector's axis, as the hormone controller measures it); in the finished "
            f"robot its {_e(joining.world)}.</p>",
            "<p>Screws:</p>",
            f"<ul>{screws}</ul>",
            f"<p>{_e(joining.screws.how)}</p>",
            "</div>",
            self.figure(
                self.p.steps[index],
                f"the robot after step {step.step}: module {step.child} highlighted",
                f"Module {step.child} (dark and orange) on module {step.parent}; modules "
                "placed before are pale.",
            ),
            "</div>",
        ]
        return Section(
            f"connection-{step.step}",
            "connection",
            f"Join module {step.child} to module {step.parent}",
            "".join(body),
        )

    def wiring_section(self) -> Section:
        w = self.c.wiring
        rows = [
            [
                str(p.module),
                p.board,
                f"{p.output} ({_e(p.header)})",
                _e(p.signal),
                _e(" ".join(p.pins)),
                _e(p.supply),
            ]
            for p in w.plugs
        ]
        supplies = "; ".join(
            f"<strong>{_e(name)}</strong> ({_e(conn)}) feeds servos {1 + 4 * k}–{servos + 4 * k}"
            for k, (name, conn, servos) in enumerate(w.supplies)
        )
        body = [
            "<p>Each module's servo cable plugs into the servo output of its index (joint "
            "<em>k</em> is output <em>k</em> mod 8 + 1, the firmware's pin order), signal "
            "wire on S:</p>",
            self.table(
                ["module", "board", "output (header)", "signal pin", "pins", "supply"],
                rows,
                numeric={0},
            ),
            f"<p>Power: {supplies}; connector A also feeds the logic (through the power "
            "switch). Set the UBEC to 5 or 6 V and check it with the multimeter before "
            "plugging servos in: each input takes 4.8–6.0 V (the LiPo goes through the "
            "UBEC, never straight to the board).</p>",
        ]
        if w.boards > 1:
            pins = " ".join(w.i2c_pins)
            body.append(
                f"<p><strong>Slave board.</strong> This robot has {self.c.module_count} "
                f"modules, more than one board's 8 outputs, so a second board drives modules "
                f"8–{self.c.module_count - 1}. Join the two boards' I²C headers "
                f"{_e(w.i2c_header)} pin to pin ({_e(pins)}) with a 4-wire cable: the master "
                "relays joints 8–15 to the slave at I²C address 2. The slave board runs "
                "the slave firmware and needs its own servo supply.</p>"
            )
        else:
            body.append(
                f"<p>One board drives all {self.c.module_count} servos; its I²C header "
                f"{_e(w.i2c_header)} stays free (it joins a slave board when a robot has "
                "more than 8 modules).</p>"
            )
        if self.c.pcb == "skymega":
            body.append(
                f"<p>The board's outline is the module base's ({_e(self.c.pcb)}, 52 × 52 mm, "
                "four Ø3 holes): screw it onto a free module base; module "
                f"{self.c.root}, where the build started, keeps the servo cables short.</p>"
            )
        else:
            body.append(
                f"<p>{_e(self.c.servo)} modules are built around the {_e(self.c.pcb)} outline, "
                "too small for the 52 × 52 mm control board: the board rides on top of a "
                "module or on a tether, wired to the servos.</p>"
            )
        return Section("wiring", "wiring", "Wire the servos", "".join(body))

    def flash_section(self) -> Section:
        w = self.c.wiring
        lines = [
            "hormodular firmware build --out firmware",
            "# once per board, with an ISP programmer on the ISP header "
            f"{w.isp_header}: brown-out reset at 4.3 V",
            "avrdude -c usbasp -p m328p -U efuse:w:0xFC:m",
            f"# the firmware, through the bootloader and the FTDI cable on {w.serial_header}",
            f"avrdude -p m328p -c arduino -P {PORT} -b 115200 -U flash:w:firmware/master.hex",
        ]
        if w.boards > 1:
            lines += [
                "# the slave board, the same way with its own image",
                f"avrdude -p m328p -c arduino -P {PORT} -b 115200 -U flash:w:firmware/slave.hex",
            ]
        pins = " ".join(w.serial_pins)
        body = [
            "<p>Build the firmware (Debian's <code>gcc-avr</code>, <code>avr-libc</code>, "
            "<code>arduino-core-avr</code>) and flash it over the board's serial header "
            f"{_e(w.serial_header)} ({_e(pins)}; the USB-serial cable's DTR resets the board "
            "into its bootloader). A board without the Optiboot bootloader needs it burnt "
            f"once over {_e(w.isp_header)} (docs/firmware.md, “Flashing a real board”).</p>",
            self.commands(lines),
            "<p>No hardware yet? <code>hormodular firmware emulate</code> runs the same "
            "image in simavr and gives a serial port to try the next step on.</p>",
        ]
        return Section("flash", "firmware", "Flash the firmware", "".join(body))

    def run_section(self) -> Section:
        robot, gait, f = self.c.robot_arg, self.c.gait_file, self.c.frequency_hz
        lines = [
            f"hormodular robot upload {robot} --port {PORT} --gait {gait} --frequency {f:g} --save",
            "# or drive it from the computer for 10 s",
            f"hormodular robot run {robot} --port {PORT} --gait {gait} --frequency {f:g} --time 10",
        ]
        body = [
            f"<p>The gait: {_e(self.c.gait_description)}, at {f:g} Hz, in "
            f"{self.file(gait)}. Upload it and switch the board to autonomous mode; "
            "<code>--save</code> keeps it in EEPROM, so the robot walks again after every "
            "power-on (faded in over 2 s). Run the commands from this guide's folder.</p>",
            self.commands(lines),
            "<p>Put the robot on the floor, switch it on (power switch) and it walks. Over "
            "Bluetooth the port is <code>/dev/rfcomm0</code>. See it first in the "
            f"simulator: <code>hormodular sim view {_e(robot)} --out view</code>.</p>",
            f"<p>This guide as PDF: {self.file('guide.pdf')}.</p>",
        ]
        return Section("run", "run", "Upload the gait and run it", "".join(body))

    def sections(self) -> list[Section]:
        return [
            self.print_section(),
            self.buy_section(),
            self.tools_section(),
            self.module_section(),
            *(self.connection_section(i) for i in range(len(self.c.joinings))),
            self.wiring_section(),
            self.flash_section(),
            self.run_section(),
        ]


def page_sections(
    content: GuideContent, pictures: Pictures, *, for_print: bool = False
) -> list[Section]:
    """The guide's steps in order."""
    return _Writer(content, pictures, for_print=for_print).sections()


def render_page(content: GuideContent, pictures: Pictures, *, for_print: bool = False) -> str:
    """The guide page (``index.html``), or its print version."""
    writer = _Writer(content, pictures, for_print=for_print)
    sections = writer.sections()
    toc = "".join(f'<li><a href="#{s.id}">{_e(s.title)}</a></li>' for s in sections)
    steps = "".join(
        f'<section class="step" id="{s.id}" data-kind="{s.kind}">'
        f"<h2>Step {n}. {_e(s.title)}</h2>{s.body}</section>"
        for n, s in enumerate(sections, start=1)
    )
    title = f"Build {content.robot}"
    intro = (f"<p>{_e(content.description)}</p>" if content.description else "") + (
        f"<p>{content.module_count} modules around {_e(content.servo)} servos, "
        f"{plural(len(content.joinings), 'connection')}, "
        f"{plural(content.wiring.boards, 'control board')}. "
        f"The build starts at module {content.root} ({_e(content.root_world)} in the "
        "finished robot) and adds one module per step. Everything here is generated from "
        "the robot file, the CAD, the print plan, the BOM and the board description "
        "(hormodular guide).</p>"
    )
    return (
        "<!doctype html>\n"
        '<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{_e(title)}</title>"
        '<link rel="icon" href="data:,">'
        '<link rel="stylesheet" href="assets/guide.css"></head>'
        '<body><header class="cover">'
        f"<h1>{_e(title)}</h1>{intro}"
        + writer.figure(pictures.robot, f"{content.robot}, finished", f"{content.robot}, finished")
        + f"<nav><h2>Steps</h2><ol>{toc}</ol></nav></header><main>{steps}</main></body></html>\n"
    )
