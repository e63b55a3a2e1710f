"""Algorithm 1 and the reach inside a recording: tracked frames, start/end, gaps, D0 (eq. 3–5).

:func:`drop_untracked` (Alg. 1: skip and count untracked frames),
:func:`segment_reach` (start and end from the smoothed wrist speed),
:func:`check_gaps`, :func:`rest_pose` (D0) and :func:`relative_to_rest`
(eq. 3–5) take a reader's table (:mod:`cpnet_lab.recordings.readers`);
the one-call chain is :mod:`cpnet_lab.recordings.preprocessing`.

Examples
--------
>>> import numpy as np, pandas as pd
>>> t = np.arange(90) / 30
>>> s = np.clip((t - 1.0) / 1.0, 0, 1)
>>> x = np.column_stack([np.zeros(90), 0.3 * (10 * s**3 - 15 * s**4 + 6 * s**5), 2.5 + np.zeros(90)])
>>> frames = pd.DataFrame({"t": t, "x": x[:, 0], "y": x[:, 1], "z": x[:, 2], "tracked": True})
>>> segment = segment_reach(frames)
>>> round(segment.start_time, 2), round(segment.end_time, 2)
(1.0, 2.0)
>>> rest_pose(frames, segment).tolist()
[0.0, 0.0, 2.5]
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass

import numpy as np
import pandas as pd

from cpnet_lab._checks import as_count, as_finite, as_float_array
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError, RecordingError
from cpnet_lab.recordings.filtering import mean_filter
from cpnet_lab.recordings.tidy import COLUMNS

__all__ = ["REACH_RULES", "drop_untracked", "wrist_speed", "ReachSegment", "segment_reach", "check_gaps", "rest_pose",
           "relative_to_rest", "ERRATA"]

#: ``reach=`` rules of :func:`segment_reach`.
REACH_RULES = ("auto", "span", "first")

#: Below this peak wrist speed (m/s) a recording holds no reach a person makes (they peak near 0.5–2 m/s).
_SLOW_PEAK_M_S = 0.1


def _source(frames) -> str:
    return frames.attrs.get("source", "<recording>") if isinstance(frames, pd.DataFrame) else "<recording>"


def _columns(frames, needed, source) -> None:
    if not isinstance(frames, pd.DataFrame):
        raise InputError(f"expected a reader's pandas.DataFrame (columns {list(COLUMNS)}), got "
                         f"{type(frames).__name__}")
    missing = [c for c in needed if c not in frames.columns]
    if missing:
        raise InputError(f"{source}: recording lacks column(s) {missing}")


def xyz(frames: pd.DataFrame) -> np.ndarray:
    """The ``x, y, z`` columns of a recording as one float array, shape (n, 3) (column by column:
    a DataFrame column selection would build a new frame on every call of the chain)."""
    return np.column_stack([frames[column].to_numpy(float) for column in ("x", "y", "z")])


def drop_untracked(recording: pd.DataFrame) -> pd.DataFrame:
    """Algorithm 1: keep the tracked frames; count the skipped ones.

    Parameters
    ----------
    recording : pandas.DataFrame
        A reader's output.

    Returns
    -------
    pandas.DataFrame
        A copy with only tracked rows, index reset; ``attrs["skipped_frames"]``
        is the number of frames dropped.

    Raises
    ------
    RecordingError
        If no frame is tracked.
    """
    source = _source(recording)
    _columns(recording, COLUMNS, source)
    mask = recording["tracked"].to_numpy(bool)
    if not mask.any():
        raise RecordingError(f"{source}: no tracked frames ({len(recording)} frames, none with the wrist tracked)")
    kept = (recording if mask.all() else recording.loc[mask]).reset_index(drop=True).copy()
    kept.attrs = dict(recording.attrs)
    kept.attrs["skipped_frames"] = int((~mask).sum())
    return kept


def wrist_speed(times, positions, smoothing_radius: int = 7) -> np.ndarray:
    """Wrist speed (m/s) of each frame: central differences of eq. (6)-mean-smoothed positions.

    Parameters
    ----------
    times : array_like, shape (n,)
        Seconds, strictly increasing.
    positions : array_like, shape (n, 3)
        Metres.
    smoothing_radius : int, optional
        Radius (frames) of the eq. (6) neighbourhood mean applied before differencing.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Speed of each frame, m/s.
    """
    t = as_float_array(times, "times", shape=(None,))
    radius = as_count(smoothing_radius, "smoothing_radius (frames)")
    if t.shape[0] < 2:
        as_float_array(positions, "positions", shape=(None, 3))
        return np.zeros(t.shape[0])
    p = mean_filter(as_float_array(positions, "positions", shape=(t.shape[0], 3)), radius)
    velocity = np.gradient(p, t, axis=0)
    return np.linalg.norm(velocity, axis=1)


@dataclass(frozen=True)
class ReachSegment:
    """Where the reach is in a sequence of tracked frames.

    Attributes
    ----------
    start, end : int
        Row indices (inclusive) of the first and last moving frame.
    start_time, end_time : float
        Their times, seconds.
    threshold : float
        Speed threshold used, m/s.
    peak_speed : float
        Largest smoothed wrist speed, m/s (of the whole recording).
    rule : str
        ``"span"`` (first start to last end) or ``"first"`` (the first movement from rest).
    movements : int
        Runs above the threshold found in the recording (movements separated by a dip).
    """

    start: int
    end: int
    start_time: float
    end_time: float
    threshold: float
    peak_speed: float
    rule: str = "span"
    movements: int = 1

    def describe(self) -> str:
        """One line saying which span was taken, e.g. for a report.

        Returns
        -------
        str

        Examples
        --------
        >>> ReachSegment(34, 145, 0.34, 1.45, 0.05, 1.43, "first", 3).describe()
        'first movement of 3: 0.340–1.450 s (frames 34–145), threshold 0.050 m/s, peak 1.43 m/s'
        """
        which = (f"first movement of {self.movements}" if self.rule == "first"
                 else f"span of {self.movements} movement{'s' if self.movements != 1 else ''}")
        return (f"{which}: {self.start_time:.3f}–{self.end_time:.3f} s (frames {self.start}–{self.end}), "
                f"threshold {self.threshold:.3f} m/s, peak {self.peak_speed:.3g} m/s")


def _runs(mask: np.ndarray, min_length: int):
    """(first, last) index pairs of runs of True at least ``min_length`` long."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(a, b) for a, b in zip(starts, stops) if b - a + 1 >= min_length]


