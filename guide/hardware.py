"""The hardware of a step in words: screw labels, counts and the tools they need."""

from __future__ import annotations

import functools
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from importlib import resources

import yaml

from hormodular.cad.fasteners import KIND_NAMES, Fastener
from hormodular.guide.errors import GuideError


def screw_label(fastener: Fastener) -> str:
    """``"ISO 7380 button head M3x12"``."""
    kind = KIND_NAMES.get(fastener.screw.kind, fastener.screw.kind)
    return f"{kind} {fastener.screw.size}x{fastener.length_mm:g}"


def fastener_label(fastener: Fastener) -> str:
    """The screw with what it carries: ``"ISO 7380 button head M3x12 + M3 nut"``."""
    label = screw_label(fastener)
    if fastener.washer is not None:
        label += f" with an {fastener.washer.size} washer under the head"
    if fastener.nut is not None:
        label += f" + {fastener.nut.spec.size} nut"
    elif fastener.screw.self_tapping:
        label += " (cuts its own thread: no nut)"
    else:
        label += " (into the printed core hole: no nut)"
    return label


def counted(fasteners: Iterable[Fastener]) -> list[tuple[int, str]]:
    """``[(count, label)]`` of identical fasteners, in first-seen order."""
    counts = Counter(fastener_label(f) for f in fasteners)
    return [(n, label) for label, n in counts.items()]


@dataclass(frozen=True)
class Tool:
    """One tool and what it is for."""

    tool: str
    purpose: str


@functools.lru_cache(maxsize=1)
def _tools_data() -> dict:
    text = resources.files("hormodular.guide").joinpath("data/tools.yaml").read_text("utf-8")
    return yaml.safe_load(text)


def tools_for(fasteners: Iterable[Fastener]) -> list[Tool]:
    """The drivers and spanners ``fasteners`` need, then the tools every build needs.

    Raises:
        GuideError: a screw kind or size the tool table does not know.
    """
    data = _tools_data()
    drives: dict[str, list[str]] = {}
    spanners: dict[str, list[str]] = {}
    for fastener in fasteners:
        screw = fastener.screw
        try:
            drive = data["drives"][screw.kind][screw.size]
        except KeyError:
            raise GuideError(
                f"no driver known for {screw.kind} {screw.size}",
                source="guide/data/tools.yaml",
                field="drives",
            ) from None
        drives.setdefault(drive, [])
        if screw_label(fastener) not in drives[drive]:
            drives[drive].append(screw_label(fastener))
        if fastener.nut is None and not screw.self_tapping:
            key = f"tap {screw.size}"
            spanners.setdefault(key, [])
            if screw_label(fastener) not in spanners[key]:
                spanners[key].append(f"{screw_label(fastener)}'s printed core hole")
        if fastener.nut is not None:
            spec = fastener.nut.spec
            key = f"spanner or nut driver {spec.across_flats_mm:g} mm"
            spanners.setdefault(key, [])
            if f"{spec.size} nuts" not in spanners[key]:
                spanners[key].append(f"{spec.size} nuts")
    tools = [Tool(name, ", ".join(sorted(uses))) for name, uses in sorted(drives.items())]
    tools += [Tool(name, ", ".join(uses)) for name, uses in sorted(spanners.items())]
    tools += [Tool(entry["tool"], entry["for"]) for entry in data["always"]]
    return tools
