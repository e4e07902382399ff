"""Progress reporting: a rich bar on a terminal, JSON lines with ``--json``, plain lines otherwise.

Under ``nohup``, CI or a pipe (stderr not a terminal) long work still says how far it
is: one line on stderr at the first step, then at most every :data:`PLAIN_INTERVAL_S`
seconds, and at the last step.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

#: Seconds between two plain progress lines (stderr not a terminal).
PLAIN_INTERVAL_S = 10.0


class Progress:
    """Reports the steps of a long job.

    In JSON mode every :meth:`update` prints one JSON object per line on stdout (the
    caller's ``--json`` stream); on a TTY a rich progress bar is drawn on stderr;
    otherwise a plain line goes to stderr now and then (``evolve: 3/16 (19 %) ...``).
    """

    def __init__(
        self,
        *,
        total: int | None,
        description: str,
        json_lines: bool = False,
        interval_s: float = PLAIN_INTERVAL_S,
    ):
        self.total = total
        self.description = description
        self.json_lines = json_lines
        self.interval_s = interval_s
        self._bar: Any = None
        self._task: Any = None
        self._plain = False
        self._done = 0
        self._start = 0.0
        self._last_line: float | None = None

    def __enter__(self) -> Progress:
        self._start = time.monotonic()
        if not self.json_lines and sys.stderr.isatty():
            from rich.progress import Progress as RichProgress

            self._bar = RichProgress(transient=False)
            self._bar.start()
            self._task = self._bar.add_task(self.description, total=self.total)
        elif not self.json_lines:
            self._plain = True
            if self.total:
                print(self._line(self._start, {}), file=sys.stderr, flush=True)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._bar is not None:
            self._bar.stop()

    def update(self, advance: int = 1, **fields: Any) -> None:
        """Advance by ``advance`` steps; ``fields`` go into the JSON line."""
        self._done += advance
        if self.json_lines:
            print(json.dumps(fields), flush=True)
        elif self._bar is not None:
            text = " ".join(f"{k}={_short(v)}" for k, v in fields.items())
            self._bar.update(self._task, advance=advance, description=f"{self.description} {text}")
        elif self._plain:
            now = time.monotonic()
            last = self._done == self.total
            if self._last_line is None or last or now - self._last_line >= self.interval_s:
                self._last_line = now
                print(self._line(now, fields), file=sys.stderr, flush=True)

    def _line(self, now: float, fields: dict[str, Any]) -> str:
        count = f"{self._done}/{self.total}" if self.total else str(self._done)
        if self.total:
            count += f" ({100 * self._done // self.total} %)"
        text = "".join(f" {k}={_short(v)}" for k, v in fields.items())
        return f"{self.description}: {count}{text}, {now - self._start:.0f} s elapsed"


def _short(value: Any) -> str:
    return f"{value:.3g}" if isinstance(value, float) else str(value)


@contextmanager
def progress(
    *,
    total: int | None,
    description: str,
    json_lines: bool = False,
    interval_s: float = PLAIN_INTERVAL_S,
) -> Iterator[Progress]:
    """Context manager form of :class:`Progress`."""
    with Progress(
        total=total, description=description, json_lines=json_lines, interval_s=interval_s
    ) as bar:
        yield bar


@contextmanager
def heartbeat(description: str, *, interval_s: float = PLAIN_INTERVAL_S) -> Iterator[None]:
    """For work with no steps to count: show that it is running while the block runs.

    On a terminal a rich spinner on stderr; otherwise ``DESCRIPTION: running, N s
    elapsed`` on stderr at the start and every ``interval_s`` seconds.
    """
    if sys.stderr.isatty():
        from rich.console import Console

        with Console(stderr=True).status(f"{description}: running"):
            yield
        return
    start = time.monotonic()
    stop = threading.Event()

    def beat() -> None:
        while True:
            print(
                f"{description}: running, {time.monotonic() - start:.0f} s elapsed",
                file=sys.stderr,
                flush=True,
            )
            if stop.wait(interval_s):
                return

    thread = threading.Thread(target=beat, name="heartbeat", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
