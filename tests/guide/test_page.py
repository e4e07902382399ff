"""The page's wiring and firmware steps for one board and for two (no CAD needed)."""

from __future__ import annotations

from typing import Any

import pytest
from lxml import html

from hormodular.guide.assembly import LinkScrews
from hormodular.guide.content import GuideContent, Joining, PrintPart, PrintSummary
from hormodular.guide.order import build_order
from hormodular.guide.page import Pictures, render_page
from hormodular.guide.wiring import robot_wiring
from hormodular.robots import load_robot


def _content(name: str) -> tuple[GuideContent, Pictures]:
    robot = load_robot(name)
    root, order = build_order(robot)
    screws = LinkScrews(((4, "ISO 7380 button head M3x12 + M3 nut"),), 0, "From inside.")
    printing = PrintSummary(
        "cad", "CAD estimates", (PrintPart("lower", 2, 22.0, None, 22.0, None, "parts/lower.stl"),),
        (), 44.0, None,
    )  # fmt: skip
    content = GuideContent(
        robot=robot.name, robot_arg=robot.name, description="", servo="futaba3003s",
        pcb="skymega", horn="round", module_count=robot.module_count, root=root,
        root_world="top up", joinings=tuple(Joining(c, screws, "top up") for c in order),
        module_steps=(), tools=(), wiring=robot_wiring(robot.joint_count), printing=printing,
        buy=(), total="1.00", currency="EUR",
        gait_description="a gait", gait_file="gait.txt", frequency_hz=1.0,
    )  # fmt: skip
    pictures = Pictures("img/x.png", "img/r.png", tuple(f"img/s{c.step}.png" for c in order))
    return content, pictures


def _xpath(tree: html.HtmlElement, query: str) -> list[Any]:
    found = tree.xpath(query)
    assert isinstance(found, list)
    return found


def _section(page: str, kind: str) -> html.HtmlElement:
    return _xpath(html.fromstring(page), f'//section[@data-kind="{kind}"]')[0]


def test_eleven_modules_need_the_slave_board_over_i2c() -> None:
    content, pictures = _content("MultiDof-11-2")
    page = render_page(content, pictures)
    wiring = _section(page, "wiring")
    rows = [r.xpath("td/text()") for r in wiring.xpath(".//table//tr[td]")]
    assert [r[0] for r in rows] == [str(k) for k in range(11)]
    assert [r[1] for r in rows] == ["master"] * 8 + ["slave"] * 3
    assert rows[8][2] == "1 (J3)" and rows[7][2] == "8 (J10)"
    text = wiring.text_content()
    assert "Slave board" in text and "J13" in text and "GND 5V SDA SCL" in text
    assert "I²C address 2" in text
    assert "slave.hex" in _section(page, "firmware").text_content()
    assert len(_xpath(html.fromstring(page), '//section[@data-kind="connection"]')) == 10


@pytest.mark.parametrize("name", ["MultiDof-7-tripod", "Kusanagi-8"])
def test_up_to_eight_modules_need_one_board(name: str) -> None:
    content, pictures = _content(name)
    page = render_page(content, pictures)
    text = _section(page, "wiring").text_content()
    assert "Slave board" not in text and "stays free" in text
    assert "slave.hex" not in _section(page, "firmware").text_content()
    run = _section(page, "run").text_content()
    assert f"hormodular robot upload {name} --port /dev/ttyUSB0 --gait gait.txt" in run


def test_the_print_version_names_files_without_linking_them() -> None:
    content, pictures = _content("Test-2")
    screen = html.fromstring(render_page(content, pictures))
    printed = html.fromstring(render_page(content, pictures, for_print=True))
    assert "parts/lower.stl" in _xpath(screen, "//a/@href")
    files = [h for h in _xpath(printed, "//a/@href") if not h.startswith("#")]
    assert files == []
    assert "lower.stl" in _xpath(printed, "//span[@class='file']/text()")
