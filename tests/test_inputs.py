"""The input layer: decoding, parsing with limits, and the pydantic-to-error adapter."""

from __future__ import annotations

import codecs
from pathlib import Path

import pytest

from hormodular.errors import HormodularError
from hormodular.inputs import (
    InputModel,
    Limits,
    Positive,
    Text,
    decode_text,
    load_document,
    parse_rows,
    parse_toml,
    parse_xml,
    parse_yaml,
    read_bytes,
    validate,
)


class SampleError(HormodularError):
    """The error class the layer is asked to raise."""


class Tab(InputModel):
    width_mm: Positive
    height_mm: Positive


class Sample(InputModel):
    name: Text
    tabs: Tab
    holes: tuple[Tab, ...] = ()


def _raises(call, *args, **kwargs) -> SampleError:
    with pytest.raises(SampleError) as caught:
        call(*args, **kwargs)
    return caught.value


def test_utf8_with_and_without_bom() -> None:
    assert decode_text("héllo".encode(), source="f", error=SampleError) == "héllo"
    with_bom = codecs.BOM_UTF8 + b"name: x"
    assert decode_text(with_bom, source="f", error=SampleError) == "name: x"


def test_bad_byte_named_by_line_and_column() -> None:
    error = _raises(decode_text, b"a: 1\nname: \xc3\xa9t\xff\n", source="f.yaml", error=SampleError)
    # line 2: "name: ét" is 8 characters before the bad byte, so column 9.
    assert error.source == "f.yaml" and error.field == "line 2 column 9"
    assert "0xff" in error.problem and "UTF-8" in error.problem


def test_utf16_is_named() -> None:
    data = codecs.BOM_UTF16_LE + "name: x".encode("utf-16-le")
    assert "UTF-16" in _raises(decode_text, data, source="f", error=SampleError).problem


