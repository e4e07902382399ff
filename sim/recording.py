"""Episode recordings: the base pose and joint angles of a robot, frame by frame.

A :class:`RecordingRobot` wraps any :class:`~hormodular.controller.RobotInterface` (every
engine, or hardware) and samples it at a fixed rate while a controller drives it; the
result is a :class:`Recording`, written as one compact JSON document (``sim run
--record FILE``) that the 3-D viewer replays. Format, version 1 (docs/viewer.md)::

    {"format": "hormodular-recording", "version": 1,
     "robot": "MultiDof-7-tripod", "engine": "bullet", "fps": 25.0,
     "joint_count": 7, "root_module": 3,
     "t": [0.0, 0.04, ...],                        # s, one per frame, increasing
     "base": [[x, y, z, qx, qy, qz, qw], ...],     # m and unit quaternion, or null
     "joints_deg": [[a0, ..., a6], ...],           # measured, degrees
     "com": [[t, x, y, z], ...]}                   # centre of mass path (s, m), may be []

``base`` is the world pose of the root body's frame (the lower half of module
``root_module``, framed at its hinge point and world-aligned at zero joint angles, as in
the URDF); ``null`` when the interface does not measure it (hardware): the viewer then
keeps the base at its rest pose.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hormodular.controller import RobotInterface
from hormodular.sim.errors import SimError

FORMAT = "hormodular-recording"
VERSION = 1
#: Default frames per second of a recording.
DEFAULT_FPS = 25.0  # a whole number of the controllers' 20 ms steps per frame
_MAX_BYTES = 64 * 1024 * 1024


@dataclass(frozen=True)
class Recording:
    """One recorded episode.

    Attributes:
        robot: robot name.
        engine: what produced it (``"bullet"``, ``"planar"``...).
        fps: sampling rate (frames per simulated second).
        root_module: module whose lower half is the base body.
        t: (n,) float frame times, s, increasing.
        base: (n, 7) float ``[x, y, z, qx, qy, qz, qw]`` per frame, or None.
        joints_deg: (n, joints) float measured joint angles, degrees.
        com: (k, 4) float ``[t, x, y, z]`` centre of mass path (k may be 0).
    """

    robot: str
    engine: str
    fps: float
    root_module: int
    t: np.ndarray
    base: np.ndarray | None
    joints_deg: np.ndarray
    com: np.ndarray

    @property
    def joint_count(self) -> int:
        """Joints (= modules) per frame."""
        return int(self.joints_deg.shape[1])

    def to_json(self) -> dict[str, Any]:
        """The version-1 document (rounded to 0.01 mm, 1e-5 and 0.001°: compact)."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "robot": self.robot,
            "engine": self.engine,
            "fps": self.fps,
            "joint_count": self.joint_count,
            "root_module": self.root_module,
            "t": _rounded(self.t, 5),
            "base": None if self.base is None else _rounded(self.base, 5),
            "joints_deg": _rounded(self.joints_deg, 3),
            "com": _rounded(self.com, 5),
        }


def _rounded(values: np.ndarray, digits: int) -> list:
    return np.round(np.asarray(values, float), digits).tolist()


class RecordingRobot(RobotInterface):
    """Delegates to ``inner`` and samples it every ``1 / fps`` seconds of its clock.

    Samples the measured joint angles and, when ``inner`` has ``base_pose()`` returning a
    pose, the base pose. Call :meth:`begin` after the inner robot was reset (it records
    frame 0) and :meth:`finish` at the end (it records the last moment too).
    """

    def __init__(self, inner: RobotInterface, *, fps: float = DEFAULT_FPS, root_module: int = 0):
        if not (math.isfinite(fps) and 0 < fps <= 1000):
            raise SimError(f"recording rate must be in (0, 1000] fps, got {fps}", field="fps")
        self.inner = inner
        self.joint_count = inner.joint_count
        self.fps = float(fps)
        self.root_module = int(root_module)
        self._rows: list[tuple[float, list[float], list[float] | None]] = []
        self._due = 0.0

    # -- RobotInterface: delegation ------------------------------------------------------
    def start(self) -> None:
        """Start the inner robot and record frame 0."""
        self.inner.start()
        self.begin()

    def stop(self) -> None:
        """Stop the inner robot."""
        self.inner.stop()

    def reset(self) -> None:
        """Reset the inner robot and start a new recording."""
        self.inner.reset()
        self.begin()

    def set_joint_angles(self, angles_deg: Sequence[float]) -> None:
        """Pass the targets on."""
        self.inner.set_joint_angles(angles_deg)

    def joint_angles(self) -> list[float]:
        """The inner robot's measured angles."""
        return self.inner.joint_angles()

    def advance(self, seconds: float) -> None:
        """Advance the inner robot; sample it when a frame is due."""
        self.inner.advance(seconds)
        if self.inner.time() + 1e-9 >= self._due:
            self._sample()

    def time(self) -> float:
        """The inner robot's clock."""
        return self.inner.time()

    def travelled_distance(self) -> float | None:
        """The inner robot's distance."""
        return self.inner.travelled_distance()

    def module_orientations(self) -> list[tuple[float, float, float]] | None:
        """The inner robot's IMU."""
        return self.inner.module_orientations()

    def base_pose(self) -> tuple[list[float], list[float]] | None:
        """The inner robot's base pose."""
        return self.inner.base_pose()

    # -- recording -------------------------------------------------------------------------
    def begin(self) -> None:
        """Forget earlier frames and record the current moment as frame 0."""
        self._rows.clear()
        self._sample()

    def finish(self, *, robot: str, engine: str, com: np.ndarray | None = None) -> Recording:
        """The recording so far, with the current moment as its last frame.

        Args:
            robot: robot name stored in the file.
            engine: engine name stored in the file.
            com: (k, 4) float centre of mass path ``[t, x, y, z]``, if known.
        """
        if not self._rows or self.inner.time() > self._rows[-1][0] + 1e-9:
            self._sample()
        rows = self._rows
        for k, (_, angles, pose) in enumerate(rows):  # a failed episode: keep what is finite
            if not (np.all(np.isfinite(angles)) and (pose is None or np.all(np.isfinite(pose)))):
                rows = rows[:k] or rows[:1]
                break
        self._rows = rows
        times = np.array([row[0] for row in self._rows], float)
        joints = np.array([row[1] for row in self._rows], float).reshape(len(times), -1)
        poses = [row[2] for row in self._rows]
        base = None if any(p is None for p in poses) else np.array(poses, float)
        path = np.zeros((0, 4)) if com is None else np.asarray(com, float).reshape(-1, 4)
        return Recording(
            robot, engine, self.fps, self.root_module, times, base, joints, _finite_rows(path)
        )

    def _sample(self) -> None:
        pose = self.inner.base_pose()
        flat = None if pose is None else [float(v) for v in (*pose[0], *pose[1])]
        now = float(self.inner.time())
        self._rows.append((now, self.inner.joint_angles(), flat))
        # Frames on the grid k / fps of the robot's clock (no drift over long episodes).
        self._due = (math.floor(now * self.fps + 1e-6) + 1) / self.fps