def _slow_hint(peak: float, units) -> str:
    if peak >= _SLOW_PEAK_M_S:
        return ""
    unit = f" (the file was read with units={units!r})" if units else ""
    return (f"; a reach peaks near 0.5–2 m/s, so a peak of {peak:.3g} m/s means the wrist hardly moves or "
            f"the coordinates are in another unit{unit}")


def segment_reach(frames: pd.DataFrame, speed_threshold: float = 0.05, speed_fraction: float = 0.05,
                  min_moving_frames: int = 5, smoothing_radius: int = 7, reach: str = "auto") -> ReachSegment:
    """Find the reach's start and end from wrist speed (protocol: rest → reach → rest).

    Runs of at least ``min_moving_frames`` frames above the threshold are movements.  With
    ``reach="span"`` the reach runs from the start of the first to the end of the last (a Kinect
    recording of the paper's protocol holds one reach, whose speed may dip at a via point); with
    ``reach="first"`` it is the first movement alone, which must start from rest and come back to
    rest inside the recording (a lab trial: reach, grasp, lift, return).  ``"auto"`` takes
    ``"first"`` for a motion-capture recording (``frames.attrs["sensor"] == "mocap"``) and
    ``"span"`` otherwise.

    Parameters
    ----------
    frames : pandas.DataFrame
        Tracked frames (:func:`drop_untracked`), absolute or D0-relative.
    speed_threshold : float, optional
        Absolute speed threshold, m/s, >= 0.
    speed_fraction : float, optional
        Threshold as a fraction of the peak speed, in [0, 1); the larger of the two is used.
    min_moving_frames : int, optional
        A run above the threshold must last this many frames (>= 1) to count.
    smoothing_radius : int, optional
        Mean-filter radius (frames) before differencing.
    reach : {"auto", "span", "first"}, optional
        Which movements make the reach (see above).

    Returns
    -------
    ReachSegment

    Raises
    ------
    InputError
        A threshold that is not a finite real number in range (strings and bools are refused), an
        unknown ``reach``.
    RecordingError
        If no sustained motion is found (with a hint about units when the wrist hardly moves); with
        ``reach="first"``, a wrist already moving in the first frame or still moving in the last.

    Examples
    --------
    A 30 cm minimum-jerk reach from t = 1 s to t = 2 s, at 30 frames/s:

    >>> import numpy as np, pandas as pd
    >>> t = np.arange(90) / 30
    >>> s = np.clip(t - 1.0, 0, 1)
    >>> frames = pd.DataFrame({"t": t, "x": 0.0, "y": 0.3 * (10 * s**3 - 15 * s**4 + 6 * s**5),
    ...                        "z": 2.5, "tracked": True})
    >>> segment = segment_reach(frames)
    >>> segment.start, segment.end, round(segment.peak_speed, 2)
    (30, 60, 0.47)
    >>> half = segment_reach(frames, speed_fraction=0.5)       # only the fast middle
    >>> half.start_time, half.end_time
    (1.2, 1.8)

    Out and back: the span covers both movements, ``"first"`` only the way out:

    >>> back = pd.concat([frames, frames.iloc[1:].assign(t=frames["t"].iloc[1:] + 3,
    ...                                                  y=frames["y"].iloc[::-1].to_numpy()[1:])])
    >>> [segment_reach(back, reach=rule).describe()[:30] for rule in ("span", "first")]
    ['span of 2 movements: 1.000–4.9', 'first movement of 2: 1.000–2.0']
    """
    source = _source(frames)
    speed_threshold = as_finite(speed_threshold, f"{source}: speed_threshold (m/s)", minimum=0)
    speed_fraction = as_finite(speed_fraction, f"{source}: speed_fraction", minimum=0, maximum=1,
                               open_maximum=True)
    min_moving_frames = as_count(min_moving_frames, f"{source}: min_moving_frames", minimum=1)
    smoothing_radius = as_count(smoothing_radius, f"{source}: smoothing_radius (frames)")
    if not isinstance(reach, str) or reach not in REACH_RULES:
        raise InputError(f"{source}: unknown reach rule reach={reach!r}; choose one of {REACH_RULES}")
    _columns(frames, ("t", "x", "y", "z"), source)
    t = frames["t"].to_numpy(float)
    p = xyz(frames)
    speed = wrist_speed(t, p, smoothing_radius)
    peak = float(speed.max()) if speed.size else 0.0
    threshold = max(speed_threshold, speed_fraction * peak)
    runs = _runs(speed > threshold, min_moving_frames)
    if not runs:
        raise RecordingError(f"{source}: no reach found — the smoothed wrist speed never stays above "
                             f"{threshold:.3f} m/s for {min_moving_frames} frames (peak {peak:.3f} m/s)"
                             + _slow_hint(peak, frames.attrs.get("units")))
    if reach == "auto":
        reach = "first" if frames.attrs.get("sensor") == "mocap" else "span"
    if reach == "span":
        start, end = int(runs[0][0]), int(runs[-1][1])
        return ReachSegment(start, end, float(t[start]), float(t[end]), threshold, peak, reach, len(runs))
    start, end = int(runs[0][0]), int(runs[0][1])
    if start == 0:
        raise RecordingError(f"{source}: the wrist is already moving in the first frame (smoothed speed "
                             f"{speed[0]:.3f} m/s > {threshold:.3f} m/s); a reach must start from rest — "
                             "record a rest before the movement")
    if end == len(t) - 1:
        raise RecordingError(f"{source}: the wrist never comes to rest: the first movement starts at "
                             f"t = {t[start]:.3f} s and is still above {threshold:.3f} m/s in the last frame "
                             f"(t = {t[end]:.3f} s); the recording is cut before the reach ends")
    return ReachSegment(start, end, float(t[start]), float(t[end]), threshold, peak, reach, len(runs))


