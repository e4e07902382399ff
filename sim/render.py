"""Headless pictures of a gait: GIF/PNG filmstrip and a trajectory plot.

The 3-D engine draws with PyBullet's software renderer (TinyRenderer, no display
needed); the planar engine draws its side view with Pillow. Frames are grabbed while
the episode runs, through a thin ``RobotInterface`` wrapper, so the controller code
is the same as in ``sim run``.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hormodular.controller import RobotInterface
from hormodular.sim.episode import Episode, simulated_robot
from hormodular.sim.errors import SimError
from hormodular.sim.settings import SimSettings

if TYPE_CHECKING:
    from hormodular.controller import Oscillator
    from hormodular.controller.network import ProtocolName
    from hormodular.controller.role_table import GaitTables, RoleGaitTable
    from hormodular.robots import Robot
    from hormodular.sim.episode import ControllerName, EngineName, SimEngine
    from hormodular.sim.geometry import ServoChoice

#: Frames of a PNG filmstrip.
FILMSTRIP_FRAMES = 6


class _Recording(RobotInterface):
    """Delegates to a simulated robot and grabs a frame every ``1/fps`` simulated seconds."""

    def __init__(self, sim: SimEngine, fps: float, size: tuple[int, int]):
        self.sim = sim
        self.joint_count = sim.joint_count
        self.period = 1.0 / fps
        self.size = size
        self.frames: list[np.ndarray] = []

    def start(self) -> None:
        self.sim.start()

    def stop(self) -> None:
        self.sim.stop()

    def reset(self) -> None:
        self.sim.reset()
        self.frames.clear()

    def set_joint_angles(self, angles_deg: Sequence[float]) -> None:
        self.sim.set_joint_angles(angles_deg)

    def joint_angles(self) -> list[float]:
        return self.sim.joint_angles()

    def advance(self, seconds: float) -> None:
        self.sim.advance(seconds)
        if self.sim.time() + 1e-9 >= len(self.frames) * self.period:
            self.frames.append(self.sim.render_frame(*self.size))

    def time(self) -> float:
        return self.sim.time()

    def travelled_distance(self) -> float | None:
        return self.sim.travelled_distance()

    def module_orientations(self) -> list[tuple[float, float, float]] | None:
        return self.sim.module_orientations()


def render_episode(
    robot: Robot,
    gait_table: GaitTables | None,
    frequency_hz: float,
    out: Path,
    *,
    time_s: float = 8.0,
    engine: EngineName = "bullet",
    servo: ServoChoice = "futaba3003s",
    controller: ControllerName = "open-loop",
    settings: SimSettings | None = None,
    fps: float = 6.0,
    size: tuple[int, int] = (320, 240),
    oscillators: Sequence[Oscillator] | None = None,
    protocol: ProtocolName = "general",
    role_tables: Mapping[str, RoleGaitTable] | None = None,
) -> Episode:
    """Run one episode and write it as an animated ``.gif`` or a ``.png`` filmstrip.

    ``oscillators`` (one per module) replace the gait table for an open-loop run.
    ``protocol`` and ``role_tables`` are the hormone controller's, as in
    :func:`hormodular.sim.hormone_episode.hormone_tables` (``gait_table`` may be None
    with the general protocol: the role tables only).
    """
    from hormodular.controller import ModularRobot, oscillators_for, run_open_loop
    from hormodular.sim.hormone_episode import hormone_tables

    out = Path(out)
    if out.suffix.lower() not in (".gif", ".png"):
        raise SimError("output must end in .gif or .png", source=str(out))
    if not (fps > 0 and size[0] >= 16 and size[1] >= 16):
        raise SimError("need fps > 0 and a frame of at least 16x16 pixels", field="--fps")
    if controller == "hormone":
        tables, frequencies = hormone_tables(
            robot, gait_table, frequency_hz, protocol=protocol, role_tables=role_tables
        )
    sim = simulated_robot(robot, engine=engine, servo=servo, settings=settings, with_visuals=True)
    recording = _Recording(sim, fps, size)
    start = time.perf_counter()
    recording.reset()
    recording.frames.append(sim.render_frame(*size))
    ids = None
    configuration_id = None
    if controller == "hormone":
        controller_robot = ModularRobot(
            robot,
            recording,
            tables,
            frequencies,
            protocol=protocol,
        )
        run = controller_robot.run(time_s)
        ids, configuration_id = dict(run.ids), run.configuration_id
    else:
        if oscillators:
            drive: Sequence[Oscillator] = oscillators
        elif gait_table is not None:
            drive = oscillators_for(robot, gait_table, frequency_hz)
        else:
            raise SimError("an open-loop episode needs a gait table", field="gait_table")
        run_open_loop(recording, list(drive), time_s)
    distance = float(sim.travelled_distance())
    wall = time.perf_counter() - start
    _write_frames(recording.frames, out, fps)
    episode = Episode(
        distance_m=distance,
        speed_cm_s=100 * distance / max(sim.time(), 1e-9),
        sim_time_s=sim.time(),
        wall_s=wall,
        trajectory=sim.trajectory(),
        ids=ids,
        failed=bool(sim.failed),
        configuration_id=configuration_id,
    )
    sim.close()
    return episode


def _write_frames(frames: list[np.ndarray], out: Path, fps: float) -> None:
    from PIL import Image

    from hormodular.fileio import atomic_output_path

    tmp, final = atomic_output_path(out)
    try:
        images = [Image.fromarray(frame) for frame in frames]
        if out.suffix.lower() == ".gif":
            # An adaptive palette of few colours keeps the docs GIF small.
            paletted = [img.quantize(colors=24, method=Image.Quantize.MEDIANCUT) for img in images]
            paletted[0].save(
                tmp,
                format="GIF",
                save_all=True,
                append_images=paletted[1:],
                duration=round(1000 / fps),
                loop=0,
                optimize=True,
            )
        else:
            picks = np.linspace(0, len(images) - 1, min(FILMSTRIP_FRAMES, len(images)))
            chosen = [images[round(k)] for k in picks]
            width, height = chosen[0].size
            strip = Image.new("RGB", (width * len(chosen), height), "white")
            for k, img in enumerate(chosen):
                strip.paste(img, (k * width, 0))
            strip.save(tmp, format="PNG", optimize=True)
        _publish(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _publish(tmp: Path, final: Path) -> None:
    """Give the temporary file the usual permissions (mkstemp makes it 0600) and rename."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    tmp.replace(final)


def plot_trajectory(trajectory: np.ndarray, out: Path, *, title: str = "") -> Path:
    """Draw the centre of mass path (top view, and distance over time) into a PNG.

    Args:
        trajectory: (n, 4) float ``[t, x, y, z]``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hormodular.fileio import atomic_output_path

    data = np.asarray(trajectory, float)
    x, y = data[:, 1] - data[0, 1], data[:, 2] - data[0, 2]
    fig, (top, dist) = plt.subplots(1, 2, figsize=(8, 3.4), dpi=80)
    top.plot(x * 100, y * 100, color="tab:orange")
    top.plot([0], [0], "ko", markersize=4)
    top.set_xlabel("x (cm)")
    top.set_ylabel("y (cm)")
    top.set_aspect("equal", adjustable="datalim")
    top.set_title("centre of mass, top view")
    dist.plot(data[:, 0], np.hypot(x, y) * 100, color="tab:blue")
    dist.set_xlabel("t (s)")
    dist.set_ylabel("XY distance from start (cm)")
    dist.set_title(title or "travelled distance")
    fig.tight_layout()
    tmp, final = atomic_output_path(out)
    try:
        fig.savefig(tmp, format="png")
        _publish(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    finally:
        plt.close(fig)
    return final