def _finite_rows(values: np.ndarray) -> np.ndarray:
    return values[np.all(np.isfinite(values), axis=1)] if len(values) else values


# ------------------------------------------------------------------ file format
def write_recording(path: Path, recording: Recording) -> Path:
    """Write ``recording`` as its version-1 JSON document (atomically)."""
    from hormodular.fileio import write_text_atomic

    text = json.dumps(recording.to_json(), separators=(",", ":"), allow_nan=False)
    return write_text_atomic(path, text + "\n")


def load_recording(path: Path) -> Recording:
    """Read and check a recording file.

    Raises:
        SimError: unreadable file, not JSON, wrong format/version, a missing or malformed
            field (named), arrays of inconsistent lengths, non-finite numbers or times
            that do not increase.
    """
    path = Path(path)
    source = str(path)
    try:
        if path.stat().st_size > _MAX_BYTES:
            raise SimError(f"larger than {_MAX_BYTES} bytes", source=source)
        document = json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise SimError(f"cannot read: {error.strerror or error}", source=source) from None
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise SimError(f"not a JSON recording: {error}", source=source) from None
    return recording_from_json(document, source=source)


def recording_from_json(document: object, *, source: str = "recording") -> Recording:
    """A :class:`Recording` from its parsed version-1 document; see :func:`load_recording`."""

    def fail(field: str, problem: str) -> SimError:
        return SimError(problem, source=source, field=field)

    if not isinstance(document, dict):
        raise fail("", "a recording is a JSON object")
    if document.get("format") != FORMAT:
        raise fail("format", f"expected {FORMAT!r}, got {document.get('format')!r}")
    if document.get("version") != VERSION:
        raise fail("version", f"version {document.get('version')!r} is not supported ({VERSION})")
    for key in ("robot", "engine"):
        if not isinstance(document.get(key), str) or not document[key]:
            raise fail(key, "must be a non-empty string")
    fps = document.get("fps")
    if not isinstance(fps, int | float) or isinstance(fps, bool) or not 0 < fps <= 1000:
        raise fail("fps", f"must be a number in (0, 1000], got {fps!r}")
    joint_count = document.get("joint_count")
    root = document.get("root_module")
    for key, value in (("joint_count", joint_count), ("root_module", root)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            raise fail(key, f"must be a non-negative integer, got {value!r}")
    assert isinstance(joint_count, int) and isinstance(root, int)  # checked just above
    if joint_count < 1 or root >= joint_count:
        raise fail("root_module", f"needs 0 <= root_module < joint_count ({joint_count})")
    times = _array(document, "t", (None,), fail)
    if len(times) < 1:
        raise fail("t", "a recording has at least one frame")
    if np.any(np.diff(times) <= 0):
        raise fail("t", "frame times must increase")
    joints = _array(document, "joints_deg", (len(times), joint_count), fail)
    base = None
    if document.get("base") is not None:
        base = _array(document, "base", (len(times), 7), fail)
        norms = np.linalg.norm(base[:, 3:], axis=1)
        if np.any(np.abs(norms - 1.0) > 1e-3):
            raise fail("base", "orientations must be unit quaternions [qx, qy, qz, qw]")
    com = _array(document, "com", (None, 4), fail) if document.get("com") else np.zeros((0, 4))
    return Recording(
        document["robot"], document["engine"], float(fps), root, times, base, joints, com
    )


def _array(document: dict, key: str, shape: tuple[int | None, ...], fail) -> np.ndarray:
    if key not in document:
        raise fail(key, "missing")
    try:
        values = np.asarray(document[key], dtype=float)
    except (TypeError, ValueError):
        raise fail(key, "must be an array of numbers") from None
    if len(shape) == 2 and values.size == 0 and shape[1] is not None:
        values = values.reshape(0, shape[1])
    expected = "x".join("n" if s is None else str(s) for s in shape)
    if values.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(values.shape, shape, strict=True)
    ):
        raise fail(key, f"must have shape {expected}, got {'x'.join(map(str, values.shape))}")
    if not np.all(np.isfinite(values)):
        raise fail(key, "contains a non-finite number")
    return values
