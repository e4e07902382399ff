"""A private PostgreSQL server in a folder, on a loopback port: for the tests and benchmarks.

The server is the distribution's own (``initdb``, ``postgres``, ``pg_isready`` of PostgreSQL
15, installed by ``scripts/install-system-deps.sh``), run as a child process with trust
authentication on 127.0.0.1 only. It can be stopped and started again on the same data and
port, which is how the service's database outage is exercised::

    server = PostgresServer()
    server.start()
    url = server.create_database("evolve")  # postgresql://postgres@127.0.0.1:PORT/evolve
    server.stop()  # fast shutdown, data kept
    server.start()  # the same databases again
    server.close()  # stop and delete the folder
"""

from __future__ import annotations

import os
import pwd
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

from hormodular.bench.ports import free_port

#: Where Debian's postgresql-15 package puts the server programs.
POSTGRES_BIN = Path("/usr/lib/postgresql/15/bin")


class PostgresError(RuntimeError):
    """PostgreSQL is not installed, or the server did not start or stop."""


class PostgresServer:
    """One PostgreSQL server; ``start``/``stop`` as often as needed, ``close`` at the end.

    Root may not run ``postgres``; as root the folder is handed to the ``postgres`` system
    user and the server runs as that user.
    """

    def __init__(self) -> None:
        self.folder = Path(tempfile.mkdtemp(prefix="hm-pg-"))
        self.port = free_port()
        self.process: subprocess.Popen[Any] | None = None
        self.user = "postgres" if os.geteuid() == 0 else pwd.getpwuid(os.geteuid()).pw_name
        self._run_as: dict[str, Any] = {}
        if os.geteuid() == 0:
            shutil.chown(self.folder, user="postgres", group="postgres")
            self._run_as = {"user": "postgres", "group": "postgres"}

    @property
    def data(self) -> Path:
        """The cluster's data directory."""
        return self.folder / "data"

    @property
    def url(self) -> str:
        """The URL of the server's ``postgres`` database."""
        return f"postgresql://postgres@127.0.0.1:{self.port}/postgres"

    def start(self, *, timeout_s: float = 30.0) -> None:
        """``initdb`` on first use, start the server, wait until it accepts connections."""
        if not (POSTGRES_BIN / "postgres").exists():
            raise PostgresError(f"PostgreSQL 15 is not installed in {POSTGRES_BIN}")
        if not self.data.exists():
            initdb: list[str | Path] = [POSTGRES_BIN / "initdb", "-D", self.data, "-U", "postgres"]
            initdb += ["--auth=trust", "--no-sync"]
            subprocess.run(initdb, check=True, capture_output=True, **self._run_as)
        command: list[str | Path] = [
            POSTGRES_BIN / "postgres",
            "-D",
            self.data,
            "-p",
            str(self.port),
        ]
        command += ["-k", self.folder, "-c", "listen_addresses=127.0.0.1", "-c", "fsync=off"]
        log = open(self.folder / "server.log", "ab")
        self.process = subprocess.Popen(command, stdout=log, stderr=log, **self._run_as)
        log.close()
        ready: list[str | Path] = [POSTGRES_BIN / "pg_isready", "-h", "127.0.0.1"]
        ready += ["-p", str(self.port)]
        deadline = time.monotonic() + timeout_s
        while subprocess.run(ready, capture_output=True).returncode != 0:
            if self.process.poll() is not None or time.monotonic() > deadline:
                tail = (self.folder / "server.log").read_text(errors="replace")[-2000:]
                raise PostgresError(f"the PostgreSQL server did not start:\n{tail}")
            time.sleep(0.2)

    def create_database(self, name: str) -> str:
        """Create an empty database and return its URL."""
        import psycopg

        with psycopg.connect(
            f"host=127.0.0.1 port={self.port} user=postgres dbname=postgres", autocommit=True
        ) as connection:
            connection.execute(f'CREATE DATABASE "{name}"')
        return f"postgresql://postgres@127.0.0.1:{self.port}/{name}"

    def stop(self, *, timeout_s: float = 20.0) -> None:
        """Fast shutdown (SIGINT: sessions are cut, data kept); SIGKILL after ``timeout_s``."""
        process, self.process = self.process, None
        if process is None or process.poll() is not None:
            return
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()

    def close(self) -> None:
        """Stop the server and delete its folder."""
        self.stop()
        shutil.rmtree(self.folder, ignore_errors=True)

    def __enter__(self) -> PostgresServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
