"""Text in, plain data out: YAML, TOML and XML parsed with limits.

* YAML: the safe loader (libyaml's when present); a first pass over the parser's events
  refuses nesting deeper than ``Limits.max_depth``, more than ``Limits.max_aliases``
  aliases, more than ``Limits.max_nodes`` values once aliases are expanded (an alias
  bomb) and a key written twice in one mapping.
* TOML: :mod:`tomllib`, then the same depth limit.
* XML: lxml with entity expansion off, no network and no DTD; a document that declares
  a DTD (where entity bombs live) is refused outright.

Every problem raises the caller's error class naming the file and, where known, the
line and column.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterator
from typing import Any

import yaml
from lxml import etree

from hormodular.errors import HormodularError
from hormodular.inputs.read import DEFAULT_LIMITS, Limits

#: libyaml's safe loader when PyYAML was built with it (about 10x faster), else PyYAML's.
_YAML_LOADER: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
#: Suffixes read as TOML; every other description file is YAML.
TOML_SUFFIXES = frozenset({".toml"})


def _yaml_where(exc: yaml.YAMLError) -> str | None:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    return None if mark is None else f"line {mark.line + 1} column {mark.column + 1}"


def _yaml_problem(exc: yaml.YAMLError) -> str:
    if isinstance(exc, yaml.MarkedYAMLError):
        words = [w for w in (exc.context, exc.problem) if w]
        return "; ".join(words) or type(exc).__name__
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def _check_yaml_events(
    text: str, *, source: str, error: type[HormodularError], limits: Limits
) -> None:
    """Walk the parser's events once, refusing what would be costly or ambiguous to load."""
    # Each open collection: [anchor, expanded value count, keys seen (mappings), expecting key]
    stack: list[list[Any]] = []
    sizes: dict[str, int] = {}
    aliases = 0
    total = 0

    def fail(problem: str, event: yaml.Event) -> HormodularError:
        mark = event.start_mark
        where = None if mark is None else f"line {mark.line + 1} column {mark.column + 1}"
        return error(problem, source=source, field=where)

    def count(n: int, event: yaml.Event) -> None:
        nonlocal total
        if stack:
            stack[-1][1] += n
            reached = stack[-1][1]
        else:
            total += n
            reached = total
        if reached > limits.max_nodes:
            raise fail(
                f"more than {limits.max_nodes} values once aliases are expanded (an alias bomb?)",
                event,
            )

    def key_position(event: yaml.Event) -> None:
        """Note a mapping key (refusing a repeat), or flip to the value position."""
        if not stack or stack[-1][2] is None:
            return
        top = stack[-1]
        if top[3]:
            if isinstance(event, yaml.ScalarEvent):
                if event.value in top[2]:
                    raise fail(f"duplicate key {event.value!r}", event)
                top[2].add(event.value)
        top[3] = not top[3]

    for event in yaml.parse(text, Loader=_YAML_LOADER):
        if isinstance(event, yaml.AliasEvent):
            key_position(event)
            aliases += 1
            if aliases > limits.max_aliases:
                raise fail(f"more than {limits.max_aliases} YAML aliases", event)
            count(sizes.get(event.anchor or "", 1), event)
        elif isinstance(event, yaml.ScalarEvent):
            key_position(event)
            if event.anchor:
                sizes[event.anchor] = 1
            count(1, event)
        elif isinstance(event, yaml.SequenceStartEvent | yaml.MappingStartEvent):
            key_position(event)
            if len(stack) >= limits.max_depth:
                raise fail(f"nested deeper than {limits.max_depth} levels", event)
            is_mapping = isinstance(event, yaml.MappingStartEvent)
            stack.append([event.anchor, 1, set() if is_mapping else None, True])
        elif isinstance(event, yaml.SequenceEndEvent | yaml.MappingEndEvent):
            anchor, size, _, _ = stack.pop()
            if anchor:
                sizes[anchor] = size
            count(size, event)


