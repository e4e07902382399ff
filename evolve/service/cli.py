"""``hormodular evolve serve``: run the evolve HTTP service (FastAPI on uvicorn).

:func:`register_service` adds the ``serve`` sub-command to the ``evolve`` group of
:mod:`hormodular.evolve.cli`. Heavy imports (FastAPI, SQLAlchemy, Ray) happen in the handler.
"""

from __future__ import annotations

import argparse
import ipaddress
import logging
import sys
from typing import Any

from hormodular.errors import HormodularError

log = logging.getLogger("hormodular.evolve")

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8765


def register_service(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``serve`` to the ``evolve`` command group's sub-parsers."""
    parser = subparsers.add_parser(
        "serve",
        help="serve persistent, resumable evolution runs over HTTP with a dashboard",
        description="Start the evolve service: an HTTP API (OpenAPI at /openapi.json) and a "
        "dashboard at /. Runs are stored in SQLite (default) or PostgreSQL, resume after "
        "a crash, and are evaluated by local worker processes or a Ray cluster.",
    )
    parser.add_argument("--host", default=DEFAULT_HOST, help="address to bind (default loopback)")
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help="TCP port (0 = any free)")
    parser.add_argument(
        "--db",
        metavar="URL",
        help="sqlite:///PATH, postgresql://USER@HOST:PORT/DB or memory:// (nothing is kept "
        "after the service ends; default: SQLite under the user data directory)",
    )
    parser.add_argument("--executor", choices=("local", "ray"), default="local")
    parser.add_argument("--ray-address", metavar="ADDR", help="Ray cluster (HOST:PORT or auto)")
    parser.add_argument(
        "--workers", type=int, metavar="N", help="worker processes (default: the core count)"
    )
    parser.add_argument(
        "--token", help="require 'Authorization: Bearer TOKEN' (needed off loopback)"
    )
    parser.add_argument(
        "--max-runs",
        type=int,
        default=2,
        metavar="N",
        help="runs executed at once (default 2; 0 = API-only node)",
    )
    parser.add_argument(
        "--max-budget",
        type=float,
        metavar="S",
        help="largest population × generations × time_s of one run, in simulated seconds",
    )
    parser.add_argument(
        "--max-upload", type=int, metavar="BYTES", help="largest robot file upload (256 KiB)"
    )
    parser.set_defaults(func=serve)


def is_loopback(host: str) -> bool:
    """True for ``localhost`` and loopback IP addresses."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def settings_from_args(args: argparse.Namespace):  # -> ServiceSettings (import kept lazy)
    """Validate the options and build the service settings.

    Raises:
        ServiceError: naming the option at fault.
    """
    from hormodular.evolve.service.app import ServiceError, ServiceSettings
    from hormodular.evolve.service.memstore import MEMORY_URL
    from hormodular.evolve.service.sqlstore import default_database_url, normalise_database_url

    if not is_loopback(args.host) and not args.token:
        raise ServiceError(
            f"refusing to listen on non-loopback address {args.host!r} without --token",
            field="--host",
        )
    if args.token is not None and len(args.token) < 8:
        raise ServiceError("use a token of at least 8 characters", field="--token")
    if args.workers is not None and args.workers < 1:
        raise ServiceError(f"must be at least 1, got {args.workers}", field="--workers")
    if args.max_runs < 0:
        raise ServiceError(f"must be at least 0, got {args.max_runs}", field="--max-runs")
    if not 0 <= args.port <= 65535:
        raise ServiceError(f"not a TCP port: {args.port}", field="--port") from None
    if args.ray_address and args.executor != "ray":
        raise ServiceError("only meaningful with --executor ray", field="--ray-address")
    db_url = args.db or default_database_url()
    if db_url != MEMORY_URL:
        normalise_database_url(db_url)
    extra: dict[str, Any] = {}
    if args.max_budget is not None:
        if args.max_budget <= 0:
            raise ServiceError("must be positive", field="--max-budget")
        extra["max_budget_s"] = float(args.max_budget)
    if args.max_upload is not None:
        if args.max_upload < 1:
            raise ServiceError("must be positive", field="--max-upload")
        extra["max_upload_bytes"] = int(args.max_upload)
    return ServiceSettings(
        db_url=db_url,
        executor=args.executor,
        ray_address=args.ray_address,
        workers=args.workers,
        token=args.token,
        max_runs=args.max_runs,
        **extra,
    )


def serve(args: argparse.Namespace) -> int:
    """Run the service until interrupted."""
    settings = settings_from_args(args)
    import gc
    import socket

    import uvicorn

    from hormodular.evolve.service.app import ServiceError, create_app

    family = socket.AF_INET6 if ":" in args.host else socket.AF_INET
    # proto=IPPROTO_TCP matters: asyncio only turns Nagle off (TCP_NODELAY) on sockets that
    # say they are TCP; without it every response waits ~40 ms for a delayed ACK.
    listener = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    listener.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    try:
        listener.bind((args.host, args.port))
    except OSError as error:
        listener.close()
        raise ServiceError(
            f"cannot listen on {args.host}:{args.port}: {error}", field="--port"
        ) from None
    # Bound here (not by uvicorn) so that --port 0 can report the port it got.
    port = listener.getsockname()[1]
    app = create_app(settings)
    # What the imports built lives as long as the service: keep it out of the collector's
    # full passes, which otherwise scanned it all and stalled every request for 110-145 ms
    # (measured with 50 clients, 2026-12-22).
    gc.freeze()
    # Run lifecycle events (started, generation, done/failed/cancelled) are INFO lines
    # of hormodular.evolve, on stderr: a service says what it runs without -v.
    if log.getEffectiveLevel() > logging.INFO:
        log.setLevel(logging.INFO)
    config = uvicorn.Config(app, log_level="warning", access_log=False, timeout_graceful_shutdown=5)
    print(f"hormodular evolve service on http://{args.host}:{port}/", flush=True)
    uvicorn.Server(config).run(sockets=[listener])
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m hormodular.evolve.service.cli serve ...``: the same command, standalone."""
    parser = argparse.ArgumentParser(prog="hormodular evolve")
    register_service(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")

    try:
        return int(args.func(args))
    except HormodularError as error:
        print(f"hormodular: error: {error.message}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
