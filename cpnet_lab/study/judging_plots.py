"""Pictures of the judging widget: each reach as PNG frames of its wrist path and speed profile.

A reach is read with the §2.3 chain (:func:`cpnet_lab.recordings.preprocessing.process_recording`),
its filtered wrist positions inside the detected reach kept with their times
(:func:`reach_motion`).  :func:`render_frames` draws it frame by frame in real time: the wrist
path in 3-D (the whole path faint, the part travelled so far solid, the wrist a dot) above the
wrist speed against time with a cursor.  All reaches of a study share one set of axes limits
(:func:`shared_limits`), so two reaches side by side are drawn on the same scale.  Figures are
drawn with the Agg canvas, never through pyplot: the still parts once, the moving
ones blitted over them frame by frame.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cpnet_lab.errors import InputError
from cpnet_lab.recordings.preprocessing import process_recording

__all__ = ["FPS", "ReachMotion", "Limits", "reach_motion", "shared_limits", "frame_count", "render_frames", "cpnet_png"]

#: Frames per second of the replay.
FPS = 10
_COLOUR = "#3b6fb6"


@dataclass(frozen=True)
class ReachMotion:
    """One reach as the judge sees it.

    Attributes
    ----------
    name : str
    t : numpy.ndarray, shape (m,)
        Seconds from the detected start of the reach.
    points : numpy.ndarray, shape (m, 3)
        Filtered wrist positions relative to the rest position D0, metres (paper's Kinect frame:
        X left, Y up, Z depth).
    speed : numpy.ndarray, shape (m,)
        Wrist speed, m/s (central differences).
    """

    name: str
    t: np.ndarray
    points: np.ndarray
    speed: np.ndarray

    @property
    def duration(self) -> float:
        """Seconds."""
        return float(self.t[-1])


@dataclass(frozen=True)
class Limits:
    """Axes limits shared by the reaches of a study: (low, high) per axis, metres; speed m/s; seconds."""

    x: tuple
    y: tuple
    z: tuple
    speed: float
    duration: float


def reach_motion(path, name: str | None = None, **options) -> ReachMotion:
    """The detected reach of one recording, with times and speed.

    Parameters
    ----------
    path : str or pathlib.Path
        A recording :func:`cpnet_lab.load_trajectory` reads.
    name : str, optional
        Default the file's stem.
    **options
        Passed to :func:`~cpnet_lab.recordings.preprocessing.process_recording`.

    Examples
    --------
    >>> from cpnet_lab import paths
    >>> motion = reach_motion(paths.raw_dir() / "learn10_T1.json")
    >>> motion.name, motion.points.shape[1], round(motion.duration, 1)
    ('learn10_T1', 3, 3.3)
    """
    reach = process_recording(path, **options)
    t = reach.reach_times - reach.reach_times[0]
    points = np.asarray(reach.reach_filtered, dtype=float)
    speed = np.linalg.norm(np.gradient(points, t, axis=0), axis=1)
    return ReachMotion(name or Path(path).stem, t, points, speed)


def shared_limits(motions) -> Limits:
    """Limits holding every reach, with 5 % margins; the three spatial axes get one common span."""
    motions = list(motions)
    if not motions or not all(isinstance(m, ReachMotion) for m in motions):
        raise InputError("shared_limits needs at least one ReachMotion")
    points = np.concatenate([m.points for m in motions])
    low, high = points.min(axis=0), points.max(axis=0)
    half = 0.55 * float((high - low).max()) or 0.05
    centre = (low + high) / 2
    x, y, z = ((float(c - half), float(c + half)) for c in centre)
    return Limits(x, y, z, 1.1 * max(float(m.speed.max()) for m in motions), max(m.duration for m in motions))


def frame_count(motion: ReachMotion, fps: int = FPS) -> int:
    """Frames of a reach at ``fps``: one per 1/fps s from its start to its end inclusive.

    Examples
    --------
    >>> m = ReachMotion("r", np.array([0.0, 1.0]), np.zeros((2, 3)), np.zeros(2))
    >>> frame_count(m, fps=10)
    11
    """
    return int(math.floor(motion.duration * fps + 1e-9)) + 1


def render_frames(motion: ReachMotion, limits: Limits, fps: int = FPS, size=(3.6, 4.2), dpi: int = 90) -> list:
    """The reach as PNG frames, one per 1/fps s.

    Parameters
    ----------
    motion : ReachMotion
    limits : Limits
        E.g. :func:`shared_limits` of the study.
    fps : int, optional
    size : (float, float), optional
        Inches; ``dpi`` pixels per inch.

    Returns
    -------
    list of bytes
        :func:`frame_count` PNG images.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    if isinstance(fps, bool) or not isinstance(fps, int) or fps < 1:
        raise InputError(f"fps must be a positive integer, got {fps!r}")
    fig = Figure(figsize=size, dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((-0.06, 0.3, 1.04, 0.74), projection="3d")
    # depth, left, up: the drawing of Fig. 4 (cpnet_lab.recordings.preprocessing.plot_trajectories)
    px, py, pz = motion.points[:, 2], motion.points[:, 0], motion.points[:, 1]
    ax.plot(px, py, pz, color=_COLOUR, lw=1, alpha=0.25)
    ax.scatter([0], [0], [0], color="k", s=12)
    travelled, = ax.plot(px[:1], py[:1], pz[:1], color=_COLOUR, lw=2.2)
    wrist, = ax.plot(px[:1], py[:1], pz[:1], "o", color="#d9480f", ms=7)
    ax.set_xlim(*limits.z)
    ax.set_ylim(*limits.x)
    ax.set_zlim(*limits.y)
    ax.set_xlabel("Z depth (m)", fontsize=7, labelpad=-8)
    ax.set_ylabel("X left (m)", fontsize=7, labelpad=-8)
    ax.set_zlabel("Y up (m)", fontsize=7, labelpad=-8)
    ax.tick_params(labelsize=6, pad=-3)
    ax.view_init(elev=18, azim=-60)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(3))
    speed_ax = fig.add_axes((0.17, 0.09, 0.78, 0.2))
    speed_ax.plot(motion.t, motion.speed, color=_COLOUR, lw=1.2)
    cursor = speed_ax.axvline(0.0, color="#d9480f", lw=1.2)
    speed_ax.set_xlim(0, limits.duration)
    speed_ax.set_ylim(0, limits.speed)
    speed_ax.set_xlabel("time (s)", fontsize=7, labelpad=1)
    speed_ax.set_ylabel("speed (m/s)", fontsize=7)
    speed_ax.tick_params(labelsize=6)
    for artist in (travelled, wrist, cursor):
        artist.set_animated(True)
    fig.canvas.draw()                                   # the still parts, once
    background = fig.canvas.copy_from_bbox(fig.bbox)
    frames = []
    for k in range(frame_count(motion, fps)):
        now = min(k / fps, motion.duration)
        i = int(np.searchsorted(motion.t, now, side="right"))
        travelled.set_data_3d(px[:i], py[:i], pz[:i])
        wrist.set_data_3d(px[i - 1:i], py[i - 1:i], pz[i - 1:i])
        cursor.set_xdata([now, now])
        fig.canvas.restore_region(background)
        ax.draw_artist(travelled)
        ax.draw_artist(wrist)
        speed_ax.draw_artist(cursor)
        frames.append(_png(fig.canvas.buffer_rgba()))
    return frames


def _png(rgba) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.asarray(rgba)[..., :3]).save(buffer, format="png", compress_level=1)
    return buffer.getvalue()


def cpnet_png(net, title: str = "", dpi: int = 90) -> bytes:
    """The CP-net drawn as Fig. 6 (:func:`cpnet_lab.cpnet.draw.draw`), as PNG bytes, without pyplot."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from cpnet_lab.cpnet.draw import draw, natural_size

    width, height = natural_size(net)
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 0.92 if title else 1))
    draw(net, ax=ax)
    if title:
        fig.suptitle(title, fontsize=10)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()
