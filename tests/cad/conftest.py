"""Shared fixtures of the CAD tests."""

from __future__ import annotations

import pytest

from hormodular.cad import REPYModule, build_parts, load_servo


@pytest.fixture(scope="session", params=["futaba3003s", "towerpro-sg90"])
def module_build(request, tmp_path_factory):
    """``(module, out folder, parts.json dict)`` of ``cad build`` for each built-in servo."""
    servo = load_servo(request.param)
    module = REPYModule(servo)
    out = tmp_path_factory.mktemp(f"build-{servo.name}")
    return module, out, build_parts(servo, module.pcb, out, module=module)
