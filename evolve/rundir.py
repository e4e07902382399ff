"""A run folder on disk: ``state.json``, ``history.jsonl``, the best gait, and resume.

Written after every generation, each file atomically (never half-written)::

    DIR/history.jsonl   one GenerationRecord per line
    DIR/gait-table.txt  best individual's gait table (controller format, keyed by final ID;
                        not written when the genome is keyed by role)
    DIR/role-gait-table.txt  the same gait keyed by role ID (general protocol)
    DIR/frequency.txt   its frequency, as a frequency table keyed by configuration ID
    DIR/best.json       {"speed_cm_s", "genome", "gait_table", "frequency_hz", "seed", ...}
    DIR/state.json      everything needed to resume (written LAST: it is the commit point)
    DIR/.lock           locked while a ``run`` or ``resume`` writes the folder (one writer)

If the process dies between two writes, the other files may be one generation ahead of
``state.json``; resuming recomputes that generation identically and rewrites them.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import logging
import os
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from hormodular.controller import FrequencyTable, GaitTable
from hormodular.controller.role_table import role_table_from_gait_table
from hormodular.evolve.errors import EvolveError
from hormodular.evolve.executor import Executor
from hormodular.evolve.fitness import evaluate_task
from hormodular.evolve.runner import Evolution, FitnessFunction, GenerationRecord, RunSpec
from hormodular.fileio import write_json_atomic, write_text_atomic

log = logging.getLogger("hormodular.evolve")

STATE_FILE = "state.json"
HISTORY_FILE = "history.jsonl"
GAIT_TABLE_FILE = "gait-table.txt"
FREQUENCY_FILE = "frequency.txt"
BEST_FILE = "best.json"
#: The best gait re-keyed by general-protocol role ID (docs/hormones.md): a table the hormone
#: controller finds by configuration signature, for any robot, with no code change.
ROLE_TABLE_FILE = "role-gait-table.txt"
#: Held (flock) by the one process writing the folder: ``run`` or ``resume``.
LOCK_FILE = ".lock"

ProgressCallback = Callable[[GenerationRecord], None]


def frequency_table_text(configuration_id: int | None, frequency_hz: float) -> str:
    """Frequency-table text (controller format) with one row for the configuration."""
    table = FrequencyTable(
        entries={0 if configuration_id is None else configuration_id: frequency_hz}
    )
    return table.to_text()


def write_run_files(out_dir: Path, evolution: Evolution) -> None:
    """Write every file of the run folder for the evolution's current state."""
    out_dir = Path(out_dir)
    history = "".join(json.dumps(r.to_dict()) + "\n" for r in evolution.history)
    write_text_atomic(out_dir / HISTORY_FILE, history)
    best = evolution.best
    if best is not None:
        if evolution.genome.key == "id":  # a role-keyed gait has no final-ID table
            write_text_atomic(out_dir / GAIT_TABLE_FILE, best.gait_table)
        write_text_atomic(
            out_dir / FREQUENCY_FILE, frequency_table_text(best.configuration_id, best.frequency_hz)
        )
        write_json_atomic(out_dir / BEST_FILE, best.to_dict())
        write_text_atomic(out_dir / ROLE_TABLE_FILE, role_table_text(evolution))
    write_json_atomic(out_dir / STATE_FILE, evolution.state_dict(), indent=None)


def role_table_text(evolution: Evolution) -> str:
    """The best individual's gait as a role-keyed table (``role-gait-table.txt``)."""
    best = evolution.best
    assert best is not None
    if evolution.genome.key == "role":
        return best.gait_table  # evolved as a role table
    table = role_table_from_gait_table(
        evolution.spec.load_robot(),
        GaitTable.from_text(best.gait_table, source=GAIT_TABLE_FILE),
        best.frequency_hz,
        configuration_id=best.configuration_id,
    )
    return table.to_text()


def read_state(out_dir: Path) -> dict[str, Any]:
    """Load ``DIR/state.json``.

    Raises:
        EvolveError: missing or unreadable state.
    """
    path = Path(out_dir) / STATE_FILE
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError as error:
        raise EvolveError(
            "no evolution run here (state.json missing)", source=str(out_dir)
        ) from error
    except (OSError, json.JSONDecodeError) as error:
        raise EvolveError(f"cannot read state ({error})", source=str(path)) from error


