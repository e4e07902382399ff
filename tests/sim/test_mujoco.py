"""MuJoCo engine: the MJCF read by MuJoCo's compiler, servo model, rest pose, determinism.

The thesis' sanity tests run on both 3-D engines in ``test_bullet.py``.
"""

from __future__ import annotations

import math
import re
from typing import Any, Literal

import numpy as np
import pytest

from hormodular.cad import builtin_servos, load_servo
from hormodular.controller import RobotInterface
from hormodular.robots import bundled_robot_names, load_robot
from hormodular.sim.assembly import assemble
from hormodular.sim.episode import cached_simulated_robot, evaluate_gait
from hormodular.sim.gaits import wave_gait
from hormodular.sim.geometry import geometry_for
from hormodular.sim.merging import hidden_pairs, rigid_groups
from hormodular.sim.mjcf import build_mjcf, mesh_assets, mjcf_text
from hormodular.sim.mujoco_engine import MujocoRobot, import_mujoco
from hormodular.sim.settings import SimSettings
from hormodular.sim.urdf import urdf_text

mujoco = import_mujoco()  # sets MUJOCO_GL first, so that later renders find EGL

#: Digest: hinge axis at the centre of a 55 x 55 mm (Futaba) / 38 x 38 mm (SG90) section.
HINGE_HEIGHT_M = {"futaba3003s": 0.0275, "towerpro-sg90": 0.019}


def _urdf_in_mujoco(robot, servo: str) -> Any:  # a mujoco.MjModel (mujoco ships no types)
    """The project's URDF compiled by MuJoCo's URDF reader, plus a ``<mujoco>`` block.

    The block keeps the links bolted to the fixed root as bodies (MuJoCo would fuse them
    into the world and drop their mass) and the mesh paths as written.
    """
    from hormodular.sim.urdf import mesh_files

    geometry = geometry_for(servo)
    text = urdf_text(assemble(robot, geometry)).replace(
        "</robot>",
        '<mujoco><compiler fusestatic="false" strippath="false" discardvisual="true"/>'
        "</mujoco></robot>",
    )
    assets = {path: mesh.export(file_type="stl") for path, mesh in mesh_files(geometry).items()}
    return mujoco.MjModel.from_xml_string(text, assets)


@pytest.mark.slow
@pytest.mark.parametrize("servo", builtin_servos())
def test_every_bundled_robot_gives_an_mjcf_and_urdf_mujoco_compiles(servo, tmp_path):
    for name in bundled_robot_names():
        robot = load_robot(name)
        path = build_mjcf(robot, load_servo(servo), tmp_path)
        model = mujoco.MjModel.from_xml_path(str(path))
        assembly = assemble(robot, geometry_for(servo))
        modules = len(assembly.modules)
        groups = len(set(rigid_groups(assembly).values()))
        assert (model.nbody, model.njnt, model.nu) == (groups + 1, modules + 1, modules), name
        assert model.nv == modules + 6  # the free root and one hinge per module
        urdf = _urdf_in_mujoco(robot, servo)
        assert urdf.nv == modules  # MuJoCo keeps a URDF's root fixed
        # Both readings agree on the robot's mass and where its centre of mass is.
        assert model.body_subtreemass[0] == pytest.approx(urdf.body_subtreemass[0], rel=1e-6)
        for m in (model, urdf):
            assert np.all(m.jnt_range[m.jnt_type == mujoco.mjtJoint.mjJNT_HINGE] != 0)
        com = []
        for m in (model, urdf):
            data = mujoco.MjData(m)
            mujoco.mj_forward(m, data)
            com.append(data.subtree_com[0] - data.xpos[1])  # from the root body's frame
        np.testing.assert_allclose(com[0], com[1], atol=1e-6)