def parse_yaml(
    text: str, *, source: str, error: type[HormodularError], limits: Limits = DEFAULT_LIMITS
) -> Any:
    """The value of a single-document YAML text (``None`` for an empty one).

    Raises:
        error: "not valid YAML" with the line and column, or a limit that was exceeded.
    """
    try:
        _check_yaml_events(text, source=source, error=error, limits=limits)
        return yaml.load(text, Loader=_YAML_LOADER)
    except yaml.YAMLError as exc:
        raise error(
            f"not valid YAML: {_yaml_problem(exc)}", source=source, field=_yaml_where(exc)
        ) from None


def _containers(value: Any) -> Iterator[Any]:
    if isinstance(value, dict):
        yield from value.values()
    elif isinstance(value, list):
        yield from value


def check_depth(
    value: Any, *, source: str, error: type[HormodularError], limits: Limits = DEFAULT_LIMITS
) -> None:
    """Refuse plain data (dicts and lists) nested deeper than ``limits.max_depth``."""
    pending = [(value, 0)]
    while pending:
        item, depth = pending.pop()
        if not isinstance(item, dict | list):
            continue
        if depth >= limits.max_depth:
            raise error(f"nested deeper than {limits.max_depth} levels", source=source)
        pending.extend((child, depth + 1) for child in _containers(item))


_TOML_AT = re.compile(r"\s*\(at line (\d+), column (\d+)\)$")


def parse_toml(
    text: str, *, source: str, error: type[HormodularError], limits: Limits = DEFAULT_LIMITS
) -> dict[str, Any]:
    """The table of a TOML text.

    Raises:
        error: "not valid TOML" with the line and column, or nesting beyond the limit.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        at = _TOML_AT.search(message)
        where = f"line {at.group(1)} column {at.group(2)}" if at else None
        problem = _TOML_AT.sub("", message) or "malformed"
        raise error(f"not valid TOML: {problem}", source=source, field=where) from None
    except RecursionError:
        raise error(f"nested deeper than {limits.max_depth} levels", source=source) from None
    check_depth(data, source=source, error=error, limits=limits)
    return data


def parse_document(
    text: str,
    *,
    suffix: str,
    source: str,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
) -> Any:
    """TOML for a ``.toml`` suffix, else YAML (see :func:`parse_yaml`, :func:`parse_toml`)."""
    if suffix.lower() in TOML_SUFFIXES:
        return parse_toml(text, source=source, error=error, limits=limits)
    return parse_yaml(text, source=source, error=error, limits=limits)


_LXML_AT = re.compile(r",? line \d+, column \d+$")


def parse_xml(
    text: str,
    *,
    source: str,
    error: type[HormodularError],
    limits: Limits = DEFAULT_LIMITS,
    hint: str = "",
) -> etree._Element:
    """The root element of an XML text (comments and processing instructions dropped).

    Args:
        hint: appended to a syntax error's message (``(is every <Module> closed?)``).

    Raises:
        error: "malformed XML" with the line and column, a DTD, or nesting beyond the
            limit.
    """
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
        encoding="utf-8",
    )
    try:
        root = etree.fromstring(text.encode("utf-8"), parser=parser)
    except etree.XMLSyntaxError as exc:
        line, column = exc.position
        problem = _LXML_AT.sub("", exc.msg or "malformed").strip()
        suffix = f" {hint}" if hint else ""
        raise error(
            f"malformed XML, {problem}{suffix}",
            source=source,
            field=f"line {line} column {column}",
        ) from None
    if root.getroottree().docinfo.internalDTD is not None:
        raise error(
            "a DOCTYPE is not allowed (entities are never expanded); remove it",
            source=source,
            field="DOCTYPE",
        )
    pending = [(root, 0)]
    while pending:
        element, depth = pending.pop()
        if depth >= limits.max_depth:
            raise error(
                f"nested deeper than {limits.max_depth} levels",
                source=source,
                field=f"line {element.sourceline}",
            )
        pending.extend((child, depth + 1) for child in element)
    return root
