"""The wheel installed without extras runs the robots, the controller and the protocol.

Builds the wheel, installs it into a fresh venv with the core dependencies only, and
runs there what a robot's own computer needs: ``hormodular discover``, the
controller's Python API and the firmware's serial protocol. A command of an extra
says in one line which extra to install.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: What the wheel is not built from.
SKIP = (".git", ".venv", "build", "*.egg-info", "__pycache__", ".pytest_cache", ".ruff_cache")

#: The thesis protocol on the tripod (reference digest): the legs' final IDs, the
#: head and configuration 1.
TRIPOD_LEG_IDS = {"4": 83523, "5": 83522, "6": 83524}

API_CHECK = """
import json, sys
from hormodular.controller import discover
from hormodular.firmware import protocol
from hormodular.robots import load_robot

result = discover(load_robot("MultiDof-7-tripod"), protocol="thesis")
heavy = [m for m in ("pybullet", "manifold3d", "fastapi", "ray", "matplotlib", "scipy")
         if m in sys.modules]
print(json.dumps({
    "ids": result.ids, "heads": result.heads, "configuration": result.configuration_id,
    "crc": protocol.crc16(b"123456789"), "frame": protocol.toggle_led().hex(),
    "heavy": heavy,
}))
"""


def _cobs_decode(block: bytes) -> bytes:
    """COBS decoding (Cheshire and Baker, 1999), written out for the test."""
    out, i = bytearray(), 0
    while i < len(block):
        code = block[i]
        out += block[i + 1 : i + code]
        i += code
        if code < 0xFF and i < len(block):
            out.append(0)
    return bytes(out)


@pytest.fixture(scope="module")
def core_venv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh venv with the wheel and the core dependencies only (uv: pip's work, faster)."""
    tmp = tmp_path_factory.mktemp("core")
    # Build from a copy: setuptools writes build/ next to the sources, and the
    # checkout's build/ holds the artifacts.
    source = tmp / "source"
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(*SKIP))
    uv = Path(sys.executable).with_name("uv")
    wheels = tmp / "wheels"
    subprocess.run([uv, "build", "-q", "--wheel", "--out-dir", wheels, source], check=True)
    (wheel,) = wheels.glob("hormodular-*.whl")
    target = tmp / "venv"
    subprocess.run([uv, "venv", "-q", "--seed", "--python", sys.executable, target], check=True)
    subprocess.run(
        [uv, "pip", "install", "-q", "--python", target / "bin" / "python", wheel], check=True
    )
    return target


@pytest.mark.slow
@pytest.mark.timeout(900)
def test_core_install_runs_discover_the_controller_and_the_protocol(
    core_venv: Path, tmp_path: Path
) -> None:
    bin_dir = core_venv / "bin"
    installed = subprocess.run(
        [bin_dir / "pip", "list", "--format", "json"], capture_output=True, text=True, check=True
    )
    names = {p["name"].lower() for p in json.loads(installed.stdout)}
    assert not names & {"pybullet", "manifold3d", "fastapi", "ray", "matplotlib", "scipy"}

    plain = subprocess.run(
        [bin_dir / "hormodular", "discover", "MultiDof-7-tripod"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=True,
    )
    assert "configuration 1" in plain.stdout.splitlines()[0]
    done = subprocess.run(
        [bin_dir / "hormodular", "discover", "MultiDof-7-tripod", "--protocol", "thesis", "--json"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=True,
    )
    found = json.loads(done.stdout)
    assert found["configuration_id"] == 1, found

    api = subprocess.run(
        [bin_dir / "python", "-c", API_CHECK],
        capture_output=True,
        text=True,
        cwd=tmp_path,  # not the checkout, whose hormodular/ folder is not the package
        check=True,
    )
    result = json.loads(api.stdout)
    assert {k: result["ids"][k] for k in TRIPOD_LEG_IDS} == TRIPOD_LEG_IDS
    assert result["heads"] == [0] and result["configuration"] == 1
    assert result["crc"] == 0x29B1  # CRC-16/CCITT-FALSE check value of "123456789"
    frame = bytes.fromhex(result["frame"])
    assert frame[0] == 0 and frame[-1] == 0
    body = _cobs_decode(frame[1:-1])
    assert body[1] == len(body) - 4  # command, length, payload, CRC-16
    assert result["heavy"] == []

    missing = subprocess.run(
        [bin_dir / "hormodular", "sim", "run", "MultiDof-7-tripod"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=False,
    )
    assert missing.returncode == 2
    assert missing.stderr.strip().splitlines() == [
        "hormodular: error: command sim needs the [sim] extra (pybullet is not installed): "
        "pip install 'hormodular[sim]'"
    ]