def test_unproven_merges_get_explicit_contact_pairs():
    assembly = assemble(load_robot("MultiDof-7-tripod"), geometry_for("futaba3003s"))
    pieces = {h: len(assembly.geometry.half(h).collision) for h in ("lower", "upper")}
    expected = sum(pieces[p.near[1]] * pieces[p.far[1]] for p in hidden_pairs(assembly))
    assert expected > 0
    exact = mujoco.MjModel.from_xml_string(mjcf_text(assembly), mesh_assets(assembly.geometry))
    unproven = mujoco.MjModel.from_xml_string(
        mjcf_text(assembly, exact_merge=False), mesh_assets(assembly.geometry)
    )
    assert (exact.npair, unproven.npair) == (0, expected)


def test_the_servo_actuators_carry_the_stall_torque_and_the_p_gain():
    assembly = assemble(load_robot("Kusanagi-2"), geometry_for("futaba3003s"))
    text = mjcf_text(assembly)
    ranges = re.findall(r'forcerange="([^"]+)"', text)
    assert ranges == ["-0.4 0.4"] * 2  # Futaba S3003 stall torque (servo file)
    kp = [float(v) for v in re.findall(r' kp="([^"]+)"', text)]
    kv = [float(v) for v in re.findall(r' kv="([^"]+)"', text)]
    assert [p / v for p, v in zip(kp, kv, strict=True)] == pytest.approx([8.3, 8.3])


@pytest.mark.slow
@pytest.mark.parametrize("servo", sorted(HINGE_HEIGHT_M))
def test_a_module_lying_flat_has_its_hinge_at_half_the_cross_section(servo):
    sim = MujocoRobot(load_robot("Kusanagi-2"), servo=servo, settings=SimSettings(settle_s=0.5))
    try:
        assert isinstance(sim, RobotInterface)
        mujoco.mj_kinematics(sim.model, sim.data)
        hinges = sim.model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE
        heights = sim.data.xanchor[hinges][:, 2]
        # MuJoCo's soft contacts let the robot sink a fraction of a millimetre.
        np.testing.assert_allclose(heights, HINGE_HEIGHT_M[servo], atol=0.0005)
    finally:
        sim.close()


@pytest.mark.slow
def test_the_servo_follows_the_p_loop_its_speed_limit_and_stall_torque():
    sim = MujocoRobot(load_robot("Kusanagi-2"), settings=SimSettings(settle_s=0.5))
    try:
        target = math.radians(20.0)
        sim.set_joint_angles([0.0, 20.0])
        sim.advance(0.02)  # the motor's reflected inertia takes ~10 ms to follow
        errors, speeds = [], []
        for _ in range(8):
            errors.append(target - math.radians(sim.joint_angles()[1]))
            sim.advance(sim.time_step_s)
            speeds.append(sim.joint_speeds()[1])
        # Speed = 8.3/s x error (the original servo controller), as PyBullet's.
        for error, speed in zip(errors, speeds, strict=True):
            assert speed == pytest.approx(8.3 * error, rel=0.15)
        sim.set_joint_angles([0.0, 90.0])
        start, speeds = sim.joint_angles()[1], []
        for _ in range(20):
            sim.advance(sim.time_step_s)
            speeds.append(sim.joint_speeds()[1])
            assert np.all(np.abs(sim.data.actuator_force) <= sim.servo.stall_torque_nm + 1e-9)
        limit = sim.servo.no_load_speed_rad_s
        # One step may overshoot while the motor accelerates at stall torque (4 ms steps);
        # from then on the joint runs at the no-load speed, and never covers more.
        assert max(speeds) < 1.2 * limit
        assert max(speeds[5:]) == pytest.approx(limit, rel=0.02)
        moved = math.radians(sim.joint_angles()[1] - start)
        assert moved <= limit * 20 * sim.time_step_s
    finally:
        sim.close()


@pytest.mark.slow
def test_episodes_are_deterministic():
    snake = load_robot("Kusanagi-3")
    gait = wave_gait(snake, 40.0, 0.0, 90.0)
    first = evaluate_gait(snake, gait, 1.0, time_s=2.0, engine="mujoco")
    wave = evaluate_gait(snake, wave_gait(snake, 60.0, 0.0, 120.0), 1.0, engine="mujoco")
    again = evaluate_gait(snake, gait, 1.0, time_s=2.0, engine="mujoco")
    assert first.distance_m == again.distance_m != wave.distance_m
    np.testing.assert_array_equal(first.trajectory, again.trajectory)


