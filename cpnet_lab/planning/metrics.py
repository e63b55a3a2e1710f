"""Smooth timed wrist paths and their human-likeness and efficiency metrics (§4).

§4 claims the planned trajectory "has high efficiency and comfort with human
like movement characteristics" but measures nothing.  This module turns an
11-point trajectory (start, P1..P9, target; m, relative to D0) into a smooth
continuous path timed like the subject's reaches, and measures it:

* :func:`smooth_path` — the points as knots at equal time steps (the recordings
  are resampled uniformly in time, :mod:`cpnet_lab.recordings.resampling`), joined by the
  minimum-jerk interpolant through via-points (a C⁴ quintic spline,
  ``scipy.interpolate.make_interp_spline``, Flash & Hogan 1985) with zero
  velocity and acceleration at start and end; a clamped cubic (minimum
  acceleration) is the alternative;
* :func:`minimum_jerk` — the straight point-to-point minimum-jerk reach, the
  classical model of a human reach (Flash & Hogan 1985);
* :func:`path_metrics` / :func:`metrics_table` — path length, duration,
  dimensionless jerk, peak-to-mean speed ratio (1.875 for a minimum-jerk
  reach), number of speed peaks, code margin, deviation from the minimum-jerk
  path and joint-space travel of the human arm
  (:data:`cpnet_lab.arm.HUMAN_ARM`, by IK).

Frames: recordings are in Kinect axes relative to D0 (§2.3: x to the camera's
left, y up, z along the camera's view).  :func:`to_arm_frame` places them in
the shoulder frame of :data:`~cpnet_lab.arm.HUMAN_ARM` (x forward, y
left, z up) for a subject facing the camera, with D0 the wrist of the arm at
its rest posture (:data:`HUMAN_ARM_REST`: hanging, elbow flexed 15°).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.signal import find_peaks

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import PlanningError
from cpnet_lab.arm import HUMAN_ARM, DHTable, forward_kinematics, solve_ik
from cpnet_lab.arm.minimum_jerk import minimum_jerk_progress, minimum_jerk_spline
# Kinect axes (x camera-left, y up, z camera view) → shoulder frame (x forward, y left, z up) of a
# subject facing the camera; defined once, with the camera frame, in cpnet_lab.recordings.readers.
from cpnet_lab.recordings.readers import ARM_FROM_KINECT
from cpnet_lab.recordings.encoding import N_POINTS, encoding_margins

__all__ = [
    "TIMINGS",
    "DEFAULT_DURATION",
    "DEFAULT_RATE",
    "MAX_SAMPLES",
    "HUMAN_ARM_REST",
    "PEAK_PROMINENCE",
    "rest_posture",
    "speed_peaks",
    "MINIMUM_JERK_PEAK_TO_MEAN",
    "MINIMUM_JERK_DIMENSIONLESS_JERK",
    "ARM_FROM_KINECT",
    "SmoothPath",
    "smooth_path",
    "minimum_jerk",
    "to_arm_frame",
    "path_metrics",
    "metrics_table",
    "METRIC_CRITERIA",
    "metric_ranks",
    "rank_sentence",
]

#: Interpolants accepted by :func:`smooth_path`.
TIMINGS = ("minimum_jerk", "cubic")
#: Reach duration when none is given, s (§2.3: "three or four seconds").
DEFAULT_DURATION = 3.5
#: Sampling rate of smooth paths, Hz (the 1 kHz control rate of the replay).
DEFAULT_RATE = 1000.0
#: Most samples a smooth path may have (duration × rate); 2,000,000 is 33 minutes at 1 kHz.
MAX_SAMPLES = 2_000_000
#: Rest posture of the human arm whose wrist is D0, rad: hanging, elbow flexed 15° (a relaxed arm is
#: never quite straight; at q3 = 0 the elbow sits on its limit and the wrist cannot move along the arm).
HUMAN_ARM_REST = np.radians([0.0, 0.0, 15.0, 0.0, 0.0, 0.0])
#: Speed maxima smaller than this fraction of the peak speed (in prominence) are not counted as peaks.
PEAK_PROMINENCE = 0.02
#: Peak speed over mean speed of a minimum-jerk reach: 1.875 (Flash & Hogan 1985).
MINIMUM_JERK_PEAK_TO_MEAN = 1.875
#: Dimensionless jerk sqrt(T^5 / (2 L^2) * integral |jerk|^2 dt) of a minimum-jerk reach: sqrt(360).
MINIMUM_JERK_DIMENSIONLESS_JERK = float(np.sqrt(360.0))
#: How :func:`metric_ranks` judges each :func:`path_metrics` column: ``"lower"`` (smaller is better),
#: a float (closer to that reference value is better) or None (no better direction: not ranked).
METRIC_CRITERIA = {
    "path_length": "lower",
    "straight_distance": None,
    "straightness": 1.0,
    "duration": None,
    "peak_speed": None,
    "peak_to_mean_speed": MINIMUM_JERK_PEAK_TO_MEAN,
    "dimensionless_jerk": MINIMUM_JERK_DIMENSIONLESS_JERK,
    "max_deviation_from_minimum_jerk": "lower",
    "rms_deviation_from_minimum_jerk": "lower",
    "speed_peaks": 1.0,
    "code_margin": None,
    "joint_travel": "lower",
    "arm_reachable": None,
}



@dataclass(frozen=True)
class SmoothPath:
    """A smooth timed wrist path sampled at a fixed rate.

    Attributes
    ----------
    t : numpy.ndarray, shape (M,)
        Time from the start of the reach, s.
    position, velocity, acceleration, jerk : numpy.ndarray, shape (M, 3)
        m, m/s, m/s², m/s³ (analytic derivatives of the interpolant).
    knot_times : numpy.ndarray, shape (11,)
        Times of the 11 knots, s.
    points : numpy.ndarray, shape (11, 3)
        The knots (start, P1..P9, target), m.
    timing : str
        The interpolant, one of :data:`TIMINGS` (or ``"straight"``).

    Examples
    --------
    >>> path = smooth_path([[0, 0, 0], [0.1, 0.05, 0], [0.3, 0.1, 0.1]], duration=1.0, rate=100.0)
    >>> len(path.t), path.duration, path.rate
    (101, 1.0, 100.0)
    >>> path.position[50].round(3).tolist()              # the middle knot at mid-time
    [0.1, 0.05, 0.0]
    """

    t: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    knot_times: np.ndarray
    points: np.ndarray
    timing: str

    @property
    def duration(self) -> float:
        """Reach duration, s."""
        return float(self.t[-1] - self.t[0])

    @property
    def rate(self) -> float:
        """Sampling rate, Hz."""
        return float((len(self.t) - 1) / self.duration)


def _check_points(points, name="points", minimum: int = 2) -> np.ndarray:
    try:
        array = np.array(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PlanningError(f"{name} are not numeric ({exc})") from exc
    if array.ndim != 2 or array.shape[1] != 3 or array.shape[0] < minimum:
        raise PlanningError(f"{name} must have shape (n, 3) with n >= {minimum}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise PlanningError(f"{name} contain NaN or infinity")
    return array


def _check_duration_rate(duration, rate):
    for label, value in (("duration", duration), ("rate", rate)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
                or not np.isfinite(value) or value <= 0:
            raise PlanningError(f"{label} must be a positive finite number, got {value!r}")
    if duration * rate < 10:
        raise PlanningError(f"duration * rate = {duration * rate:g} samples; need at least 10")
    if duration * rate > MAX_SAMPLES:
        raise PlanningError(f"duration {duration!r} s at rate {rate!r} Hz gives {duration * rate:.3g} samples, "
                            f"over the limit MAX_SAMPLES = {MAX_SAMPLES:,} (about {MAX_SAMPLES * 96 / 2**20:.0f} MiB "
                            "of samples); lower the rate or the duration")


def _interpolant(knot_times, points, timing):
    """The clamped interpolating spline of :func:`smooth_path` (a scipy BSpline).

    ``minimum_jerk``: degree 5, C⁴ at the knots, zero velocity and acceleration
    at both ends; ``cubic``: degree 3, C², zero velocity at both ends.
    """
    if timing == "minimum_jerk":
        return minimum_jerk_spline(knot_times, points)
    zero = np.zeros(points.shape[1])
    return make_interp_spline(knot_times, points, k=3, bc_type=([(1, zero)], [(1, zero)]))


def _sample_times(duration, rate):
    n = int(round(duration * rate))
    return np.linspace(0.0, duration, n + 1)


def smooth_path(points, duration: float = DEFAULT_DURATION, rate: float = DEFAULT_RATE,
                timing: str = "minimum_jerk") -> SmoothPath:
    """A smooth continuous path through 11 (or n) points, at rest at start and end.

    The points are knots at equal time steps ``t_i = i T / (n - 1)``, as the
    recordings are resampled uniformly in time, so the path passes each
    point at the instant the subject's resampled reach did.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Knots, m (normally start, P1..P9, target).
    duration : float, optional
        Reach duration T, s.
    rate : float, optional
        Sampling rate, Hz; ``round(T * rate) + 1`` samples.
    timing : {"minimum_jerk", "cubic"}, optional
        ``"minimum_jerk"`` (default): the minimum-jerk interpolant through
        via-points at fixed times — a quintic spline, C⁴ at the knots, with
        zero velocity and acceleration at both ends (Flash & Hogan 1985).
        ``"cubic"``: the minimum-acceleration interpolant, a C² cubic spline
        with zero velocity (but not acceleration) at the ends.

    Returns
    -------
    SmoothPath

    Raises
    ------
    PlanningError
        Bad points (shape, NaN), a non-positive duration or rate, an unknown timing.

    Examples
    --------
    >>> import numpy as np
    >>> knots = np.linspace(0.0, 1.0, 11)[:, None] * [0.3, 0.0, 0.2]     # a straight reach, m
    >>> path = smooth_path(knots, duration=1.0, rate=100.0)
    >>> path.position.shape, bool(np.allclose(path.position[::10], knots))
    ((101, 3), True)
    >>> path.velocity[0].tolist(), path.velocity[-1].tolist()           # at rest at both ends
    ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    """
    points = _check_points(points)
    _check_duration_rate(duration, rate)
    if timing not in TIMINGS:
        raise PlanningError(f"timing must be one of {TIMINGS}, got {timing!r}")
    knots = np.linspace(0.0, float(duration), points.shape[0])
    spline = _interpolant(knots, points, timing)
    t = _sample_times(float(duration), float(rate))
    derivatives = [spline(t, nu=k) for k in range(4)]
    return SmoothPath(t, *derivatives, knot_times=knots, points=points, timing=timing)


def minimum_jerk(start, target, duration: float = DEFAULT_DURATION, rate: float = DEFAULT_RATE) -> SmoothPath:
    """The straight minimum-jerk reach from ``start`` to ``target`` (Flash & Hogan 1985).

    ``p(t) = start + (target - start) (10 s^3 - 15 s^4 + 6 s^5)``, ``s = t / T``.

    Parameters
    ----------
    start, target : array_like, shape (3,)
        m.
    duration, rate : float, optional
        s and Hz, as :func:`smooth_path`.

    Returns
    -------
    SmoothPath
        With ``timing="straight"`` and the 11 knots at equal times on it.

    Examples
    --------
    >>> reach = minimum_jerk([0, 0, 0], [0.3, 0.0, 0.4], duration=2.0)
    >>> round(path_metrics(reach, arm=None)["dimensionless_jerk"] ** 2, 3)     # sqrt(360) for this reach
    360.0
    """
    ends = _check_points(np.array([start, target], dtype=float), "start and target")
    _check_duration_rate(duration, rate)
    t = _sample_times(float(duration), float(rate))
    delta = ends[1] - ends[0]

    shape = [minimum_jerk_progress(t / duration, k) / duration**k for k in range(4)]
    position = ends[0] + shape[0][:, None] * delta
    knots = np.linspace(0.0, float(duration), 11)
    tau = np.arange(11) / 10.0            # exact phases (0.5 at P5), not knots / duration
    points = ends[0] + minimum_jerk_progress(tau)[:, None] * delta
    return SmoothPath(t, position, shape[1][:, None] * delta, shape[2][:, None] * delta,
                      shape[3][:, None] * delta, knot_times=knots, points=points, timing="straight")


def rest_posture(dh_table: DHTable = HUMAN_ARM) -> np.ndarray:
    """The arm's rest configuration whose wrist is D0, rad, shape (nq,).

    :data:`HUMAN_ARM_REST` for :data:`~cpnet_lab.arm.HUMAN_ARM`, otherwise q = 0 clipped
    to the joint limits.

    Examples
    --------
    >>> import numpy as np
    >>> np.degrees(rest_posture()).round(1).tolist()
    [0.0, 0.0, 15.0, 0.0, 0.0, 0.0]
    """
    if not isinstance(dh_table, DHTable):
        raise PlanningError(f"rest_posture needs a DHTable, got {type(dh_table).__name__}")
    if dh_table is HUMAN_ARM:
        return HUMAN_ARM_REST.copy()
    return np.clip(np.zeros(dh_table.nq), dh_table.lower, dh_table.upper)


def to_arm_frame(positions, dh_table: DHTable = HUMAN_ARM, rotation=ARM_FROM_KINECT, rest=None) -> np.ndarray:
    """Place D0-relative Kinect-axis wrist positions in the arm's shoulder frame.

    ``p_arm = D0_arm + rotation @ d`` with ``D0_arm`` the wrist of the arm at
    its rest posture (:func:`rest_posture`), the rest pose of §2.3.

    Parameters
    ----------
    positions : array_like, shape (M, 3)
        m, relative to D0, Kinect axes.
    dh_table : DHTable, optional
        The arm (default :data:`~cpnet_lab.arm.HUMAN_ARM`).
    rotation : array_like, shape (3, 3), optional
        Kinect axes to the shoulder frame (default :data:`ARM_FROM_KINECT`).
    rest : array_like, shape (nq,), optional
        Rest configuration whose wrist is D0 (default :func:`rest_posture`).

    Returns
    -------
    numpy.ndarray, shape (M, 3)

    Examples
    --------
    >>> to_arm_frame([[0.0, 0.0, 0.0]]).round(3).tolist()     # D0: the wrist at rest, shoulder frame
    [[0.07, -0.0, -0.544]]
    """
    positions = _check_points(np.atleast_2d(np.asarray(positions, dtype=float)), "positions", minimum=1)
    rotation = np.asarray(rotation, dtype=float)
    if rotation.shape != (3, 3) or np.abs(rotation.T @ rotation - np.eye(3)).max() > 1e-9 \
            or np.linalg.det(rotation) < 0:
        raise PlanningError("rotation must be a 3x3 rotation matrix")
    rest = rest_posture(dh_table) if rest is None else rest
    wrist = forward_kinematics(dh_table, rest, enforce_limits=True).position
    return wrist + positions @ rotation.T


def speed_peaks(path: "SmoothPath", prominence: float = PEAK_PROMINENCE) -> int:
    """Number of maxima of the speed profile (a human reach has one, Flash & Hogan 1985).

    A maximum counts when its prominence (``scipy.signal.find_peaks``) is at
    least ``prominence`` times the peak speed, so sampling noise is not a peak.

    Examples
    --------
    >>> speed_peaks(minimum_jerk([0, 0, 0], [0.3, 0.0, 0.2]))
    1
    """
    if not isinstance(path, SmoothPath):
        raise PlanningError(f"speed_peaks needs a SmoothPath, got {type(path).__name__}")
    speed = _norms(path.velocity)
    padded = np.r_[0.0, speed, 0.0]           # a maximum at an end sample still counts
    peaks, _ = find_peaks(padded, prominence=float(prominence) * speed.max())
    return int(len(peaks))


def _norms(array):
    return np.linalg.norm(array, axis=1)


def _code_margin(points) -> float:
    """Smallest distance of a passing point from its Fig. 5 reference, m (NaN unless 11 points)."""
    if points.shape != (N_POINTS, 3) or np.linalg.norm(points[-1] - points[0]) <= 1e-9:
        return float("nan")
    return float(np.abs(encoding_margins(points - points[0])).min())


def _integrate(values, t):
    """Trapezoidal integral of samples over t."""
    return float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(t)))


def path_metrics(path: SmoothPath, arm: DHTable | None = HUMAN_ARM, arm_rate: float = 100.0,
                 rotation=ARM_FROM_KINECT) -> dict:
    """Human-likeness and efficiency metrics of one smooth wrist path.

    Parameters
    ----------
    path : SmoothPath
        D0-relative wrist path, Kinect axes (from :func:`smooth_path`).
    arm : DHTable or None, optional
        Arm for the joint-space travel (position-only IK of the wrist); None
        skips it (NaN).
    arm_rate : float, optional
        Rate the path is subsampled at for the arm IK, Hz.
    rotation : array_like, shape (3, 3), optional
        Kinect axes to the arm frame, see :func:`to_arm_frame`.

    Returns
    -------
    dict
        ``path_length`` (m), ``straight_distance`` (m, start to target),
        ``straightness`` (path length / straight distance, 1 for a straight
        line), ``duration`` (s), ``peak_speed`` (m/s), ``peak_to_mean_speed``
        (1.875 for a minimum-jerk reach), ``dimensionless_jerk``
        (``sqrt(T^5 / (2 L^2) ∫|jerk|² dt)`` with L the path length;
        sqrt(360) ≈ 18.97 for a minimum-jerk reach, larger is less smooth),
        ``max_deviation_from_minimum_jerk`` and
        ``rms_deviation_from_minimum_jerk`` (m, from the straight minimum-jerk
        reach to the same target in the same time, sample by sample),
        ``speed_peaks`` (:func:`speed_peaks`, 1 for a human reach),
        ``code_margin`` (m, the smallest distance of a knot P1..P9 from its
        Fig. 5 reference: how close the path's code is to flipping; NaN
        unless the path has 11 knots),
        ``joint_travel`` (rad, Σ_j ∫|dq_j/dt| dt of the arm following the
        wrist path) and ``arm_reachable`` (fraction of subsampled waypoints the
        arm IK reached within 1e-6 m).

    Examples
    --------
    >>> reach = minimum_jerk([0.0, 0.0, 0.0], [0.3, 0.0, 0.2], duration=1.0, rate=100.0)
    >>> m = path_metrics(reach, arm=None)
    >>> round(m["straightness"], 6), round(m["peak_to_mean_speed"], 3), m["speed_peaks"]
    (1.0, 1.875, 1)
    """
    if not isinstance(path, SmoothPath):
        raise PlanningError(f"path_metrics needs a SmoothPath, got {type(path).__name__}")
    t, position = path.t, path.position
    speed = _norms(path.velocity)
    length = _integrate(speed, t)
    straight = float(np.linalg.norm(position[-1] - position[0]))
    duration = path.duration
    if length <= 0:
        raise PlanningError("the path has zero length")
    jerk_integral = _integrate(_norms(path.jerk) ** 2, t)
    reference = minimum_jerk(position[0], position[-1], duration, path.rate)
    deviation = _norms(position - reference.position)
    out = {
        "path_length": length,
        "straight_distance": straight,
        "straightness": length / straight if straight > 0 else float("inf"),
        "duration": duration,
        "peak_speed": float(speed.max()),
        "peak_to_mean_speed": float(speed.max() / (length / duration)),
        "dimensionless_jerk": float(np.sqrt(duration**5 / (2 * length**2) * jerk_integral)),
        "max_deviation_from_minimum_jerk": float(deviation.max()),
        "rms_deviation_from_minimum_jerk": float(np.sqrt(np.mean(deviation**2))),
        "speed_peaks": speed_peaks(path),
        "code_margin": _code_margin(path.points),
        "joint_travel": float("nan"),
        "arm_reachable": float("nan"),
    }
    if arm is not None:
        step = max(1, int(round(path.rate / arm_rate)))
        index = np.unique(np.r_[np.arange(0, len(t), step), len(t) - 1])
        wrist = to_arm_frame(position[index], arm, rotation)
        ik = solve_ik(arm, wrist, q0=rest_posture(arm), tol=1e-7, restarts=0)
        out["joint_travel"] = float(np.abs(np.diff(ik.q, axis=0)).sum())
        out["arm_reachable"] = float(np.mean(ik.position_error <= 1e-6))
    return out


def metrics_table(paths: Mapping[str, SmoothPath], arm: DHTable | None = HUMAN_ARM, **options):
    """:func:`path_metrics` of several paths as a DataFrame, one row per name.

    Parameters
    ----------
    paths : mapping of str to SmoothPath
        E.g. ``{"T01": ..., "optimum": ..., "knn": ...}``; order is kept.
    arm : DHTable or None, optional
        Passed to :func:`path_metrics`.
    **options
        Passed to :func:`path_metrics`.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``trajectory``; columns as the keys of :func:`path_metrics`.

    Examples
    --------
    >>> import numpy as np
    >>> target = np.array([0.3, 0.0, 0.2])
    >>> paths = {"minimum jerk": minimum_jerk(np.zeros(3), target, duration=1.0, rate=100.0),
    ...          "constant speed": smooth_path(np.linspace(0, 1, 11)[:, None] * target,
    ...                                        duration=1.0, rate=100.0)}
    >>> table = metrics_table(paths, arm=None)
    >>> table["dimensionless_jerk"].round(1).to_dict()
    {'minimum jerk': 19.0, 'constant speed': 274.6}
    """
    import pandas as pd

    if not paths:
        raise PlanningError("metrics_table needs at least one path")
    rows = {name: path_metrics(path, arm=arm, **options) for name, path in paths.items()}
    frame = pd.DataFrame.from_dict(rows, orient="index")
    frame.index.name = "trajectory"
    return frame


def _badness(values, criterion):
    """Distance from the ideal under a :data:`METRIC_CRITERIA` entry (smaller is better)."""
    values = np.asarray(values, dtype=float)
    return values if criterion == "lower" else np.abs(values - float(criterion))


def metric_ranks(table, candidate: str, among: Sequence[str], columns: Sequence[str] | None = None,
                 criteria: Mapping | None = None):
    """Rank one path of a :func:`metrics_table` among others, metric by metric.

    A metric with a reference value (peak-to-mean speed 1.875, dimensionless
    jerk sqrt(360), straightness 1) is ranked by the distance to it; a
    ``"lower"`` metric by its value; a metric with no better direction
    (duration, peak speed) gets no rank.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`metrics_table`.
    candidate : str
        Row to rank, e.g. ``"optimum"``.
    among : sequence of str
        Rows to rank it among (e.g. the recordings); the candidate is not
        counted among them.
    columns : sequence of str, optional
        Metrics (default: every column of the table with an entry in ``criteria``).
    criteria : mapping, optional
        Column → criterion, default :data:`METRIC_CRITERIA`.

    Returns
    -------
    pandas.DataFrame
        One row per metric: ``candidate`` (its value), ``criterion``
        (``"lower"``, ``"closest to <v>"`` or ``"none"``), ``best among``
        (the best value of ``among``, NaN when unranked), ``median among``,
        ``rank`` (1 + the number of ``among`` rows strictly better; NaN when
        unranked) and ``out_of`` (len(among) + 1).

    Raises
    ------
    PlanningError
        Unknown row or column names, an empty ``among``.
    """
    import pandas as pd

    criteria = METRIC_CRITERIA if criteria is None else criteria
    among = [name for name in among if name != candidate]
    missing = [name for name in [candidate, *among] if name not in table.index]
    if missing:
        raise PlanningError(f"metric_ranks: rows {missing} are not in the metrics table")
    if not among:
        raise PlanningError("metric_ranks: 'among' needs at least one row other than the candidate")
    if columns is None:
        columns = [c for c in table.columns if c in criteria]
    unknown = [c for c in columns if c not in table.columns or c not in criteria]
    if unknown:
        raise PlanningError(f"metric_ranks: columns {unknown} are not in the table or have no criterion")
    rows = {}
    for column in columns:
        criterion = criteria[column]
        value = float(table.loc[candidate, column])
        others = table.loc[among, column].to_numpy(dtype=float)
        row = {"candidate": value, "median among": float(np.median(others))}
        if criterion is None:
            row.update({"criterion": "none", "best among": float("nan"), "rank": float("nan")})
        else:
            bad = _badness(others, criterion)
            row.update({
                "criterion": "lower" if criterion == "lower" else f"closest to {float(criterion):.4g}",
                "best among": float(others[int(np.argmin(bad))]),
                "rank": float(1 + np.sum(bad < _badness(value, criterion))),
            })
        row["out_of"] = len(among) + 1
        rows[column] = row
    frame = pd.DataFrame.from_dict(rows, orient="index")[
        ["candidate", "criterion", "best among", "median among", "rank", "out_of"]]
    frame.index.name = "metric"
    return frame


def rank_sentence(ranks, candidate: str = "the optimum") -> str:
    """One sentence summarising a :func:`metric_ranks` frame (ranked metrics only).

    "Top half" means a rank of at most ``out_of // 2`` (5 of 11): strictly
    better than the median path.

    Returns
    -------
    str
        E.g. "Ranked against 10 other paths (1 = best of 11), the optimum is
        5th on path length, ...; it is in the top half (rank <= 5) on 3 of 5
        ranked metrics and first on 0."
    """
    ranked = ranks.dropna(subset=["rank"])
    if ranked.empty:
        raise PlanningError("rank_sentence: no ranked metric in the frame")
    out_of = int(ranked["out_of"].iloc[0])
    half = out_of // 2
    parts = ", ".join(f"{int(r)} on {name.replace('_', ' ')}" for name, r in ranked["rank"].items())
    better = int((ranked["rank"] <= half).sum())
    first = int((ranked["rank"] == 1).sum())
    return (f"Ranked against {out_of - 1} other paths (1 = best of {out_of}), {candidate} ranks {parts}; "
            f"it is in the top half (rank <= {half}) on {better} of {len(ranked)} ranked metrics and "
            f"first on {first}.")


# --- Errata ----------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="planning-timing",
        where="§2.3 ('All movements started at zero velocity and ended at the target at zero "
              "velocity. Every grasping motion remains three or four seconds'), §4",
        kind="reconstruction",
        paper="No continuous path or timing is given for the planned trajectory.",
        ours="The 11 points are knots at equal times over T (plan_study: the median duration of the "
             "detected recorded reaches, each recording timed by its own; DEFAULT_DURATION when none is "
             "given; the recordings are resampled uniformly in time), joined by the minimum-jerk "
             "interpolant through via-points (scipy.interpolate.make_interp_spline, degree 5, C⁴, zero "
             "velocity and acceleration at both ends; Flash & Hogan 1985), sampled at "
             f"{DEFAULT_RATE / 1000:g} kHz. Option "
             "timing='cubic' (C² clamped cubic).",
        why="Minimum jerk is the standard model of human reaching; equal knot times reproduce the "
            "time-uniform resampling, so resampling the smooth path returns the 11 points.",
    ),
)