def check_gaps(frames: pd.DataFrame, segment: ReachSegment, max_gap_s: float | None = 0.3) -> float:
    """Refuse to interpolate over a long tracking gap inside the reach.

    Parameters
    ----------
    frames : pandas.DataFrame
        Tracked frames (:func:`drop_untracked`), column ``t`` in seconds.
    segment : ReachSegment
        The reach found by :func:`segment_reach` in ``frames``.
    max_gap_s : float or None, optional
        Longest allowed time between consecutive tracked frames inside the
        reach, seconds (> 0, default 0.3 s); ``None`` disables the check.

    Returns
    -------
    float
        The longest gap between consecutive tracked frames inside the segment, seconds.

    Raises
    ------
    RecordingError
        If that gap exceeds ``max_gap_s``.
    """
    source = _source(frames)
    if max_gap_s is not None:
        max_gap_s = as_finite(max_gap_s, f"{source}: max_gap_s (s)", minimum=0, open_minimum=True)
    t = frames["t"].to_numpy(float)[segment.start:segment.end + 1]
    longest = float(np.max(np.diff(t))) if t.size > 1 else 0.0
    if max_gap_s is not None and longest > max_gap_s:
        k = int(np.argmax(np.diff(t)))
        raise RecordingError(f"{source}: the wrist is untracked for {longest:.3f} s inside the reach "
                             f"(from t = {t[k]:.3f} s), longer than max_gap_s = {max_gap_s} s; "
                             "refusing to interpolate over it")
    return longest