@pytest.mark.slow
def test_with_coulomb_friction_a_gait_goes_as_far_whichever_way_it_starts():
    # A seed shifts the drop by up to 1 mm and turns it by up to 1 degree. The elliptic
    # cone's friction is the same in every direction, so the distance cannot change; the
    # pyramidal cone's four edges lie along the world's X and Y axes, so it does.
    snake = load_robot("Kusanagi-3")
    gait = wave_gait(snake, 60.0, 0.0, 120.0)

    def distances(cone: Literal["elliptic", "pyramidal"]) -> list[float]:
        return [
            evaluate_gait(
                snake,
                gait,
                1.0,
                time_s=3.0,
                engine="mujoco",
                settings=SimSettings(mujoco_cone=cone, seed=seed),
            ).distance_m
            for seed in (None, 7)
        ]

    straight, turned = distances("elliptic")
    assert straight > 0.05
    assert turned == pytest.approx(straight, rel=1e-9)
    straight, turned = distances("pyramidal")
    assert turned != pytest.approx(straight, rel=1e-3)


@pytest.mark.slow
def test_non_adjacent_bodies_collide_when_a_snake_coils_up():
    sim = MujocoRobot(load_robot("Kusanagi-8"), settings=SimSettings(settle_s=0.2))
    try:
        # 75° coils the tail onto the head (and module 3). At 90° the closed ring folds
        # joint 3 to 0°, a toggle that multiplies the stall torques to ~15 N per contact,
        # and MuJoCo's soft contacts yield 3.1 mm under it (measured 2026-12-22).
        sim.set_joint_angles([75.0] * 8)
        sim.advance(2.0)
        model, data = sim.model, sim.data
        touching = []
        for contact in data.contact[: data.ncon]:
            a, b = model.geom_bodyid[contact.geom1], model.geom_bodyid[contact.geom2]
            if 0 not in (a, b) and model.body_parentid[a] != b and model.body_parentid[b] != a:
                touching.append(contact.dist)
        # The coiled snake's tail meets its head: they touch and do not pass through.
        assert touching and min(touching) > -0.002
    finally:
        sim.close()


@pytest.mark.slow
def test_one_body_per_half_welded_is_the_same_robot():
    """``merge_fixed_links=False`` (reconfiguration's model): bolted halves are bodies
    without a joint; MuJoCo welds them, so the robot is the merged model's up to rounding.

    The settled pose agrees to rounding. A walk amplifies rounding (this wave is 2.6 %
    apart after 1 s, 2.2 % after 5 s, measured 2026-12-22), so it is held to 5 %.
    """
    quad = load_robot("MultiDof-9-quad")
    text = mjcf_text(assemble(quad, geometry_for("futaba3003s")), merged=False)
    assert text.count("<body ") == 2 * quad.module_count
    assert text.count('type="hinge"') == quad.module_count
    settings = [SimSettings(merge_fixed_links=m) for m in (True, False)]
    # The engines evaluate_gait below reuses: each model is compiled once.
    merged, welded = (
        cached_simulated_robot(quad, engine="mujoco", servo="futaba3003s", settings=s)
        for s in settings
    )
    merged.reset()
    welded.reset()
    np.testing.assert_allclose(welded.centre_of_mass(), merged.centre_of_mass(), atol=1e-6)
    np.testing.assert_allclose(welded.joint_angles(), merged.joint_angles(), atol=0.01)
    gait = wave_gait(quad, 40.0, 0.0, 90.0)
    speeds = [
        evaluate_gait(quad, gait, 1.0, time_s=5.0, engine="mujoco", settings=s).speed_cm_s
        for s in settings
    ]
    assert speeds[1] == pytest.approx(speeds[0], rel=0.05)
