"""Free loopback ports for the servers the benchmarks and tests start."""

from __future__ import annotations

import socket


def free_port() -> int:
    """A TCP port free on the loopback interface right now."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])