def rest_pose(frames: pd.DataFrame, segment: ReachSegment, rest_window_s: float = 0.5,
              min_rest_frames: int = 3) -> np.ndarray:
    """D0: the wrist at rest with the arm hanging, before the reach (eq. 3–5).

    Parameters
    ----------
    frames : pandas.DataFrame
        Tracked frames in the camera frame.
    segment : ReachSegment
        The reach found by :func:`segment_reach`.
    rest_window_s : float, optional
        Length of the rest window ending at the reach's start, seconds (> 0).
    min_rest_frames : int, optional
        Fewest tracked frames the window must hold (>= 1).

    Returns
    -------
    numpy.ndarray, shape (3,)
        Component-wise median of the wrist positions in the window, metres.
    """
    source = _source(frames)
    rest_window_s = as_finite(rest_window_s, f"{source}: rest_window_s (s)", minimum=0, open_minimum=True)
    min_rest_frames = as_count(min_rest_frames, f"{source}: min_rest_frames", minimum=1)
    t = frames["t"].to_numpy(float)
    window = (t < segment.start_time) & (t >= segment.start_time - rest_window_s)
    if window.sum() < min_rest_frames:
        raise RecordingError(f"{source}: only {int(window.sum())} tracked frames of rest before the reach "
                             f"starts at t = {segment.start_time:.3f} s; cannot measure D0 — record a "
                             "rest before the motion or pass d0 explicitly")
    return np.median(xyz(frames)[window], axis=0)


def relative_to_rest(positions, d0) -> np.ndarray:
    """Eq. (3)–(5): d_k = D_k − D0, so that D0 becomes (0, 0, 0).

    Parameters
    ----------
    positions : array_like, shape (n, 3)
        Wrist positions D_k, metres.
    d0 : array_like, shape (3,)
        Rest position D0, metres.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        d_k, metres; a new array (``positions`` is not modified).

    Examples
    --------
    >>> relative_to_rest([[0.1, 0.2, 2.5], [0.1, 0.5, 2.2]], [0.1, 0.2, 2.5]).round(3).tolist()
    [[0.0, 0.0, 0.0], [0.0, 0.3, -0.3]]
    """
    d0 = as_float_array(d0, "d0 (rest position, m)", shape=(3,))
    if not np.all(np.isfinite(d0)):
        raise InputError(f"d0 must be a finite 3-vector in metres, got {d0!r}")
    return as_float_array(positions, "positions", shape=(None, 3)) - d0[None, :]


