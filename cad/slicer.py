"""PrusaSlicer's command line: find it, load a print profile, slice a 3MF, read the G-code.

PrusaSlicer (Debian package ``prusa-slicer``) runs headless from its CLI::

    prusa-slicer --load profile.ini --dont-arrange --export-gcode -o plate.gcode plate.3mf

Filament and time come from the summary comments PrusaSlicer writes at the end of
the G-code (``; filament used [g] = 25.26``, ``; estimated printing time (normal
mode) = 3h 2m 28s``). A slice that PrusaSlicer refuses or warns about (``print
warning: Empty layer between ...``) raises :class:`SlicerError` with its message.
"""

from __future__ import annotations

import functools
import hashlib
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from hormodular.cad.errors import PrintProfileError, SlicerError

#: The Debian package that provides the ``prusa-slicer`` command.
SLICER_PACKAGE = "prusa-slicer"
#: The profile shipped with hormodular (documented setting by setting in the file).
DEFAULT_PROFILE = "pla-0.4mm-0.2mm.ini"
#: Bed and spacing when a profile does not set ``bed_shape`` / ``duplicate_distance``.
DEFAULT_BED_MM = (220.0, 220.0)
DEFAULT_SPACING_MM = 5.0
DEFAULT_MAX_HEIGHT_MM = 250.0
SLICE_TIMEOUT_S = 600.0

_SUMMARY = {
    "filament_mm": re.compile(r"^; filament used \[mm\] = ([\d.]+)", re.M),
    "filament_cm3": re.compile(r"^; filament used \[cm3\] = ([\d.]+)", re.M),
    "filament_g": re.compile(r"^; filament used \[g\] = ([\d.]+)", re.M),
}
_TIME = re.compile(r"^; estimated printing time \(normal mode\) = (.+)$", re.M)
_DURATION = re.compile(r"(\d+)([dhms])")
_LOG_LINE = re.compile(r"^\[\d{4}-\d\d-\d\d [\d:.]+\] \[0x[0-9a-f]+\] \[(\w+)\]\s*(.*)$")


@dataclass(frozen=True)
class Slicer:
    """An installed PrusaSlicer: the command and its version (``"2.5.0"``)."""

    command: str
    version: str
    name: str = "PrusaSlicer"


@dataclass(frozen=True)
class Profile:
    """A PrusaSlicer ``.ini`` print profile and what hormodular reads from it.

    Attributes:
        path: the file.
        settings: its ``key -> value`` pairs, in file order.
        sha256: hex digest of the file's bytes.
        bed_mm: bed width and depth (mm), from ``bed_shape`` (default 220 x 220).
        max_height_mm: ``max_print_height`` (default 250).
        spacing_mm: gap between parts on a plate, ``duplicate_distance`` (default 5).
        skirt_margin_mm: room the skirt needs around the parts (0 without a skirt).
    """

    path: Path
    settings: dict[str, str]
    sha256: str
    bed_mm: tuple[float, float]
    max_height_mm: float
    spacing_mm: float
    skirt_margin_mm: float


@dataclass(frozen=True)
class SliceResult:
    """What PrusaSlicer's G-code summary says about one sliced file."""

    filament_mm: float
    filament_cm3: float
    filament_g: float
    print_time_s: float


def find_slicer() -> Slicer:
    """The installed PrusaSlicer.

    Raises:
        SlicerError: ``prusa-slicer`` is not on PATH (the message names the package).
    """
    command = shutil.which("prusa-slicer")
    if command is None:
        raise SlicerError(
            f"PrusaSlicer not found: install the Debian package {SLICER_PACKAGE} "
            "(apt-get install --no-install-recommends prusa-slicer, or "
            "scripts/install-system-deps.sh)"
        )
    return Slicer(command=command, version=_version(command))


@functools.cache
def _version(command: str) -> str:
    text = _run([command, "--help"], what="prusa-slicer --help").stdout
    match = re.search(r"PrusaSlicer-(\d+(?:\.\d+)+)", text)
    if match is None:
        raise SlicerError(f"cannot read the version of {command} from its --help")
    return match.group(1)