def read_history(out_dir: Path) -> list[dict[str, Any]]:
    """The records of ``DIR/history.jsonl`` as dicts."""
    path = Path(out_dir) / HISTORY_FILE
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError as error:
        raise EvolveError("no history.jsonl", source=str(out_dir)) from error
    return [json.loads(line) for line in lines if line.strip()]


def _drive(evolution: Evolution, out_dir: Path, progress: ProgressCallback | None) -> Evolution:
    while not evolution.finished:
        record = evolution.step_generation()
        write_run_files(out_dir, evolution)
        log.info(
            "generation %d: best %s cm/s, mean %s cm/s",
            record.generation,
            record.best_cm_s,
            record.mean_cm_s,
        )
        if progress is not None:
            progress(record)
    return evolution


def run_evolution(
    spec: RunSpec,
    out_dir: Path,
    *,
    executor: Executor,
    progress: ProgressCallback | None = None,
    fitness: FitnessFunction = evaluate_task,
) -> Evolution:
    """Run a new evolution into ``out_dir``, writing the run files after every generation.

    Raises:
        EvolveError: ``out_dir`` already holds a run (use :func:`resume_evolution`), or
            another process is writing it.
    """
    out_dir = Path(out_dir)
    if (out_dir / STATE_FILE).exists():
        raise EvolveError(
            "already holds an evolution run; use 'hormodular evolve resume'",
            source=str(out_dir),
            field="out",
        )
    out_dir.mkdir(parents=True, exist_ok=True)
    with run_folder_lock(out_dir):
        if (out_dir / STATE_FILE).exists():  # a second 'run' won the race for the lock
            raise EvolveError(
                "already holds an evolution run; use 'hormodular evolve resume'",
                source=str(out_dir),
                field="out",
            )
        evolution = Evolution(spec, evaluator=executor, fitness=fitness)
        write_run_files(out_dir, evolution)
        return _drive(evolution, out_dir, progress)


def resume_evolution(
    out_dir: Path,
    *,
    executor: Executor,
    progress: ProgressCallback | None = None,
    fitness: FitnessFunction = evaluate_task,
) -> Evolution:
    """Continue the run in ``out_dir`` from its last completed generation to the end.

    Raises:
        EvolveError: no run in ``out_dir``, or another process is writing it.
    """
    out_dir = Path(out_dir)
    read_state(out_dir)  # a folder without a run is named before any lock file is made
    with run_folder_lock(out_dir):
        state = read_state(out_dir)
        evolution = Evolution.from_state(
            state, evaluator=executor, fitness=fitness, source=str(out_dir / STATE_FILE)
        )
        log.info("resuming %s at generation %d", out_dir, evolution.generation)
        write_run_files(out_dir, evolution)  # drop anything a killed run wrote past the state
        return _drive(evolution, out_dir, progress)


@contextlib.contextmanager
def run_folder_lock(out_dir: Path) -> Iterator[None]:
    """Hold the write lock of a run folder (``DIR/.lock``) for the ``with`` block.

    An advisory ``flock``: the kernel drops it when the holder exits, even by
    ``kill -9``, so a stale lock never blocks a resume. The holder's pid is written
    into the file for the message a second writer gets.

    Raises:
        EvolveError: another process holds the lock (its pid is named).
    """
    path = Path(out_dir) / LOCK_FILE
    with open(path, "a+", encoding="utf-8") as handle:
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            holder = handle.read().strip() or "unknown"
            raise EvolveError(
                f"another process (pid {holder}) is writing this run folder; wait for it "
                "to finish or stop it first",
                source=str(out_dir),
            ) from None
        try:
            handle.seek(0)
            handle.truncate()
            handle.write(f"{os.getpid()}\n")
            handle.flush()
            yield
        finally:
            handle.seek(0)
            handle.truncate()
            fcntl.flock(handle.fileno(), fcntl.LOCK_UN)
