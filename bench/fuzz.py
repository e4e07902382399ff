"""Fuzz every input format: mutated files must load or fail with the folder's error.

For each format, hypothesis draws mutants of every bundled file (:mod:`.mutate`) and
feeds them to the public loader; a sample of CLI commands runs in-process
(:func:`hormodular.cli.main`) on mutated robot, servo and catalog files; the evolve
service's upload endpoint (FastAPI TestClient) gets mutated robot files and must agree
with the CLI: 422 with the CLI's very message where ``robots --check`` exits 2.

An example *crashes* when it raises anything but the format's error class, takes more
than 5 s of CPU (or 60 s of wall time), leaves a partial output file behind a failed
command, or the CLI and the service disagree.

    .venv/bin/python -m hormodular.bench.fuzz --examples 10000 --json
    {"robot-yaml": {"examples": 10000, "crashes": 0, "slowest_s": 0.41}, ...}
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import io
import json
import signal
import sys
import tempfile
import threading
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st

from hormodular.bench.mutate import Mutant, mutants
from hormodular.errors import HormodularError

#: The most CPU time an example may take (s); the machine may be shared, so CPU time, not
#: wall time, tells a hang from a wait for a core.
TIME_LIMIT_S = 5.0
#: The most wall time an example may take (s), against a loader that blocks.
WALL_LIMIT_S = 60.0


class Hang(Exception):
    """An example ran longer than :data:`TIME_LIMIT_S` (CPU) or :data:`WALL_LIMIT_S`."""


@dataclass
class Timer:
    """CPU seconds of a block and whether a limit fired (even if its exception was lost)."""

    cpu_s: float = 0.0
    fired: bool = False


@contextlib.contextmanager
def time_limit(cpu_s: float = TIME_LIMIT_S, wall_s: float = WALL_LIMIT_S) -> Iterator[Timer]:
    """Raise :class:`Hang` in the block past ``cpu_s`` CPU or ``wall_s`` wall seconds.

    The limits need the main thread (signals); elsewhere the block is only timed.
    """
    timer = Timer()
    start = time.process_time()
    main = threading.current_thread() is threading.main_thread()
    previous: dict[int, Any] = {}

    def expire(signum: int, frame: object) -> None:
        timer.fired = True
        raise Hang(f"longer than {cpu_s} s CPU or {wall_s} s wall")

    if main:
        for signum in (signal.SIGPROF, signal.SIGALRM):
            previous[signum] = signal.signal(signum, expire)
        signal.setitimer(signal.ITIMER_PROF, cpu_s)
        signal.setitimer(signal.ITIMER_REAL, wall_s)
    try:
        yield timer
    finally:
        if main:
            signal.setitimer(signal.ITIMER_PROF, 0)
            signal.setitimer(signal.ITIMER_REAL, 0)
            for number, handler in previous.items():
                signal.signal(number, handler)
        timer.cpu_s = time.process_time() - start


@dataclass
class Stats:
    """What one target's examples did.

    Attributes:
        examples: examples run.
        crashes: examples that crashed (see the module docstring).
        slowest_s: the longest example (CPU seconds of this process).
        loaded: examples that gave a valid object (or exit 0, or 201).
        first_crashes: descriptions of the first few crashes (mutant and traceback).
    """

    examples: int = 0
    crashes: int = 0
    slowest_s: float = 0.0
    loaded: int = 0
    first_crashes: list[str] = field(default_factory=list)

    def record(self, seconds: float, *, loaded: bool, crash: str | None) -> None:
        """Count one example."""
        self.examples += 1
        self.slowest_s = max(self.slowest_s, seconds)
        self.loaded += int(loaded)
        if crash is not None:
            self.crashes += 1
            if len(self.first_crashes) < 3:
                self.first_crashes.append(crash)

    def summary(self) -> dict[str, Any]:
        """``{"examples", "crashes", "slowest_s"}`` for the JSON report."""
        return {
            "examples": self.examples,
            "crashes": self.crashes,
            "slowest_s": round(self.slowest_s, 3),
        }


# -- the formats ----------------------------------------------------------------------------
def _package_files(package: str, folder: str, suffix: str) -> list[tuple[str, bytes]]:
    root = resources.files(package).joinpath(*folder.split("/"))
    return [
        (entry.name, entry.read_bytes())
        for entry in sorted(root.iterdir(), key=lambda e: e.name)
        if entry.name.endswith(suffix)
    ]


def _robot_xml(robot: Any) -> bytes:
    """A robot in the original project's XML format (each link written from both ends)."""
    from hormodular.robots import CONNECTOR_NAMES

    lines = [f'<?xml version="1.0" encoding="UTF-8"?>\n<ModularRobot name="{robot.name}">']
    for module in robot.modules:
        lines += [
            "  <Module>",
            f"    <Joint>{module.index}</Joint>",
            f"    <Orientation><Roll>{module.roll_deg:g}</Roll><Pitch>{module.pitch_deg:g}"
            f"</Pitch><Yaw>{module.yaw_deg:g}</Yaw></Orientation>",
            "    <Connections>",
        ]
        for connector, (remote, remote_connector) in robot.neighbours(module.index).items():
            lines.append(
                f'      <{CONNECTOR_NAMES[connector]} connectedTo="{remote}" '
                f'connector="{CONNECTOR_NAMES[remote_connector]}" orientation="0"/>'
            )
        lines += ["    </Connections>", "  </Module>"]
    lines.append("</ModularRobot>\n")
    return "\n".join(lines).encode()