@functools.cache
def config_keys(command: str) -> frozenset[str]:
    """Every FFF setting this PrusaSlicer knows (the keys of its ``--save``d defaults)."""
    with tempfile.TemporaryDirectory(prefix="hormodular-slicer-") as tmp:
        saved = Path(tmp) / "defaults.ini"
        _run([command, "--loglevel", "1", "--save", str(saved)], what="prusa-slicer --save")
        pairs = _parse_ini(saved.read_text(encoding="utf-8"), source=str(saved))
    return frozenset(pairs)


def builtin_profile() -> Path:
    """Path of the profile shipped with hormodular."""
    return Path(str(resources.files("hormodular.cad") / "data" / "print" / DEFAULT_PROFILE))


def load_profile(slicer: Slicer, path: Path | None = None) -> Profile:
    """Read and check a profile (the shipped one when ``path`` is None).

    Raises:
        PrintProfileError: unreadable file, a line that is not ``key = value``, a key
            PrusaSlicer does not know, or a bed/height/spacing that is not a size.
    """
    path = Path(path) if path is not None else builtin_profile()
    try:
        data = path.read_bytes()
    except OSError as error:
        raise PrintProfileError(
            f"cannot read the profile: {error.strerror}", source=str(path)
        ) from None
    text = data.decode("utf-8", errors="replace")
    settings = _parse_ini(text, source=str(path))
    known = config_keys(slicer.command)
    for key in settings:
        if key not in known:
            raise PrintProfileError(
                f"unknown setting (PrusaSlicer {slicer.version} has no such key)",
                source=str(path),
                field=key,
            )
    skirt = _number(settings, "skirts", 1.0, path) > 0 and (
        _number(settings, "skirt_height", 1.0, path) > 0
    )
    return Profile(
        path=path,
        settings=settings,
        sha256=hashlib.sha256(data).hexdigest(),
        bed_mm=_bed(settings, path),
        max_height_mm=_number(settings, "max_print_height", DEFAULT_MAX_HEIGHT_MM, path),
        spacing_mm=_number(settings, "duplicate_distance", DEFAULT_SPACING_MM, path),
        skirt_margin_mm=_number(settings, "skirt_distance", 6.0, path) + 1.0 if skirt else 0.0,
    )


def _parse_ini(text: str, *, source: str) -> dict[str, str]:
    settings: dict[str, str] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith(("#", ";")):
            continue
        key, sep, value = line.partition("=")
        if not sep or not key.strip():
            raise PrintProfileError(
                f"line {number} is not 'key = value': {line[:60]!r}", source=source
            )
        settings[key.strip()] = value.strip()
    return settings


def _number(settings: dict[str, str], key: str, default: float, path: Path) -> float:
    if key not in settings:
        return default
    try:
        value = float(settings[key].rstrip("%"))
    except ValueError:
        raise PrintProfileError(
            f"not a number: {settings[key]!r}", source=str(path), field=key
        ) from None
    if value < 0:
        raise PrintProfileError(f"must not be negative, got {value:g}", source=str(path), field=key)
    return value


def _bed(settings: dict[str, str], path: Path) -> tuple[float, float]:
    """Width and depth of the bed polygon (``x0xy0,x1xy1,...``), which must start at 0,0."""
    if "bed_shape" not in settings:
        return DEFAULT_BED_MM
    try:
        points = [tuple(float(v) for v in p.split("x")) for p in settings["bed_shape"].split(",")]
        xs, ys = [p[0] for p in points], [p[1] for p in points]
    except (ValueError, IndexError):
        raise PrintProfileError(
            "expected points like 0x0,220x0,220x220,0x220", source=str(path), field="bed_shape"
        ) from None
    if len(points) < 3 or min(xs) != 0 or min(ys) != 0 or max(xs) <= 0 or max(ys) <= 0:
        raise PrintProfileError(
            "expected a bed polygon with its front-left corner at 0x0",
            source=str(path),
            field="bed_shape",
        )
    return (max(xs), max(ys))