# --- errata ----------------------------------------------------------------------------------------


def _default(function, name: str):
    """The default of ``function``'s parameter ``name`` (errata quote the defaults, never retype them)."""
    return inspect.signature(function).parameters[name].default


_GAP = _default(check_gaps, "max_gap_s")
_REST = _default(rest_pose, "rest_window_s")
_SPEED = {name: _default(segment_reach, name)
          for name in ("speed_threshold", "speed_fraction", "min_moving_frames", "smoothing_radius", "reach")}

ERRATA = (
    Erratum(
        key="recording-alg1-untracked",
        where="Algorithm 1",
        kind="interpretation",
        paper="'retrieve the framework and checks whether skeletons are tracked … Else continue'.",
        ours="Frames without the chosen body, or with the wrist not tracked (Kinect v2 state "
             "NotTracked, and Inferred unless accept_inferred=True), are dropped and counted. The "
             f"remaining frames keep their own timestamps; a gap longer than max_gap_s ({_GAP} s) inside "
             "the reach is an error rather than something to interpolate over.",
        why="'continue' skips the frame; interpolating across a long gap would invent a path.",
    ),
    Erratum(
        key="recording-d0-rest-pose",
        where="§2.3, eq. (3)–(5)",
        kind="reconstruction",
        paper="'When the model arm falls naturally, the coordinate of right hand … is D0'; the "
              "trajectory is D0, d1 = D1 − D0, …, with D0 := (0, 0, 0).",
        ours="D0 = component-wise median of the tracked wrist positions during the rest before the "
             f"reach (the last rest_window_s = {_REST} s before the detected start), or a user-given d0. "
             "Row 0 of the 11-point trajectory is D0 itself, i.e. exactly (0, 0, 0).",
        why="The paper does not say how D0 was measured. The protocol starts every reach at rest "
            "with the arm hanging, so the rest frames are the measurement; the median resists the "
            "occasional tracking spike.",
    ),
    Erratum(
        key="recording-segmentation",
        where="§2.3, protocol: 'All movements started at zero velocity and ended at the target at "
              "zero velocity'",
        kind="reconstruction",
        paper="No rule for where a reach starts and ends in the stream.",
        ours=f"Wrist speed from central differences of the mean-filtered positions (smoothing radius "
             f"{_SPEED['smoothing_radius']} frames); threshold = max(speed_threshold "
             f"{_SPEED['speed_threshold']} m/s, speed_fraction {_SPEED['speed_fraction']} × peak speed). "
             f"Start = first frame of the first run of ≥ min_moving_frames ({_SPEED['min_moving_frames']}) "
             "frames above the "
             "threshold, end = last frame of the last such run (of the first run for a motion-capture "
             "trial, see recording-first-reach); the target (row 10) is the filtered wrist at the end "
             "frame.",
        why="A speed threshold realises the protocol's zero-velocity start and end; both thresholds "
            "are parameters. Kinect jitter makes raw frame-to-frame speed useless, hence smoothing.",
    ),
    Erratum(
        key="recording-first-reach",
        where="§2.3, protocol: one reach from rest to the target per recording",
        kind="interpretation",
        paper="Each recording is one reach that starts and ends at zero velocity.",
        ours=f"segment_reach(reach={_SPEED['reach']!r}): a Kinect recording keeps the span from the "
             "first to the last movement above the threshold (its speed may dip at a via point); a "
             "motion-capture trial (reach, grasp, lift, return) is cut at its FIRST movement from rest: "
             "the reach ends where the speed first falls back below the threshold (at a grasp, not "
             "necessarily a hold). A first movement that is already under way in the first frame or "
             "still under way in the last is an error. ReachSegment.describe() says which span was "
             "taken; reach='span'/'first' forces either rule.",
        why="The paper's protocol records one reach per file, but a lab trial holds several "
            "movements and the span would run from the first reach to the return to rest. A dip "
            "at a via point and a grasp cannot be told apart from speed alone, so the rule follows the "
            "kind of recording and stays a parameter.",
    ),
)
