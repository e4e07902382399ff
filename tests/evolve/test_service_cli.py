"""``evolve serve`` options: unsafe binds and bad options exit 2; a live service checks tokens."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from hormodular.evolve.service.cli import is_loopback, main, register_service, settings_from_args

from .test_service_runs import ServiceProcess


def parse(*argv: str) -> argparse.Namespace:
    """Parse ``serve`` options the way the command line does."""
    parser = argparse.ArgumentParser()
    register_service(parser.add_subparsers(dest="command"))
    return parser.parse_args(["serve", *argv])


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--host", "0.0.0.0"], "--host: refusing to listen on non-loopback address"),
        (["--host", "192.0.2.7"], "--host: refusing to listen on non-loopback address"),
        (["--token", "short"], "--token: use a token of at least 8 characters"),
        (["--workers", "0"], "--workers: must be at least 1"),
        (["--max-runs", "-1"], "--max-runs: must be at least 0"),
        (["--db", "mysql://u@h/d"], "--db: unsupported database 'mysql'"),
        (["--ray-address", "h:1"], "--ray-address: only meaningful with --executor ray"),
        (["--max-budget", "0"], "--max-budget: must be positive"),
    ],
)
def test_bad_options_exit_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["serve", *argv]) == 2
    assert message in capsys.readouterr().err


def test_settings_from_options(tmp_path: Path) -> None:
    db = f"sqlite:///{tmp_path / 'x.db'}"
    settings = settings_from_args(
        parse("--host", "0.0.0.0", "--token", "long-enough", "--db", db, "--max-runs", "3")
    )
    assert (settings.db_url, settings.token, settings.max_runs) == (db, "long-enough", 3)
    default = settings_from_args(parse())
    assert default.db_url.startswith("sqlite:///") and default.db_url.endswith("evolve-service.db")
    assert default.executor == "local" and default.token is None
    assert settings_from_args(parse("--db", "memory://")).db_url == "memory://"


def test_serve_is_a_hormodular_evolve_command(capsys: pytest.CaptureFixture[str]) -> None:
    from hormodular.cli import main as hormodular_main

    with pytest.raises(SystemExit) as stop:
        hormodular_main(["evolve", "serve", "--help"])
    assert stop.value.code == 0
    assert "--ray-address" in capsys.readouterr().out
    assert hormodular_main(["evolve", "serve", "--host", "0.0.0.0"]) == 2
    assert "--host: refusing" in capsys.readouterr().err


def test_loopback_names() -> None:
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("example.org")


def test_live_service_requires_the_token(tmp_path: Path) -> None:
    service = ServiceProcess(
        f"sqlite:///{tmp_path / 'runs.db'}", tmp_path / "log", "--token", "live-token-123"
    )
    try:
        assert service.client.get("/api/runs").status_code == 401
        authorised = {"Authorization": "Bearer live-token-123"}
        assert service.client.get("/api/runs", headers=authorised).json() == []
    finally:
        service.stop()