def _robot_yaml_files() -> list[tuple[str, bytes]]:
    return _package_files("hormodular.robots", "data", ".yaml")


def _robot_xml_files() -> list[tuple[str, bytes]]:
    from hormodular.robots import bundled_robot_names, load_robot

    return [(f"{name}.xml", _robot_xml(load_robot(name))) for name in bundled_robot_names()]


def _servo_files() -> list[tuple[str, bytes]]:
    toml = _package_files("hormodular.bench", "data/fuzz", "sg90.toml")
    return _package_files("hormodular.cad", "data/servos", ".yaml") + toml


def _board_files() -> list[tuple[str, bytes]]:
    toml = _package_files("hormodular.bench", "data/fuzz", "skymega.toml")
    return _package_files("hormodular.cad", "data/pcbs", ".yaml") + toml


def _load_robot(path: Path) -> object:
    from hormodular.robots import load_robot

    return load_robot(path)


def _load_servo(path: Path) -> object:
    from hormodular.cad import load_servo

    return load_servo(path)


def _load_pcb(path: Path) -> object:
    from hormodular.cad import load_pcb

    return load_pcb(path)


def _load_catalog(path: Path) -> object:
    from hormodular.bom.catalog import load_catalog

    return load_catalog(path)


def _load_circuit(path: Path) -> object:
    from hormodular.pcb.circuit import load_circuit

    return load_circuit(path)


def _load_gait_table(path: Path) -> object:
    from hormodular.controller.gait_table import load_gait_table

    return load_gait_table(path)


def _load_frequency_table(path: Path) -> object:
    from hormodular.controller.gait_table import load_frequency_table

    return load_frequency_table(path)


def _load_role_table(path: Path) -> object:
    from hormodular.controller.role_table import load_role_gait_table

    return load_role_gait_table(path)


def _error_classes() -> dict[str, type[HormodularError]]:
    from hormodular.bom.errors import BomError
    from hormodular.cad.errors import PcbSpecError, ServoSpecError
    from hormodular.controller.errors import GaitTableError
    from hormodular.pcb.errors import PcbError
    from hormodular.robots import RobotFileError

    return {
        "robot": RobotFileError,
        "servo": ServoSpecError,
        "board": PcbSpecError,
        "catalog": BomError,
        "circuit": PcbError,
        "table": GaitTableError,
    }


