"""REPYModule geometry: the original's dimensions, validity of every part, frames."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from hormodular.cad import PrintabilityError, REPYModule, load_pcb, load_servo
from hormodular.cad.checks import measure, min_wall_thickness, require_printable, require_servo_fit
from hormodular.cad.export import print_pose
from hormodular.cad.geometry import to_trimesh
from hormodular.cad.parts import servo_body_box


@pytest.fixture(scope="module")
def futaba() -> REPYModule:
    return REPYModule(load_servo("futaba3003s"), load_pcb("skymega"))


@pytest.fixture(scope="module")
def sg90() -> REPYModule:
    return REPYModule(load_servo("towerpro-sg90"), load_pcb("skymega-mini"))


def test_futaba_module_has_the_original_size(futaba):
    # Digest: 55 x 55 cross-section, 82.6354 long, hinge 41.3177 from each end,
    # side connectors at x = ±25.8177. Issue #21: the upper pivot ear is thickened to
    # hold the left connector's self-tapping thread (5.18 instead of 3.82 mm), so the
    # side faces move out by about 0.7 mm each, still inside the 55 mm cross-section.
    assert futaba.cross_section_mm == pytest.approx(55.0, abs=1e-9)
    assert futaba.length_mm == pytest.approx(82.6, abs=0.5)
    assert futaba.axis_to_end_mm == pytest.approx(41.3, abs=0.5)
    assert 25.8 - 0.5 <= futaba.side_connector_offset_mm <= 27.5


def test_futaba_meshes_measure_the_stated_size(futaba):
    lower, upper = futaba.lower_mesh(), futaba.upper_mesh()
    both = trimesh.util.concatenate([lower, upper])
    low, high = both.bounds
    # Cross-section along the hinge axis (x) and up (z), length along y.
    assert high[0] - low[0] == pytest.approx(55.0, abs=0.01)
    assert high[2] - low[2] == pytest.approx(55.0, abs=0.01)
    assert high[1] - low[1] == pytest.approx(82.6, abs=0.5)
    # Hinge axis (origin) 41.3 mm from each end face.
    assert -low[1] == pytest.approx(41.3, abs=0.5)
    assert high[1] == pytest.approx(41.3, abs=0.5)
    # Ear outer faces = side connector faces (the upper half's extent in x away from
    # its base): the original's ±25.8 - 0.5 up to the cross-section's ±27.5 (the fastener audit).
    ears = upper.slice_plane([0, 0, 0], [0, 1, 0]).slice_plane([0, 10, 0], [0, -1, 0])
    assert ears.bounds[1][0] == pytest.approx(futaba.side_connector_offset_mm, abs=1e-6)
    assert -ears.bounds[0][0] == pytest.approx(futaba.side_connector_offset_mm, abs=1e-6)
    assert 25.3 <= futaba.side_connector_offset_mm <= 27.5


#: The SG90 module's length. The original's ~49.5 mm (digest) put the side holes next
#: to the front base inside the room kept behind the front base's holes for their nuts
#: (their screws threaded into nothing), so the ends are pushed out until
#: such a hole's wall (clearance radius 1.7 + 1.2 mm) clears the 45° side of the 5 mm
#: deep notch that starts 3.5 mm short of the hole row: inner face at least
#: 15 + 5 + 3.5 + √2 × 2.9 = 27.60 mm from the axis, plus the 4/39.5 × 27 = 2.73 mm wall,
#: at each end (in 0.1 mm steps from the servo's own end, so up to 0.2 mm longer).
SG90_LENGTH_MM = 2 * (15 + 5 + 3.5 + math.sqrt(2) * (1.7 + 1.2) + 4.0 / 39.5 * 27)


def test_sg90_module_is_smaller_in_every_axis(futaba, sg90):
    # Digest: SG90 variant 38 mm cross-section (its length: SG90_LENGTH_MM).
    assert sg90.cross_section_mm == pytest.approx(38.0, abs=0.5)
    assert SG90_LENGTH_MM <= sg90.length_mm <= SG90_LENGTH_MM + 0.2
    big = trimesh.util.concatenate([futaba.lower_mesh(), futaba.upper_mesh()]).extents
    small = trimesh.util.concatenate([sg90.lower_mesh(), sg90.upper_mesh()]).extents
    assert np.all(small < big - 10.0)
    assert sg90.side_connector_offset_mm < futaba.side_connector_offset_mm


@pytest.mark.parametrize("servo_name", ["futaba3003s", "towerpro-sg90"])
def test_every_part_of_every_builtin_servo_is_printable(servo_name):
    servo = load_servo(servo_name)
    module = REPYModule(servo, load_pcb(servo.default_pcb))
    solids = [("lower", module.lower(), True)]
    solids += [(f"upper-{h}", module.upper(h), False) for h in module.horns]
    assert len(solids) == 1 + len(servo.horns)
    for name, solid, lower in solids:
        printed = print_pose(solid, base_at_negative_y=lower)
        mesh = to_trimesh(printed)
        report = measure(mesh, printed)
        assert report.watertight and report.is_volume, name
        assert report.bodies == 1, name
        assert report.volume_mm3 > 1000.0, name
        assert report.min_wall_mm >= 1.2, name
        assert max(report.bbox_mm) < 200.0, name
        require_printable(name, report, print_bbox_mm=report.bbox_mm)
        # Flat on the bed: a large face area lies on z = 0 (the base's outer face).
        on_bed = (np.abs(mesh.triangles_center[:, 2]) < 1e-6) & (mesh.face_normals[:, 2] < -0.99)
        assert mesh.area_faces[on_bed].sum() > 0.5 * module.cross_section_mm**2, name


def test_horn_variants_differ(futaba):
    volumes = {h: futaba.upper(h).volume() for h in futaba.horns}
    assert len({round(v, 1) for v in volumes.values()}) == len(volumes)


def test_servo_placeholder_does_not_intersect_the_lower_part(futaba, sg90):
    for module in (futaba, sg90):
        servo = module.servo_solid()
        assert (module.lower() ^ servo).volume() < 1e-3
        assert (module.upper() ^ servo).volume() < 1e-3
        placeholder = module.servo_placeholder()
        assert placeholder.is_watertight
        # The body box is the servo's: W x L x H (+ tabs along L, shaft along the axis).
        s = module.servo
        assert placeholder.extents[2] == pytest.approx(s.body_width_mm, abs=1e-3)
        assert placeholder.extents[1] == pytest.approx(
            s.body_length_mm + 2 * s.tab_width_mm, abs=1e-3
        )
        assert placeholder.extents[0] == pytest.approx(
            s.body_height_mm + s.shaft_height_mm, abs=0.02
        )


def test_servo_fit_check_fails_when_the_body_is_too_big(futaba):
    fit = futaba.fit
    ok = servo_body_box(
        futaba.layout, (fit.servo_width_clearance_mm - 0.02, fit.servo_length_clearance_mm - 0.02)
    )
    cavity = _cavity(futaba)
    require_servo_fit(futaba.lower(), cavity, futaba.servo_solid(), ok, clearance_mm=0.25)
    too_big = servo_body_box(futaba.layout, (fit.servo_width_clearance_mm + 0.3, 0.0))
    with pytest.raises(PrintabilityError, match="clearance"):
        require_servo_fit(futaba.lower(), cavity, futaba.servo_solid(), too_big, clearance_mm=0.55)


def _cavity(module: REPYModule):
    """The lower half without its locating ribs (the cavity's own clearance)."""
    from hormodular.cad.parts import lower_half

    return lower_half(module.layout, module.fastener_plan.holes, locating=False)


def test_wall_measurement_on_known_solids():
    plate = trimesh.creation.box(extents=(40.0, 30.0, 2.0))
    assert min_wall_thickness(plate) == pytest.approx(2.0, abs=1e-3)
    outer = trimesh.creation.box(extents=(20.0, 20.0, 20.0))
    inner = trimesh.creation.box(extents=(18.0, 18.0, 18.0))
    inner.invert()
    shell = trimesh.util.concatenate([outer, inner])  # 1 mm walls all round
    assert min_wall_thickness(shell) == pytest.approx(1.0, abs=1e-3)


def test_thin_wall_is_rejected_with_a_named_check():
    outer = trimesh.creation.box(extents=(20.0, 20.0, 20.0))
    inner = trimesh.creation.box(extents=(19.0, 19.0, 19.0))
    inner.invert()
    shell = trimesh.util.concatenate([outer, inner])
    from manifold3d import Manifold

    solid = Manifold.cube([20, 20, 20], True) - Manifold.cube([19, 19, 19], True)
    report = measure(shell, solid)
    with pytest.raises(PrintabilityError) as caught:
        require_printable("box", report, print_bbox_mm=report.bbox_mm)
    assert caught.value.field == "min_wall"
    assert "0.50 mm" in caught.value.message
    two = Manifold.cube([5, 5, 5]) + Manifold.cube([5, 5, 5]).translate([10, 0, 0])
    report = measure(to_trimesh(two), two)
    with pytest.raises(PrintabilityError) as caught:
        require_printable("two", report, print_bbox_mm=report.bbox_mm)
    assert caught.value.field == "bodies"
    big = Manifold.cube([210, 10, 10])
    report = measure(to_trimesh(big), big)
    with pytest.raises(PrintabilityError) as caught:
        require_printable("big", report, print_bbox_mm=report.bbox_mm)
    assert caught.value.field == "bed"


def test_connector_frames_and_hole_squares(futaba):
    frames = futaba.connector_frames()
    assert sorted(frames) == [0, 1, 2, 3]
    a, x = futaba.axis_to_end_mm, futaba.side_connector_offset_mm
    assert np.allclose(frames[0].origin_mm[:2], [0, a]) and frames[0].link == "upper"
    assert np.allclose(frames[2].origin_mm[:2], [0, -a]) and frames[2].link == "lower"
    assert frames[1].origin_mm[0] == pytest.approx(x) and frames[1].link == "upper"
    assert frames[3].origin_mm[0] == pytest.approx(-x) and frames[3].link == "upper"
    for index, expected in {0: (0, 1, 0), 1: (1, 0, 0), 2: (0, -1, 0), 3: (-1, 0, 0)}.items():
        assert np.allclose(frames[index].normal, expected)
        assert np.allclose(frames[index].up, (0, 0, 1))
    meshes = {"upper": futaba.upper_mesh(), "lower": futaba.lower_mesh()}
    for frame in frames.values():
        mesh = meshes[frame.link]
        side = np.cross(frame.up, frame.normal)
        # Rays into the mating face: through the 4 holes of the 30 x 30 square they meet
        # no material of that part; 3 mm beside a hole (still inside the face) they do.
        starts, beside = [], []
        for su in (-15.0, 15.0):
            for sv in (-15.0, 15.0):
                point = frame.origin_mm + su * side + sv * frame.up + 5.0 * frame.normal
                starts.append(point)
                beside.append(point + 3.0 * np.sign(sv) * frame.up * -1)
        directions = np.tile(-frame.normal, (4, 1))
        assert not mesh.ray.intersects_any(np.array(starts), directions).any()
        hits = mesh.ray.intersects_any(np.array(beside), directions)
        assert hits.all()


def test_hinge_and_screws(futaba, sg90):
    assert np.allclose(futaba.hinge_origin_mm, 0.0)
    assert np.allclose(futaba.hinge_axis, (1.0, 0.0, 0.0))
    # Thesis 4.1.5: 4 servo screws + 1 pivot ("fake axis") screw; the SG90 has 2 tab holes.
    assert futaba.screw_count == 5
    assert sg90.screw_count == 3


def test_collision_meshes_are_small_convex_and_cover_the_parts(futaba, sg90):
    for module in (futaba, sg90):
        pieces = module.collision_meshes()
        assert set(pieces) == {"lower", "upper"}
        for link, meshes in pieces.items():
            assert meshes
            for mesh in meshes:
                assert mesh.is_convex and mesh.is_watertight
                assert len(mesh.faces) <= 200
            union_low = np.min([m.bounds[0] for m in meshes], axis=0)
            union_high = np.max([m.bounds[1] for m in meshes], axis=0)
            part = module.lower_mesh() if link == "lower" else module.upper_mesh()
            assert np.all(union_low <= part.bounds[0] + 0.5)
            assert np.all(union_high >= part.bounds[1] - 0.5)


def test_changing_the_servo_changes_the_geometry(tmp_path):
    # A standard-size servo of other dimensions (Hitec HS-311 class) on the SkyMega board.
    path = tmp_path / "hs311.yaml"
    path.write_text(
        "name: hs311\n"
        "body: {width_mm: 19.8, length_mm: 40.0, height_mm: 36.6}\n"
        "tabs: {height_mm: 26.0, length_mm: 19.0, width_mm: 7.15, thickness_mm: 2.6}\n"
        "holes: {count: 4, radius_mm: 2.1, x_mm: 4.9, y_mm: 3.4}\n"
        "shaft: {height_mm: 4.0, radius_mm: 2.9, y_mm: 29.9}\n"
        "horn_distance_mm: 4.0\nmass_g: 43.0\nstall_torque_nm: 0.34\n"
        "no_load_speed_rad_s: 5.2\n"
        "horns:\n"
        "  - {name: round, arms: 0, top_height_mm: 2.0, top_radius_mm: 10.0,"
        " hub_height_mm: 3.8, hub_radius_mm: 4.2}\n",
        encoding="utf-8",
    )
    module = REPYModule(load_servo(path), load_pcb("skymega"))
    assert module.cross_section_mm == pytest.approx(55.0)
    # Hinge distance from the servo alone: wall + tab width + shaft position.
    wall = 4.0 * 36.6 / 39.5
    assert module.axis_to_end_mm == pytest.approx(wall + 7.15 + 29.9, abs=1e-6)
    for name, solid, lower in [
        ("lower", module.lower(), True),
        ("upper-round", module.upper("round"), False),
    ]:
        printed = print_pose(solid, base_at_negative_y=lower)
        report = measure(to_trimesh(printed), printed)
        require_printable(name, report, print_bbox_mm=report.bbox_mm)
    assert (module.lower() ^ module.servo_solid()).volume() < 1e-3


@pytest.mark.parametrize("servo_name", ["futaba3003s", "towerpro-sg90"])
def test_joint_swings_90_degrees_each_way_without_collision(servo_name):
    from hormodular.cad.parts import horn_solid

    module = REPYModule(load_servo(servo_name))
    holder = module.lower() + module.servo_solid()
    for horn in module.horns:
        upper = module.upper(horn)
        mounted = horn_solid(module.layout, module.servo.horn(horn))
        # The horn fits its pocket and clears the lower half.
        assert (mounted ^ upper).volume() < 1e-3, horn
        assert (mounted ^ module.lower()).volume() < 1e-3, horn
        for angle in range(-90, 91, 15):
            swung = upper.rotate([float(angle), 0.0, 0.0])
            assert (holder ^ swung).volume() < 1e-3, (horn, angle)


def test_link_inertials_match_masses_and_a_box_by_hand():
    module = REPYModule(load_servo("futaba3003s"))
    assert module.pcb.name == "skymega"  # the servo's default board
    inertials = module.link_inertials()
    masses = module.link_masses_g()
    for link in ("lower", "upper"):
        assert inertials[link].mass_kg * 1000 == pytest.approx(masses[link], rel=1e-3)
        tensor = inertials[link].inertia_kg_m2
        assert np.allclose(tensor, tensor.T) and np.all(np.linalg.eigvalsh(tensor) > 0)
    # Lower link = lower half + servo (37.2 g); upper half alone.
    assert masses["lower"] - module.part_mass_g(module.lower()) == pytest.approx(37.2)
    # The lower link's centre of mass lies toward the back (-Y), the upper's to the front.
    assert inertials["lower"].com_m[1] < 0 < inertials["upper"].com_m[1]
    # Combining two boxes: parallel-axis theorem by hand.
    from hormodular.cad.module import _combine

    box = trimesh.creation.box(extents=(10.0, 10.0, 10.0))
    left, right = box.copy(), box.copy()
    left.apply_translation([-10.0, 0, 0])
    right.apply_translation([10.0, 0, 0])
    combined = _combine([(left, 0.001), (right, 0.001)])  # 1 g each
    assert combined.mass_kg == pytest.approx(0.002)
    assert np.allclose(combined.com_m, 0.0)
    own = 1.0 * (10**2 + 10**2) / 12  # g·mm² per cube about its centre
    expected_yy = 2 * (own + 1.0 * 10.0**2) * 1e-9
    assert combined.inertia_kg_m2[1, 1] == pytest.approx(expected_yy)
    assert combined.inertia_kg_m2[0, 0] == pytest.approx(2 * own * 1e-9)


def test_fit_tolerances_are_parameters():
    from hormodular.cad import CadError, Fit

    servo, pcb = load_servo("futaba3003s"), load_pcb("skymega")
    tight = REPYModule(servo, pcb, Fit())
    loose = REPYModule(servo, pcb, Fit(servo_width_clearance_mm=0.6, ear_clearance_mm=0.8))
    # A looser cavity removes material; a wider ear gap widens the module along the hinge.
    assert loose.lower().volume() < tight.lower().volume()
    assert loose.layout.half_width_mm - tight.layout.half_width_mm == pytest.approx(0.15)
    body = servo_body_box(loose.layout, (0.58, 0.48))
    require_servo_fit(loose.lower(), _cavity(loose), loose.servo_solid(), body, clearance_mm=0.48)
    with pytest.raises(CadError) as caught:
        Fit(ear_clearance_mm=-0.1)
    assert caught.value.field == "ear_clearance_mm"


def test_a_board_too_small_for_the_servo_is_refused():
    from hormodular.cad import CadError

    # Futaba: 3.82 + 0.5 + 3.82 + 37.7 + 4.2 + 2.2 = 52.2 mm along the hinge > 38 mm.
    with pytest.raises(CadError) as caught:
        REPYModule(load_servo("futaba3003s"), load_pcb("skymega-mini"))
    assert caught.value.field == "side_mm" and caught.value.source == "skymega-mini"
    # The small servo on the big board is fine (and keeps its own length).
    module = REPYModule(load_servo("towerpro-sg90"), load_pcb("skymega"))
    assert module.cross_section_mm == 55.0
    assert SG90_LENGTH_MM <= module.length_mm <= SG90_LENGTH_MM + 0.2


def test_open_or_empty_mesh_is_rejected_with_a_named_check():
    from manifold3d import Manifold

    cube = Manifold.cube([10, 10, 10])
    open_box = to_trimesh(cube)
    open_box.update_faces(np.arange(len(open_box.faces)) != 0)  # drop one triangle
    report = measure(open_box, cube)
    assert not report.watertight
    with pytest.raises(PrintabilityError) as caught:
        require_printable("open", report, print_bbox_mm=report.bbox_mm)
    assert caught.value.field == "watertight"
    inside_out = to_trimesh(cube)
    inside_out.invert()
    report = measure(inside_out, Manifold())
    assert report.watertight and report.volume_mm3 == 0.0
    with pytest.raises(PrintabilityError) as caught:
        require_printable("empty", report, print_bbox_mm=report.bbox_mm)
    assert caught.value.field == "volume"
