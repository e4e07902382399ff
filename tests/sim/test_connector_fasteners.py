"""Every link of every bundled robot: the faces meet hole on hole and the CAD's screws fit.

For each link the four hole centres of the two mating faces coincide in the world
(faces coplanar, normals opposite), and each screw of the receiving face (or of a
back-to-back link) runs along the axis of one of the partner's holes. Checked for
both built-in servos and for a servo described by file (the fastener audit).
"""

from __future__ import annotations

import numpy as np
import pytest

from hormodular.cad import REPYModule, load_pcb, load_servo
from hormodular.robots import bundled_robot_names, load_robot
from hormodular.sim.assembly import assemble
from hormodular.sim.geometry import geometry_for

PITCH_M = 0.030  # the 30 x 30 mm connector hole square
USER_SERVO = """name: my-mg90s
description: a micro servo described by file
body: {width_mm: 12.2, length_mm: 22.8, height_mm: 28.5}
tabs: {height_mm: 18.5, length_mm: 12.0, width_mm: 4.85, thickness_mm: 2.5}
holes: {count: 2, radius_mm: 1.0, x_mm: 0.0, y_mm: 2.3}
shaft: {height_mm: 3.0, radius_mm: 2.4, y_mm: 17.1}
horn_distance_mm: 3.0
mass_g: 13.4
stall_torque_nm: 0.18
no_load_speed_rad_s: 10.47
horns:
  - {name: 1-arm, arms: 1, top_height_mm: 1.6, top_radius_mm: 3.5, hub_height_mm: 2.8,
     hub_radius_mm: 3.5, arm_length_mm: 14.0, arm_tip_radius_mm: 1.8}
"""
USER_BOARD = """name: my-41
side_mm: 38.0
thickness_mm: 1.6
holes:
  - {x_mm: 15.0, y_mm: 15.0, diameter_mm: 3.0}
"""


def _holes_world(placed, connector) -> np.ndarray:
    """(4, 3) world centres of a connector's holes (m), from its frame alone."""
    side = np.cross(connector.up, connector.normal)
    local = [
        connector.origin_m + su * side + sv * connector.up
        for su in (-PITCH_M / 2, PITCH_M / 2)
        for sv in (-PITCH_M / 2, PITCH_M / 2)
    ]
    return np.array([placed.to_world(p) for p in local])


def _servos(tmp_path) -> list[tuple[object, object]]:
    servo_file = tmp_path / "my-mg90s.yaml"
    servo_file.write_text(USER_SERVO, encoding="utf-8")
    board_file = tmp_path / "my-41.yaml"
    board_file.write_text(USER_BOARD, encoding="utf-8")
    return [
        (load_servo("futaba3003s"), None),
        (load_servo("towerpro-sg90"), None),
        (load_servo(servo_file), load_pcb(board_file)),
    ]


@pytest.mark.slow
def test_every_link_meets_hole_on_hole_and_its_screws_run_through_the_holes(tmp_path):
    for servo, pcb in _servos(tmp_path):
        geometry = geometry_for(servo, pcb=pcb)
        fasteners = REPYModule(servo, pcb).fasteners()
        for name in bundled_robot_names():
            robot = load_robot(name)
            assembly = assemble(robot, geometry)
            for link in robot.links:
                near = assembly.modules[link.module]
                far = assembly.modules[link.remote_module]
                a = geometry.connectors[link.connector]
                b = geometry.connectors[link.remote_connector]
                holes_a, holes_b = _holes_world(near, a), _holes_world(far, b)
                where = (servo.name, name, link)
                # The same four points, whatever the orientation of the link.
                distances = np.linalg.norm(holes_a[:, None] - holes_b[None], axis=2)
                assert np.all(distances.min(axis=1) < 1e-9), where
                np.testing.assert_allclose(
                    near.rotation @ a.normal, -(far.rotation @ b.normal), atol=1e-9
                )
                # The receiving face's screws (head in the back module), or the back
                # face's own for a back-to-back link, run through the partner's holes.
                if link.remote_connector == 2:
                    face, placed, partner_holes = link.connector, near, holes_b
                else:
                    face, placed, partner_holes = link.remote_connector, far, holes_a
                screws = [f for f in fasteners if f.connector == face]
                assert len(screws) == 4, where
                for screw in screws:
                    start = placed.to_world(np.asarray(screw.origin_mm) * 1e-3)
                    axis = placed.rotation @ np.asarray(screw.axis)
                    offsets = partner_holes - start
                    off_axis = offsets - np.outer(offsets @ axis, axis)
                    assert np.min(np.linalg.norm(off_axis, axis=1)) < 1e-9, (where, screw.name)