@dataclass(frozen=True)
class FileFormat:
    """An input file format: its bundled originals, its public loader and its error.

    Attributes:
        name: the report key (``robot-yaml``).
        syntax: ``yaml``, ``toml``/``yaml`` mix, ``xml`` or ``table`` (selects the bombs).
        error: key of the error class in :func:`_error_classes`.
        load: the public loader, given a path.
        originals: ``(file name, bytes)`` of every bundled file of the format.
    """

    name: str
    syntax: str
    error: str
    load: Callable[[Path], object]
    originals: Callable[[], list[tuple[str, bytes]]]


FORMATS: tuple[FileFormat, ...] = (
    FileFormat("robot-yaml", "yaml", "robot", _load_robot, _robot_yaml_files),
    FileFormat("robot-xml", "xml", "robot", _load_robot, _robot_xml_files),
    FileFormat("servo", "yaml", "servo", _load_servo, _servo_files),
    FileFormat("board", "yaml", "board", _load_pcb, _board_files),
    FileFormat(
        "catalog",
        "yaml",
        "catalog",
        _load_catalog,
        lambda: _package_files("hormodular.bom", "data", "catalog.yaml"),
    ),
    FileFormat(
        "circuit",
        "yaml",
        "circuit",
        _load_circuit,
        lambda: _package_files("hormodular.pcb", "data", "skymega_smd.yaml"),
    ),
    FileFormat(
        "gait-table",
        "table",
        "table",
        _load_gait_table,
        lambda: [
            f for f in _package_files("hormodular.controller", "data", ".txt") if "gait" in f[0]
        ],
    ),
    FileFormat(
        "frequency-table",
        "table",
        "table",
        _load_frequency_table,
        lambda: _package_files("hormodular.controller", "data", "frequencies.txt"),
    ),
    FileFormat(
        "role-table",
        "table",
        "table",
        _load_role_table,
        lambda: _package_files("hormodular.controller", "data/roles", ".txt"),
    ),
)


def _hang(timer: Timer, mutant: Mutant) -> str | None:
    """The crash report of an example that ran past a limit (None if it did not)."""
    if timer.fired or timer.cpu_s > TIME_LIMIT_S:
        return f"{mutant.describe()}: took {timer.cpu_s:.1f} s CPU (a hang)"
    return None


def _describe_crash(what: str, error: BaseException) -> str:
    lines = traceback.format_exception(type(error), error, error.__traceback__)
    return f"{what}: {''.join(lines[-3:]).strip()}"


def check_file(fmt: FileFormat, mutant: Mutant, folder: Path) -> tuple[float, bool, str | None]:
    """Load one mutant with the format's loader: ``(seconds, loaded, crash or None)``."""
    error = _error_classes()[fmt.error]
    path = folder / mutant.name
    path.write_bytes(mutant.data)
    loaded, crash = False, None
    with time_limit() as timer:
        try:
            fmt.load(path)
            loaded = True
        except error:
            pass
        except BaseException as exc:  # the point: anything else is a crash
            if isinstance(exc, KeyboardInterrupt):
                raise
            crash = _describe_crash(mutant.describe(), exc)
    path.unlink(missing_ok=True)
    return timer.cpu_s, loaded, crash or _hang(timer, mutant)


# -- the command line ---------------------------------------------------------------------
@dataclass(frozen=True)
class CliCommand:
    """A command run on a mutated file: ``argv(path, out)``; ``out`` is None if it writes none."""

    fmt: str
    argv: Callable[[Path, Path], list[str]]
    writes: bool


_FUZZ_SERVO = b"""name: fuzz-servo
body: {width_mm: 12.7, length_mm: 22.7, height_mm: 27.0}
tabs: {height_mm: 15.7, length_mm: 12.0, width_mm: 5.0, thickness_mm: 2.5}
holes: {count: 2, radius_mm: 1.1, x_mm: 0.0, y_mm: 2.5}
shaft: {height_mm: 2.5, radius_mm: 2.35, y_mm: 17.0}
horn_distance_mm: 2.9
mass_g: 9.0
stall_torque_nm: 0.18
no_load_speed_rad_s: 10.47
horns:
  - {name: round, arms: 0, top_height_mm: 1.7, top_radius_mm: 6, hub_height_mm: 2.7,
     hub_radius_mm: 3.6}
"""