def test_size_limit_and_unreadable_file(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    big.write_bytes(b"#" * 2000)
    error = _raises(read_bytes, big, error=SampleError, limits=Limits(max_bytes=1000))
    assert "larger than 1000 bytes" in error.problem
    missing = _raises(read_bytes, tmp_path / "absent.yaml", error=SampleError)
    assert "No such file" in missing.problem and missing.source.endswith("absent.yaml")
    assert "folder" in _raises(read_bytes, tmp_path, error=SampleError).problem


def test_yaml_limits() -> None:
    deep = "a: " + "[" * 40 + "]" * 40
    assert "deeper than 32" in _raises(parse_yaml, deep, source="f", error=SampleError).problem
    bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    for level in range(1, 7):
        bomb += f"a{level}: &a{level} [" + ", ".join([f"*a{level - 1}" if level > 1 else "*a"] * 10)
        bomb += "]\n"
    error = _raises(parse_yaml, bomb, source="f", error=SampleError)
    assert "alias" in error.problem
    few = "a: &a [1, 2]\nb: *a\nc: *a\n"
    assert parse_yaml(few, source="f", error=SampleError) == {"a": [1, 2], "b": [1, 2], "c": [1, 2]}
    refused = _raises(parse_yaml, few, source="f", error=SampleError, limits=Limits(max_aliases=1))
    assert "more than 1 YAML aliases" in refused.problem


def test_yaml_duplicate_key_and_syntax_error() -> None:
    error = _raises(parse_yaml, "a: 1\nb: 2\na: 3\n", source="f", error=SampleError)
    assert error.problem == "duplicate key 'a'" and error.field == "line 3 column 1"
    broken = _raises(parse_yaml, "a: [1, 2\n", source="f", error=SampleError)
    assert broken.problem.startswith("not valid YAML") and broken.field.startswith("line ")


def test_toml_error_names_line() -> None:
    error = _raises(parse_toml, 'a = 1\nb = "x\n', source="f.toml", error=SampleError)
    # tomllib stops at the newline that ends the unterminated string: column 7 of line 2.
    assert error.problem.startswith("not valid TOML") and error.field == "line 2 column 7"
    deep = "a = " + "[" * 40 + "]" * 40
    assert "deeper" in _raises(parse_toml, deep, source="f", error=SampleError).problem


def test_xml_entities_are_refused_and_never_expanded() -> None:
    bomb = (
        '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa">'
        '<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;">]>'
        "<r>&c;</r>"
    )
    assert "DOCTYPE" in _raises(parse_xml, bomb, source="f.xml", error=SampleError).problem
    external = '<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]><r>&x;</r>'
    assert "DOCTYPE" in _raises(parse_xml, external, source="f.xml", error=SampleError).problem
    error = _raises(parse_xml, "<r><a></r>", source="f.xml", error=SampleError, hint="(closed?)")
    assert error.problem.startswith("malformed XML") and error.problem.endswith("(closed?)")
    assert error.field is not None and error.field.startswith("line 1 column ")
    deep = "<a>" * 40 + "</a>" * 40
    assert "deeper" in _raises(parse_xml, deep, source="f.xml", error=SampleError).problem


def test_every_field_problem_at_once_with_did_you_mean() -> None:
    data = {"name": "", "tabs": {"widht_mm": 3, "height_mm": True}, "holes": [{"x": 1}, 3]}
    error = _raises(validate, Sample, data, source="s.yaml", error=SampleError)
    assert error.source == "s.yaml" and error.field is None
    assert error.problem.startswith("7 problems: ")
    assert "name: must be a non-empty string" in error.problem
    assert "tabs.widht_mm: unknown field; did you mean width_mm? (it is missing)" in error.problem
    assert "tabs.width_mm: missing" not in error.problem
    assert "tabs.height_mm: must be a number, got True" in error.problem
    assert "holes[0].x: unknown field (known: height_mm, width_mm)" in error.problem
    assert "holes[0].width_mm: missing field" in error.problem
    assert "holes[1]: must be a mapping of fields" in error.problem


def test_one_problem_names_its_field() -> None:
    data = {"name": "x", "tabs": {"width_mm": float("nan"), "height_mm": 1}}
    error = _raises(validate, Sample, data, source="s.yaml", error=SampleError)
    assert error.field == "tabs.width_mm" and error.problem == "must be finite, got nan"
    negative = {"name": "x", "tabs": {"width_mm": -1, "height_mm": 1}}
    assert _raises(validate, Sample, negative, source="s", error=SampleError).problem == (
        "must be positive, got -1"
    )


def test_a_file_that_is_not_a_mapping(tmp_path: Path) -> None:
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    error = _raises(load_document, Sample, path, error=SampleError)
    assert error.problem == "the file must hold a mapping of fields, got a list"
    path.write_text("")
    assert "empty file" in _raises(load_document, Sample, path, error=SampleError).problem


def test_load_document_yaml_and_toml(tmp_path: Path) -> None:
    yaml_file = tmp_path / "s.yaml"
    yaml_file.write_text("name: a\ntabs: {width_mm: 2, height_mm: 3.5}\n")
    toml_file = tmp_path / "s.toml"
    toml_file.write_text('name = "a"\n[tabs]\nwidth_mm = 2\nheight_mm = 3.5\n')
    assert load_document(Sample, yaml_file, error=SampleError) == load_document(
        Sample, toml_file, error=SampleError
    )


def test_octave_rows() -> None:
    text = "# header\n1 2 3 # comment\n\n4 5 6\n"
    assert parse_rows(text, columns=3, what="a b c", source="t", error=SampleError) == [
        (2, [1.0, 2.0, 3.0]),
        (4, [4.0, 5.0, 6.0]),
    ]
    error = _raises(
        parse_rows, "1 2\n1 nan 3\n", columns=2, what="a b", source="t", error=SampleError
    )
    assert error.field == "line 2"


def test_the_docs_example_prints_what_the_page_says() -> None:
    import ast
    import re

    page = (Path(__file__).resolve().parents[1] / "docs" / "inputs.md").read_text("utf-8")
    block = next(b for b in re.findall(r"```python\n(.*?)```", page, re.S) if "robot_from_" in b)
    namespace: dict[str, object] = {}
    checked = 0
    for statement in ast.parse(block).body:
        source = ast.get_source_segment(block, statement) or ""
        line = block.splitlines()[statement.end_lineno - 1]
        if isinstance(statement, ast.Expr) and "  # " in line:
            expected = ast.literal_eval(line.split("  # ", 1)[1])
            assert eval(source, namespace) == expected
            checked += 1
        else:
            exec(source, namespace)
    assert checked == 2
