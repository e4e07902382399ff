"""The ``urdf`` and ``sim`` commands: outputs, JSON shapes, errors (exit status 2)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

from hormodular.cli import main
from hormodular.robots import load_robot

REPO = Path(__file__).resolve().parents[2]
RUN_KEYS = {
    "robot",
    "engine",
    "distance_m",
    "speed_cm_s",
    "sim_time_s",
    "wall_s",
    "real_time_factor",
    "ids",
}


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_urdf_build_writes_a_checked_urdf(tmp_path, capsys):
    result = _json(capsys, ["urdf", "build", "Kusanagi-3", "--out", str(tmp_path), "--json"])
    assert result["checked"] and Path(result["urdf"]) == tmp_path / "Kusanagi-3.urdf"
    assert (tmp_path / "meshes").is_dir()


def test_unknown_robot_and_broken_servo_file_exit_2_with_a_message(tmp_path, capsys):
    assert main(["urdf", "build", "NoSuchRobot", "--out", str(tmp_path)]) == 2
    assert "NoSuchRobot" in capsys.readouterr().err
    servo = tmp_path / "broken.yaml"
    servo.write_text("name: broken\nmass_g: -3\n")
    assert (
        main(["urdf", "build", "Kusanagi-2", "--servo-file", str(servo), "--out", str(tmp_path)])
        == 2
    )
    error = capsys.readouterr().err
    assert error.startswith("hormodular: error: ") and "broken.yaml" in error
    assert not (tmp_path / "Kusanagi-2.urdf").exists()


def test_planar_engine_rejects_the_tripod_with_exit_2(capsys):
    assert main(["sim", "run", "MultiDof-7-tripod", "--engine", "planar", "--time", "1"]) == 2
    assert "joint 1" in capsys.readouterr().err


@pytest.mark.slow
def test_sim_run_json_and_trajectory(tmp_path, capsys):
    csv = tmp_path / "traj.csv"
    argv = ["sim", "run", "Kusanagi-2", "--wave", "60,0,120", "--time", "2", "--json"]
    result = _json(capsys, [*argv, "--trajectory", str(csv)])
    assert set(result) == RUN_KEYS
    assert result["engine"] == "bullet" and result["ids"] is None
    assert result["sim_time_s"] == pytest.approx(2.0)
    assert result["speed_cm_s"] == pytest.approx(100 * result["distance_m"] / 2.0)
    lines = csv.read_text().splitlines()
    assert lines[0] == "t_s,x_m,y_m,z_m" and len(lines) == 1 + 21  # 10 Hz, both ends


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::hormodular.controller.OscillatorLimitWarning")
def test_sim_run_with_the_thesis_protocol_reports_the_final_ids(capsys):
    argv = ["sim", "run", "MultiDof-7-tripod", "--controller", "hormone", "--time", "1"]
    result = _json(capsys, [*argv, "--protocol", "thesis", "--json"])
    assert result["protocol"] == "thesis" and result["signature"] is None
    # Digest: tripod legs 4, 5, 6 -> 83523, 83522, 83524.
    assert {k: result["ids"][k] for k in ("4", "5", "6")} == {"4": 83523, "5": 83522, "6": 83524}


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::hormodular.controller.OscillatorLimitWarning")
def test_sim_run_with_the_hormone_controller_defaults_to_the_general_protocol(capsys):
    from hormodular.controller.role_table import bundled_role_library

    argv = ["sim", "run", "MultiDof-7-tripod", "--controller", "hormone", "--time", "2"]
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(
        "MultiDof-7-tripod (bullet, hormone/general, robot-file orientations): "
    )
    (tripod,) = [t for t in bundled_role_library().values() if t.robot == "MultiDof-7-tripod"]
    assert lines[1] == f"signature {tripod.signature}"
    result = _json(capsys, [*argv, "--json"])
    assert result["protocol"] == "general" and result["safe_gait"] == []
    assert result["configuration_id"] == 1  # the thesis' tripod
    assert result["distance_m"] > 0.005  # it walks (under 1 mm when every joint holds 0)


@pytest.mark.slow
def test_sim_run_without_a_table_keeps_the_robot_still_and_names_its_signature(capsys):
    argv = ["sim", "run", "Kusanagi-3", "--controller", "hormone", "--time", "1"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "hormone/general" in text
    assert "safe gait (joint at 0) on modules [0, 1, 2]" in text
    (signature,) = [line.split()[1] for line in text.splitlines() if line.startswith("signature")]
    assert signature.startswith("g1-")
    still = _json(capsys, [*argv, "--json"])
    assert still["signature"] == signature and still["distance_m"] < 1e-4
    # The wave's table, keyed by final module ID, is re-keyed by role and walks.
    walking = _json(capsys, [*argv, "--wave", "60,0,120", "--json"])
    assert walking["safe_gait"] == [] and walking["distance_m"] > 1e-3


@pytest.mark.slow
def test_sim_run_refuses_role_tables_with_the_thesis_protocol(tmp_path, capsys):
    from hormodular.controller.role_table import bundled_role_library

    table = next(iter(bundled_role_library().values())).write(tmp_path / "role.txt")
    argv = ["sim", "run", "MultiDof-7-tripod", "--controller", "hormone", "--time", "0.2"]
    assert main([*argv, "--protocol", "thesis", "--role-table", str(table)]) == 2
    assert "--role-table" in capsys.readouterr().err
    # A table keyed by module ID where a role table belongs, and the other way round.
    gait = tmp_path / "gait-table.txt"
    gait.write_text((REPO / "controller" / "data" / "gait-MultiDof-7-tripod.txt").read_text())
    assert main([*argv, "--role-table", str(gait)]) == 2
    assert "keyed by module ID" in capsys.readouterr().err
    assert main([*argv, "--gait", str(table)]) == 2
    assert "role-keyed" in capsys.readouterr().err


@pytest.mark.slow
def test_a_fresh_process_gives_the_same_numbers(capsys):
    args = [
        "sim",
        "run",
        "Kusanagi-3",
        "--wave",
        "40,0,90",
        "--time",
        "1.5",
        "--seed",
        "3",
        "--json",
    ]
    here = _json(capsys, args)
    command = [sys.executable, "-m", "hormodular.cli", *args]
    fresh = json.loads(subprocess.run(command, capture_output=True, text=True, check=True).stdout)
    assert fresh["distance_m"] == here["distance_m"]


@pytest.mark.slow
def test_render_gif_filmstrip_and_plot(tmp_path, capsys):
    gif, png, plot = tmp_path / "g.gif", tmp_path / "strip.png", tmp_path / "traj.png"
    common = ["--wave", "60,0,120", "--time", "1", "--width", "80", "--height", "60"]
    assert (
        main(["sim", "render", "Kusanagi-2", *common, "--out", str(gif), "--plot", str(plot)]) == 0
    )
    with Image.open(gif) as image:
        assert image.n_frames == 7 and image.size == (80, 60)  # t = 0 and 6 fps for 1 s
    assert Image.open(plot).size[0] > 100
    assert (
        main(["sim", "render", "Kusanagi-3", "--engine", "planar", *common, "--out", str(png)]) == 0
    )
    assert Image.open(png).size == (6 * 80, 60)
    capsys.readouterr()


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::hormodular.controller.OscillatorLimitWarning")
def test_render_with_the_hormone_controller_takes_the_protocol_options(tmp_path, capsys):
    def rendered(robot: str, *options: str) -> float:
        out = tmp_path / f"{robot}{len(options)}.png"
        argv = ["sim", "render", robot, "--time", "1", "--width", "32", "--height", "24"]
        assert main([*argv, "--out", str(out), *options]) == 0
        assert Image.open(out).size == (6 * 32, 24)
        return float(capsys.readouterr().out.split("(")[1].split(" m")[0])

    # The same gait, the general protocol (default) one period sooner: both walk.
    assert rendered("MultiDof-7-tripod", "--controller", "hormone") > 0.005
    assert rendered("MultiDof-7-tripod", "--controller", "hormone", "--protocol", "thesis") > 0.005
    assert rendered("Kusanagi-3", "--controller", "hormone") < 1e-3  # no table: safe gait
    open_loop = ["sim", "render", "Kusanagi-3", "--protocol", "general"]
    assert main([*open_loop, "--out", str(tmp_path / "x.png")]) == 2
    assert not (tmp_path / "x.png").exists()


@pytest.mark.slow
def test_sim_run_hormone_on_the_planar_engine(capsys):
    argv = ["sim", "run", "Kusanagi-3", "--engine", "planar", "--controller", "hormone"]
    argv += ["--wave", "60,0,120", "--time", "2", "--json"]
    general = _json(capsys, argv)
    thesis = _json(capsys, [*argv, "--protocol", "thesis"])
    assert general["engine"] == "planar" and general["protocol"] == "general"
    assert thesis["protocol"] == "thesis" and thesis["signature"] is None
    assert general["distance_m"] > 0.01 and thesis["distance_m"] > 0.01
    assert main([*argv, "--imu-noise", "2"]) == 2  # the simulated IMU is PyBullet's


@pytest.mark.slow
def test_bench_json_shapes(capsys):
    result = _json(capsys, ["sim", "bench", "Kusanagi-2", "--time", "1", "--no-fidelity", "--json"])
    for key in ("bare", "oscillators", "controller"):
        assert result[key]["wall_s"] > 0 and result[key]["real_time_factor"] > 0
    assert result["controller_overhead"] == pytest.approx(
        result["controller"]["wall_s"] / result["bare"]["wall_s"], rel=0.01
    )
    # Kusanagi-2 merged: module 0's lower half, then each hinge's moving group (2 bodies).
    assert result["merged_links"] is True
    for floor in result["box_chain_floor"].values():
        assert floor["bodies"] == 3 and floor["cpu_real_time_factor"] > 0
    mujoco = _json(
        capsys,
        [
            "sim",
            "bench",
            "Kusanagi-2",
            "--engine",
            "mujoco",
            "--time",
            "1",
            "--no-fidelity",
            "--json",
        ],
    )
    assert set(result) - {"box_chain_floor"} <= set(mujoco)  # today's schema, and more
    assert mujoco["engine"] == "mujoco" and mujoco["merged_links"] is True
    assert mujoco["time_step_s"] == pytest.approx(0.004)
    assert mujoco["speedup_oscillators_cpu"] == pytest.approx(
        mujoco["oscillators"]["cpu_real_time_factor"] / mujoco["bullet"]["cpu_real_time_factor"],
        rel=0.01,
    )
    assert 0 < mujoco["timers"]["constraint_solver_us"] < mujoco["timers"]["step_us"]
    planar = _json(
        capsys, ["sim", "bench", "Kusanagi-2", "--engine", "planar", "--time", "1", "--json"]
    )
    assert planar["speedup"] == pytest.approx(
        planar["bullet"]["wall_s"] / planar["planar"]["wall_s"], rel=0.01
    )


@pytest.mark.parametrize("command", ["sim run", "sim render", "robot run"])
def test_another_robots_role_table_is_refused_naming_both_signatures(command, tmp_path, capsys):
    from hormodular.controller import discover

    table = REPO / "controller" / "data" / "roles" / "role-MultiDof-7-tripod.txt"
    argv = [*command.split(), "Kusanagi-2", "--controller", "hormone", "--role-table", str(table)]
    argv += {
        "sim run": ["--time", "0.2"],
        "sim render": ["--time", "0.2", "--out", str(tmp_path / "x.gif")],
        "robot run": ["--port", "loop://", "--time", "0.2"],
    }[command]
    assert main(argv) == 2
    err = capsys.readouterr().err
    own = discover(load_robot("Kusanagi-2"), protocol="general").signature
    other = discover(load_robot("MultiDof-7-tripod"), protocol="general").signature
    assert "--role-table" in err and own in err and other in err
    assert not (tmp_path / "x.gif").exists()


def test_bench_text_is_a_readable_table() -> None:
    from hormodular.sim.cli import bench_text

    result = {
        "robot": "Kusanagi-2",
        "sim_time_s": 30.0,
        "bare": {"wall_s": 0.5, "real_time_factor": 60.0},
        "controller": {"wall_s": 0.75, "real_time_factor": 40.0, "speed_cm_s": 4.22},
        "fidelity": [{"gait": "wave 40,0,90", "ratio": 1.035}],
        "box_chain_floor": {"default": {"bodies": 3, "cpu_s": 0.0102}},
    }
    lines = bench_text(result).splitlines()
    assert "{" not in "".join(lines) and "[" not in "".join(lines)
    assert lines[0] == "robot:      Kusanagi-2" and lines[1] == "sim_time_s: 30"
    header = lines.index("episode     wall_s  real_time_factor  speed_cm_s")
    assert lines[header + 1] == "bare           0.5                60           -"
    assert lines[header + 2] == "controller    0.75                40        4.22"
    assert "fidelity:" in lines and "1  wave 40,0,90  1.035" in lines
    assert "default       3  0.0102" in lines


def test_urdf_build_takes_a_board_file_for_an_own_servo(tmp_path, capsys):
    import re

    import yourdfpy

    text = (REPO / "docs" / "cad.md").read_text(encoding="utf-8")
    for name in ("my-servo.yaml", "my-board.yaml"):
        body = re.search(rf"`{name}`:\n\n```yaml\n(.*?)```", text, flags=re.S).group(1)
        (tmp_path / name).write_text(body, encoding="utf-8")
    argv = ["urdf", "build", "Kusanagi-2", "--servo-file", str(tmp_path / "my-servo.yaml")]
    assert main([*argv, "--out", str(tmp_path / "a")]) == 2  # its default board is too small
    assert "side_mm 36.4 would be enough" in capsys.readouterr().err
    argv += ["--pcb-file", str(tmp_path / "my-board.yaml"), "--out", str(tmp_path / "b")]
    assert main(argv) == 0
    urdf = yourdfpy.URDF.load(str(tmp_path / "b" / "Kusanagi-2.urdf"), build_scene_graph=False)
    assert len(urdf.actuated_joints) == 2
    with pytest.raises(SystemExit):  # one board or the other
        main([*argv[:-1], str(tmp_path / "c"), "--pcb", "skymega"])


def test_reconfigure_lists_the_bundled_scenarios(capsys):
    from hormodular.sim.scenario import bundled_scenario_names

    assert main(["sim", "reconfigure", "--list", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == bundled_scenario_names()
    assert {r["robot"] for r in rows} == {"MultiDof-9-quad", "MultiDof-11-2"}
    assert main(["sim", "reconfigure", "--list"]) == 0
    text = capsys.readouterr().out
    assert "tripod-quad-tripod: MultiDof-9-quad, 30 s, 2 event(s)" in text
    assert main(["sim", "reconfigure"]) == 2
    assert "or --list" in capsys.readouterr().err