CLI_COMMANDS: tuple[CliCommand, ...] = (
    CliCommand("robot-yaml", lambda path, out: ["robots", "--check", str(path)], False),
    CliCommand("robot-xml", lambda path, out: ["discover", str(path)], False),
    CliCommand(
        "servo",
        lambda path, out: [
            "bom",
            "catalog",
            "--add-servo",
            str(path),
            "--price",
            "3.00",
            "--out",
            str(out),
        ],
        True,
    ),
    CliCommand(
        "catalog",
        lambda path, out: [
            "bom",
            "catalog",
            "--catalog",
            str(path),
            "--add-servo",
            str(out.parent.parent / "fuzz-servo.yaml"),
            "--price",
            "3.00",
            "--out",
            str(out),
        ],
        True,
    ),
)


def run_cli(argv: Sequence[str]) -> tuple[int, str]:
    """``hormodular ARGV`` in this process: ``(exit status, stderr)``."""
    from hormodular.cli import main

    stderr = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(stderr):
        try:
            status = main(list(argv))
        except SystemExit as exit_:  # argparse refusing an option
            status = int(exit_.code or 0)
    return status, stderr.getvalue()


def check_cli(command: CliCommand, mutant: Mutant, folder: Path) -> tuple[float, bool, str | None]:
    """Run one command on a mutant: exit 0, or exit 2 with one error line and no output."""
    path = folder / mutant.name
    path.write_bytes(mutant.data)
    out_dir = folder / "out"
    out_dir.mkdir(exist_ok=True)
    out = out_dir / "result.yaml"
    argv = command.argv(path, out)
    try:
        with time_limit() as timer:
            status, stderr = run_cli(argv)
    except BaseException as exc:
        if isinstance(exc, KeyboardInterrupt):
            raise
        return timer.cpu_s, False, _describe_crash(mutant.describe(), exc)
    seconds = timer.cpu_s
    crash = _hang(timer, mutant)
    left = sorted(p.name for p in out_dir.iterdir())
    if crash:
        pass
    elif status not in (0, 2):
        crash = f"exit {status}"
    elif "Traceback" in stderr:
        crash = "a traceback on stderr"
    elif status == 2 and not stderr.strip().splitlines()[-1].startswith("hormodular: error: "):
        crash = f"exit 2 without a one-line error: {stderr[-200:]!r}"
    elif status == 2 and left:
        crash = f"a failed command left {left}"
    for leftover in out_dir.iterdir():
        leftover.unlink()
    path.unlink(missing_ok=True)
    if crash:
        crash = f"hormodular {' '.join(argv[:2])} on {mutant.describe()}: {crash}"
    return seconds, status == 0, crash


# -- the service --------------------------------------------------------------------------
#: The form fields of a small run (the robot is the uploaded file).
TINY_RUN = {"population": "6", "generations": "2", "time_s": "1.0", "seed": "3"}


@contextlib.contextmanager
def service_client(folder: Path) -> Iterator[Any]:
    """A TestClient of the evolve service that queues runs and never starts one."""
    from fastapi.testclient import TestClient

    from hormodular.evolve.service.app import ServiceSettings, create_app

    folder.mkdir(parents=True, exist_ok=True)
    service = ServiceSettings(
        db_url=f"sqlite:///{folder / 'service.db'}",
        workers=1,
        max_runs=0,
        robots_dir=folder / "robots",
    )
    with TestClient(create_app(service)) as client:
        yield client


