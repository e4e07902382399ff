"""``hormodular sim robustness``: report shape, determinism, sweeps, bad input (exit 2)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from PIL import Image

from hormodular.cli import main

ARGV = ["sim", "robustness", "Kusanagi-2", "--wave", "60,0,120", "--time", "1", "--samples", "3"]
FACTORS = {
    "friction",
    "mass_scale",
    "stall_torque_scale",
    "no_load_speed_scale",
    "deadband_deg",
    "latency_s",
    "calibration_offset_deg",
    "floor_tilt_deg",
}


def _report(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[dict, list[dict]]:
    assert main(argv) == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    return lines[-1], lines[:-1]


@pytest.mark.slow
def test_report_shape_statistics_and_same_seed_same_numbers(tmp_path, capsys):
    plot = tmp_path / "robust.png"
    report, progress = _report(capsys, [*ARGV, "--seed", "5", "--json", "--plot", str(plot)])
    assert {"nominal_cm_s", "mean_cm_s", "p10_cm_s", "worst_cm_s", "samples", "sensitivity"} <= set(
        report
    )
    speeds = [s["speed_cm_s"] for s in report["samples"]]
    assert len(speeds) == 3 and all(isinstance(v, float) and v > 0 for v in speeds)
    assert report["mean_cm_s"] == pytest.approx(np.mean(speeds))
    assert report["worst_cm_s"] == min(speeds)
    # 10th percentile of three values, linear interpolation: lowest + 0.2 * (middle - lowest).
    low, mid, _ = sorted(speeds)
    assert report["p10_cm_s"] == pytest.approx(low + 0.2 * (mid - low))
    assert set(report["samples"][0]["factors"]) >= FACTORS - {"calibration_offset_deg"}
    assert len(report["samples"][0]["factors"]["calibration_offsets_deg"]) == 2
    assert set(report["sensitivity"]) == FACTORS  # open loop: no IMU is read
    for points in report["sensitivity"].values():
        assert len(points) >= 3
    # The nominal point of every sweep is the nominal world.
    assert report["sensitivity"]["mass_scale"]["1"] == report["nominal_cm_s"]
    assert report["sensitivity"]["friction"]["0.5"] == pytest.approx(report["nominal_cm_s"])
    assert progress and progress[-1]["done"] == progress[-1]["total"]
    assert Image.open(plot).format == "PNG"

    again, _ = _report(capsys, [*ARGV, "--seed", "5", "--json", "--workers", "2"])
    assert again["samples"] == report["samples"]
    assert again["sensitivity"] == report["sensitivity"]
    other, _ = _report(capsys, [*ARGV, "--seed", "6", "--json"])
    assert other["samples"][0]["factors"] != report["samples"][0]["factors"]
    assert all(math.isfinite(v["speed_cm_s"]) for v in other["samples"])


@pytest.mark.parametrize(
    "extra, field",
    [
        (["--samples", "0"], "--samples"),
        (["--workers", "0"], "--workers"),
        (["--engine", "planar"], "--engine"),
        (["--plot", "out.svg"], "--plot"),
        (["--time", "-1"], "time"),
    ],
)
def test_bad_input_exits_2_naming_the_option(capsys, extra, field):
    try:
        status = main([*ARGV, *extra])
    except SystemExit as stop:  # refused while parsing (hormodular.argtypes)
        status = stop.code
    assert status == 2
    err = capsys.readouterr().err
    assert field in err and "Traceback" not in err


@pytest.mark.slow
def test_the_hormone_controller_reads_a_noisy_imu_and_gets_its_sweep(capsys):
    argv = ["sim", "robustness", "Kusanagi-2", "--controller", "hormone", "--time", "0.5"]
    report, _ = _report(capsys, [*argv, "--samples", "1", "--json"])
    assert set(report["sensitivity"]) == FACTORS | {"imu_noise_deg"}
    assert report["samples"][0]["factors"]["imu_noise_deg"] > 0
    assert report["sensitivity"]["imu_noise_deg"]["0"] == report["nominal_cm_s"]
    assert report["nominal_cm_s"] > 0


@pytest.mark.slow
def test_mujoco_reports_the_same_worlds_in_its_own_physics(capsys):
    bullet, _ = _report(capsys, [*ARGV, "--json"])
    mujoco, _ = _report(capsys, [*ARGV, "--json", "--engine", "mujoco"])
    assert mujoco["engine"] == "mujoco" and bullet["engine"] == "bullet"
    assert [s["factors"] for s in mujoco["samples"]] == [s["factors"] for s in bullet["samples"]]
    speeds = [s["speed_cm_s"] for s in mujoco["samples"]]
    assert all(math.isfinite(v) and v > 0 for v in speeds)
    assert speeds != [s["speed_cm_s"] for s in bullet["samples"]]
    assert set(mujoco["sensitivity"]) == FACTORS
    # A factor moves MuJoCo's walk: the friction sweep is not flat.
    assert len(set(mujoco["sensitivity"]["friction"].values())) > 1