def slice_model(
    slicer: Slicer,
    profile: Profile,
    model: Path,
    gcode: Path,
    *,
    name: str | None = None,
) -> SliceResult:
    """Slice ``model`` (3MF/STL, parts where they are) into ``gcode``; read its summary.

    Support material is as the profile and the 3MF's per-object settings say.

    Args:
        name: what to call the model in error messages (default: its file name).

    Raises:
        SlicerError: PrusaSlicer failed, warned, or wrote no summary (its message).
    """
    command = [slicer.command, "--loglevel", "2", "--load", str(profile.path)]
    if "bed_shape" not in profile.settings:
        width, depth = profile.bed_mm
        command += ["--bed-shape", f"0x0,{width:g}x0,{width:g}x{depth:g},0x{depth:g}"]
    command += ["--dont-arrange", "--export-gcode", "--output", str(gcode), str(model)]
    label = name or model.name
    result = _run(command, what=f"slicing {label}", check=False)
    problems = slicer_problems(result.stdout + "\n" + result.stderr)
    if result.returncode != 0 or problems or not gcode.is_file():
        detail = "; ".join(problems) or f"PrusaSlicer exited with status {result.returncode}"
        raise SlicerError(f"PrusaSlicer rejected it: {detail}", source=label)
    summary = parse_summary(_tail(gcode))
    if summary is None:
        raise SlicerError("the G-code has no filament/time summary", source=str(gcode))
    return summary


def slicer_problems(output: str) -> list[str]:
    """Warnings and errors in PrusaSlicer's console output, one string each.

    ``print warning: ...`` blocks (empty layers and the like), log lines at level
    warning/error/fatal, ``No layers were detected ...``, uncaught exceptions.
    """
    problems: list[str] = []
    lines = output.splitlines()
    for index, line in enumerate(lines):
        text = line.strip()
        logged = _LOG_LINE.match(text)
        if logged:
            if logged.group(1) in ("warning", "error", "fatal"):
                problems.append(logged.group(2))
            continue
        if text.startswith("print warning:"):
            block = [text.removeprefix("print warning:").strip()]
            for follow in lines[index + 1 : index + 6]:
                if follow.strip() and not re.match(r"^\d+ =>", follow):
                    block.append(follow.strip())
            problems.append(" ".join(block[:3]))
        elif text.startswith(("No layers were detected", "what():", "The print is empty")):
            problems.append(text.removeprefix("what():").strip())
        elif "error" in text.lower() and not re.match(r"^\d+ =>", text):
            problems.append(text)
    return problems


def _tail(path: Path, size: int = 256 * 1024) -> str:
    """The end of a file, where PrusaSlicer writes its summary and settings."""
    with path.open("rb") as handle:
        handle.seek(max(0, path.stat().st_size - size))
        return handle.read().decode("utf-8", errors="replace")


def parse_summary(gcode_text: str) -> SliceResult | None:
    """Filament (mm, cm³, g) and the normal-mode time from PrusaSlicer's G-code comments."""
    values: dict[str, float] = {}
    for key, pattern in _SUMMARY.items():
        match = pattern.search(gcode_text)
        if match is None:
            return None
        values[key] = float(match.group(1))
    match = _TIME.search(gcode_text)
    if match is None:
        return None
    return SliceResult(print_time_s=parse_duration(match.group(1)), **values)


def parse_duration(text: str) -> float:
    """Seconds in PrusaSlicer's ``1d 3h 2m 28s`` notation."""
    scale = {"d": 86400, "h": 3600, "m": 60, "s": 1}
    parts = _DURATION.findall(text)
    if not parts:
        raise SlicerError(f"cannot read the print time {text!r}")
    return float(sum(int(n) * scale[unit] for n, unit in parts))


def model_info(slicer: Slicer, model: Path) -> list[dict[str, str]]:
    """``prusa-slicer --info``: one ``key -> value`` mapping per object of ``model``."""
    result = _run([slicer.command, "--loglevel", "1", "--info", str(model)], what="--info")
    objects: list[dict[str, str]] = []
    for line in result.stdout.splitlines():
        if line.startswith("[") and line.rstrip().endswith("]"):
            objects.append({})
        elif "=" in line and objects:
            key, _, value = line.partition("=")
            objects[-1][key.strip()] = value.strip()
    return objects


def _run(command: list[str], *, what: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    try:
        result = subprocess.run(
            command, capture_output=True, text=True, timeout=SLICE_TIMEOUT_S, check=False
        )
    except FileNotFoundError:
        raise SlicerError(f"{command[0]} vanished; install the {SLICER_PACKAGE} package") from None
    except subprocess.TimeoutExpired:
        raise SlicerError(f"{what} took longer than {SLICE_TIMEOUT_S:g} s") from None
    if check and result.returncode != 0:
        tail = (result.stderr or result.stdout).strip().splitlines()[-1:] or ["no output"]
        raise SlicerError(f"{what} failed: {tail[0]}")
    return result