def check_upload(client: Any, mutant: Mutant, folder: Path) -> tuple[float, bool, str | None]:
    """Upload one mutant: 201, 413 or 422, and the CLI's verdict and message for the bytes."""
    files = {"robot_file": (mutant.name, mutant.data, "application/octet-stream")}
    try:
        with time_limit() as timer:
            response = client.post("/api/runs", data=TINY_RUN, files=files)
    except BaseException as exc:
        if isinstance(exc, KeyboardInterrupt):
            raise
        return timer.cpu_s, False, _describe_crash(mutant.describe(), exc)
    seconds = timer.cpu_s
    what = f"upload of {mutant.describe()}"
    if _hang(timer, mutant):
        return seconds, False, f"{what}: {_hang(timer, mutant)}"
    if response.status_code not in (201, 413, 422):
        return seconds, False, f"{what}: status {response.status_code}"
    (folder / mutant.name).write_bytes(mutant.data)
    with contextlib.chdir(folder):
        status, stderr = run_cli(["robots", "--check", mutant.name])
    (folder / mutant.name).unlink()
    if response.status_code == 201:
        return seconds, True, None if status == 0 else f"{what}: 201 but the CLI exits {status}"
    if status != 2:
        return seconds, False, f"{what}: {response.status_code} but the CLI exits {status}"
    if response.status_code == 413:
        return seconds, False, None  # the service's own, smaller size limit
    detail = response.json()["detail"][0]
    if detail["loc"] != ["body", "robot_file"]:
        return seconds, False, None  # the robot was fine; another field was refused
    cli_message = stderr.strip().splitlines()[-1].removeprefix("hormodular: error: ")
    if detail["msg"] != cli_message:
        return seconds, False, f"{what}: service says {detail['msg']!r}, CLI {cli_message!r}"
    return seconds, False, None


# -- sim settings (no file: keyword values) ------------------------------------------------
_ODD_VALUES: st.SearchStrategy[Any] = st.sampled_from(
    [float("nan"), float("inf"), -float("inf"), -0.0, 1e30, -1e30, -1, 0, 1, 2**40, 1.5, True,
     None, "", "pieces", "hull", [], {}, (), b"\xff", 10**400]
)  # fmt: skip


def settings_strategy() -> st.SearchStrategy[dict[str, Any]]:
    """Keyword arguments of :class:`~hormodular.sim.settings.SimSettings` with odd values."""
    from dataclasses import fields

    from hormodular.sim.settings import SimSettings

    names = [f.name for f in fields(SimSettings)]
    return st.dictionaries(st.sampled_from(names), _ODD_VALUES, min_size=1, max_size=4)


def check_settings(changes: dict[str, Any]) -> tuple[float, bool, str | None]:
    """``SimSettings(**changes).validated()``: the settings or a SimError, nothing else."""
    from hormodular.sim.errors import SimError
    from hormodular.sim.settings import SimSettings

    loaded, crash = False, None
    with time_limit() as timer:
        try:
            SimSettings(**changes).validated()
            loaded = True
        except SimError:
            pass
        except Exception as exc:
            crash = _describe_crash(repr(changes), exc)
    if timer.fired or timer.cpu_s > TIME_LIMIT_S:
        crash = f"{changes!r}: took {timer.cpu_s:.1f} s CPU (a hang)"
    return timer.cpu_s, loaded, crash


# -- running ------------------------------------------------------------------------------
def _run(
    strategy: st.SearchStrategy[Any],
    check: Callable[[Any], tuple[float, bool, str | None]],
    *,
    examples: int,
    derandomize: bool,
    seed: int | None,
) -> Stats:
    stats = Stats()

    @settings(
        max_examples=examples,
        derandomize=derandomize,
        database=None,
        deadline=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @given(strategy)
    def one(value: Any) -> None:
        seconds, loaded, crash = check(value)
        stats.record(seconds, loaded=loaded, crash=crash)

    if seed is not None and not derandomize:
        one = hypothesis_seed(seed)(one)
    one()
    return stats


def fuzz_format(
    fmt: FileFormat, *, examples: int, derandomize: bool = True, seed: int | None = None
) -> Stats:
    """Feed ``examples`` mutants of the format's bundled files to its public loader."""
    with tempfile.TemporaryDirectory(prefix="hormodular-fuzz-") as tmp:
        strategy = mutants(fmt.originals(), syntax=fmt.syntax)
        return _run(
            strategy,
            lambda m: check_file(fmt, m, Path(tmp)),
            examples=examples,
            derandomize=derandomize,
            seed=seed,
        )


def fuzz_cli(
    command: CliCommand, *, examples: int, derandomize: bool = True, seed: int | None = None
) -> Stats:
    """Run one CLI command on ``examples`` mutants of its format's files."""
    fmt = next(f for f in FORMATS if f.name == command.fmt)
    with tempfile.TemporaryDirectory(prefix="hormodular-fuzz-") as tmp:
        folder = Path(tmp) / "files"
        folder.mkdir()
        (Path(tmp) / "fuzz-servo.yaml").write_bytes(_FUZZ_SERVO)
        return _run(
            mutants(fmt.originals(), syntax=fmt.syntax),
            lambda m: check_cli(command, m, folder),
            examples=examples,
            derandomize=derandomize,
            seed=seed,
        )


def fuzz_service(*, examples: int, derandomize: bool = True, seed: int | None = None) -> Stats:
    """Upload ``examples`` mutated robot files (YAML and XML) to the service."""
    originals = _robot_yaml_files() + _robot_xml_files()
    yaml_or_xml = st.one_of(
        mutants(originals[: len(originals) // 2], syntax="yaml"),
        mutants(originals[len(originals) // 2 :], syntax="xml"),
    )
    with (
        tempfile.TemporaryDirectory(prefix="hormodular-fuzz-") as tmp,
        service_client(Path(tmp)) as client,
    ):
        return _run(
            yaml_or_xml,
            lambda m: check_upload(client, m, Path(tmp)),
            examples=examples,
            derandomize=derandomize,
            seed=seed,
        )


def fuzz_settings(*, examples: int, derandomize: bool = True, seed: int | None = None) -> Stats:
    """Build and validate ``examples`` SimSettings with odd values."""
    return _run(
        settings_strategy(), check_settings, examples=examples, derandomize=derandomize, seed=seed
    )


def fuzz_all(
    *, examples: int, seed: int | None = 0, only: Sequence[str] = (), progress: bool = True
) -> dict[str, Stats]:
    """Every target with ``examples`` examples (the CLI and service ones with a tenth)."""
    few = max(1, examples // 10)
    targets: dict[str, Callable[[], Stats]] = {}
    for fmt in FORMATS:
        targets[fmt.name] = functools.partial(
            fuzz_format, fmt, examples=examples, derandomize=False, seed=seed
        )
    targets["sim-settings"] = lambda: fuzz_settings(examples=examples, derandomize=False, seed=seed)
    for command in CLI_COMMANDS:
        targets[f"cli:{command.fmt}"] = functools.partial(
            fuzz_cli, command, examples=few, derandomize=False, seed=seed
        )
    targets["service:robot"] = lambda: fuzz_service(examples=few, derandomize=False, seed=seed)
    results = {}
    for name, run in targets.items():
        if only and name not in only:
            continue
        start = time.perf_counter()
        results[name] = run()
        if progress:
            summary = results[name].summary()
            print(
                f"{name}: {summary} in {time.perf_counter() - start:.1f} s",
                file=sys.stderr,
                flush=True,
            )
    return results


def main(argv: Sequence[str] | None = None) -> int:
    """Run the fuzz bench; exit 1 when any example crashed."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=1000, help="examples per format")
    parser.add_argument("--seed", type=int, default=0, help="hypothesis seed (default 0)")
    parser.add_argument("--only", action="append", default=[], help="run only this target")
    parser.add_argument("--json", action="store_true", help="the report as JSON on stdout")
    args = parser.parse_args(argv)
    if args.examples < 1:
        parser.error("--examples must be at least 1")
    results = fuzz_all(examples=args.examples, seed=args.seed, only=args.only)
    report = {name: stats.summary() for name, stats in results.items()}
    if args.json:
        print(json.dumps(report))
    else:
        for name, summary in report.items():
            print(f"{name:18} {summary['examples']:6} examples {summary['crashes']:4} crashes "
                  f"slowest {summary['slowest_s']:.3f} s")  # fmt: skip
    for name, stats in results.items():
        for crash in stats.first_crashes:
            print(f"{name}: {crash}", file=sys.stderr)
    return 1 if any(stats.crashes for stats in results.values()) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
