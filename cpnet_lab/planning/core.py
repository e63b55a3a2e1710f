"""From the CP-net optimum to a robot motion: decoding (Fig. 7), baselines and the IK replay (§4).

§4 ends with "Our algorithm plans the optimal trajectory on a given track data
table.  According to the trajectory and the inverse solution algorithm of the
robot, the control mode of the robot can be obtained."  The paper neither says
how nine bits become a path nor shows the replay.  This module does both:

* :func:`decode_outcome` — a 9-bit outcome plus the recorded 11-point
  trajectories (and their ranks) give an 11-point path whose encoding is the
  outcome, then a smooth timed path through it (:func:`cpnet_lab.planning.metrics.smooth_path`);
* :func:`knn_baseline`, :func:`best_ranked_baseline`, :func:`find_outcome` —
  what a K-nearest-neighbour planner or the best sample give instead, and
  whether the optimum was sampled at all;
* :func:`map_to_robot` — the wrist path scaled and placed in the KR210
  workspace with a constant tool orientation;
* :func:`replay` — IK at the control rate on the KR210 (full pose) or the
  human arm (wrist position), joint velocities, tracking error and
  manipulability; :func:`joint_trajectory_frame` / :func:`save_joint_trajectory`
  — the joint trajectory as CSV, the "control order" of contribution 3;
* plotting helpers for Fig. 7, the joint trajectories and the 3-D animation.

Coordinates of trajectories: m, relative to D0, Kinect axes (see
:mod:`cpnet_lab.planning.metrics`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from cpnet_lab.recordings.encoding import N_BITS, N_POINTS, check_trajectory, encode, encoding_margins
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import DataFileError, EncodingError, PlanningError, RecordingError
from cpnet_lab.arm.kinematics import (HUMAN_ARM, KR210, DHTable, IKResult, build_model, forward_kinematics,
                         manipulability, solve_ik)
from cpnet_lab.planning.metrics import (ARM_FROM_KINECT, DEFAULT_DURATION, DEFAULT_RATE, SmoothPath, _check_duration_rate,
                      metrics_table, minimum_jerk, path_metrics, smooth_path, to_arm_frame)
from cpnet_lab import paths
from cpnet_lab.reproduction.sources import RECORDED_SOURCES, SIMULATED_SEED, RecordedSet, recorded_trajectories

__all__ = [
    "RECORDED_SOURCES",
    "SIMULATED_SEED",
    "RecordedSet",
    "recorded_trajectories",
    "PlanStudy",
    "plan_study",
    "RULES",
    "DecodedPath",
    "check_outcome",
    "check_trajectory_set",
    "rank_weights",
    "decode_outcome",
    "find_outcome",
    "knn_baseline",
    "best_ranked_baseline",
    "hamming",
    "KR210_HOME",
    "RobotPath",
    "map_to_robot",
    "Replay",
    "replay",
    "joint_trajectory_frame",
    "save_joint_trajectory",
    "plot_fig7",
    "plot_joint_trajectories",
    "plot_metrics",
    "plot_tracking_error",
    "replay_animation",
    "smooth_path",
    "minimum_jerk",
    "path_metrics",
    "metrics_table",
    "ERRATA",
]

#: Passing-point rules of :func:`decode_outcome`.
RULES = ("rank_weighted", "mean", "best_ranked")

ERRATA = (
    Erratum(
        key="planning-recorded-source",
        where="§4 ('We collected 10 trajectories and arranged these trajectories according to the score')",
        kind="reconstruction",
        paper="The 10 scored recordings are not published.",
        ours="recorded_trajectories(source='auto'): data/raw/learn10_scores.csv and the learn10_<name>.json "
             "recordings it lists, each through the default §2.3 chain, when they exist; otherwise the same "
             "recordings generated in memory by cpnet_lab.recordings.simulate (seeds SIMULATED_SEED + k) and run "
             "through the same chain. Ranks are competition ranks of the scores (ties share a rank).",
        why="One function decides, so the notebooks have no branching and switch to the files as soon "
            "as scripts/make_raw_data.py writes them.",
    ),
    Erratum(
        key="planning-straight-reach-code",
        where="Fig. 5 rule ('greater than reference values is 1, others value is 0'), §4 optimum",
        kind="interpretation",
        paper="No statement about what a straight reach encodes to.",
        ours="A straight minimum-jerk reach (Flash & Hogan 1985) sampled at 11 equal times encodes to "
             "000001111 under the literal rule: its distance from D0 is s(τ)|target| with "
             "s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, below the reference τ|target| for τ < 0.5, above it for τ > 0.5, "
             "and exactly on it at P5 (τ = 0.5, a floating-point tie, margin 0), where the strict "
             "'greater than' makes the bit 0; with '>=' it is 000011111. The straight reach therefore lies "
             "on the boundary between 000001111 and 000011111; it does not single out the CP-net optimum.",
        why="Read literally, the rule gives 0 on equality; any reach slightly faster at mid-time gives "
            "000011111 instead, so the agreement with the optimum rests on an exact tie.",
    ),
    Erratum(
        key="planning-decode-rule",
        where="§4, Fig. 7",
        kind="reconstruction",
        paper="'The optimal preference model for the trajectory … [0, 0, 0, 0, 0, 1, 1, 1]. The trajectory "
              "is shown in Fig. 7.' No rule turns the bits into coordinates.",
        ours="decode_outcome: passing point P_i is the rank-weighted mean (Borda weights K + 1 - rank) of "
             "the recorded P_i of the trajectories whose bit i equals the outcome's; start = D0, target = "
             "the same weighted mean of the recorded targets. If no recording has that bit, the weighted "
             "mean of all recorded P_i is moved radially across the reference distance. A point closer "
             "than `margin` (5 mm) to its reference distance, or on the wrong side (a mean of points "
             "beyond a sphere can fall inside it), is moved radially to reference ± margin, so the "
             "decoded path encodes back to the outcome. Options: rule='mean', rule='best_ranked'.",
        why="Fig. 7 draws the optimum among the recorded trajectories, so it is built from them; the "
            "bits only say on which side of the reference each point lies, and rank weighting keeps "
            "the path close to the subject's preferred reaches.",
    ),
    Erratum(
        key="planning-timing",
        where="§2.3 ('All movements started at zero velocity and ended at the target at zero "
              "velocity. Every grasping motion remains three or four seconds'), §4",
        kind="reconstruction",
        paper="No continuous path or timing is given for the planned trajectory.",
        ours="The 11 points are knots at equal times over T (plan_study: the median duration of the "
             "detected recorded reaches, each recording timed by its own; 3.5 s when no duration is "
             "given; the recordings are resampled uniformly in time), joined by the minimum-jerk interpolant through via-points (C⁴ quintic "
             "spline, zero velocity and acceleration at both ends; Flash & Hogan 1985), sampled at "
             "1 kHz. Option timing='cubic' (C² clamped cubic).",
        why="Minimum jerk is the standard model of human reaching; equal knot times reproduce the "
            "time-uniform resampling, so resampling the smooth path returns the 11 points.",
    ),
    Erratum(
        key="planning-knn-baseline",
        where="§1 (ANN and K-nearest-neighbour planners 'cannot obtain the optimal trajectory which not "
              "been sampled')",
        kind="reconstruction",
        paper="The K-nearest-neighbour planner is criticised but not specified.",
        ours="knn_baseline: the k recorded trajectories whose targets are nearest the query target, "
             "averaged point by point (optionally inverse-distance weighted); best_ranked_baseline: the "
             "rank-1 recording.",
        why="The usual KNN planner from demonstrations (interpolating the demonstrations nearest the "
            "task query); with one target it averages demonstrations without regard to comfort.",
    ),
    Erratum(
        key="planning-robot-mapping",
        where="§4 and contribution 3 ('Sending the human-like trajectory … to the robots as the "
              "control order')",
        kind="reconstruction",
        paper="No mapping from the human wrist to the KR210 workspace, no orientation, no control rate.",
        ours="map_to_robot: p_robot = p_home + scale · R · (d - d_mid) with R = ARM_FROM_KINECT (the robot "
             "faces the way the subject faces), scale 2.0, d_mid the midpoint of start and target, p_home "
             "the gripper position at KR210_HOME; the "
             "tool orientation is held at KR210_HOME's. Replay at 1 kHz by full-pose IK warm-started at "
             "KR210_HOME; minimum manipulability along the path is reported.",
        why="A scale near the KR210/human reach ratio keeps the motion's shape; the home configuration "
            "is far from the KR210's wrist (q5 = 0), elbow and shoulder singularities.",
    ),
)


# --- Validation -------------------------------------------------------------------------------------

def check_outcome(outcome, name: str = "outcome") -> np.ndarray:
    """Validate a 9-bit outcome; return it as an int array (a copy).

    Parameters
    ----------
    outcome : array_like of 0/1, shape (9,), or str of 9 digits
        P1..P9, e.g. ``"000001111"`` or ``[0, 0, 0, 0, 0, 1, 1, 1, 1]``.

    Raises
    ------
    PlanningError
        Wrong length, values outside {0, 1}, or not numeric.
    """
    if isinstance(outcome, str):
        text = outcome.strip().replace(" ", "").replace(",", "")
        if len(text) != N_BITS or set(text) - {"0", "1"}:
            raise PlanningError(f"{name} {outcome!r} must be {N_BITS} digits 0/1 (P1..P9)")
        return np.array([int(c) for c in text], dtype=int)
    try:
        array = np.array(outcome, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PlanningError(f"{name} is not numeric: {outcome!r}") from exc
    if array.shape != (N_BITS,):
        raise PlanningError(f"{name} must have {N_BITS} values (P1..P9), got shape {array.shape}: "
                            f"{np.asarray(outcome).tolist()}")
    if not np.all((array == 0) | (array == 1)):
        bad = array[~((array == 0) | (array == 1))]
        raise PlanningError(f"{name} must contain only 0 and 1, got {bad.tolist()}")
    return array.astype(int)


def check_trajectory_set(trajectories, ranks=None, names: Sequence[str] | None = None):
    """Validate recorded trajectories and ranks.

    Parameters
    ----------
    trajectories : array_like, shape (K, 11, 3)
        K >= 1 trajectories, m, relative to D0 (each checked by
        :func:`cpnet_lab.recordings.encoding.check_trajectory`).
    ranks : array_like of int, shape (K,), optional
        1 = best; ties allowed.  None: all equal.
    names : sequence of str, optional
        Used in messages.

    Returns
    -------
    (numpy.ndarray (K, 11, 3), numpy.ndarray (K,) of int)
        Copies.

    Raises
    ------
    PlanningError
        Empty set, wrong shape, ranks of the wrong length or not positive integers.
    """
    try:
        array = np.array(trajectories, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PlanningError(f"trajectories are not numeric ({exc})") from exc
    if array.ndim == 2:
        array = array[None]
    if array.ndim != 3 or array.shape[0] == 0:
        raise PlanningError(f"need a non-empty set of trajectories of shape (K, 11, 3), got {array.shape}")
    if array.shape[1:] != (N_POINTS, 3):
        raise PlanningError(f"each trajectory must have shape (11, 3), got {array.shape[1:]}")
    k = array.shape[0]
    names = list(names) if names is not None else [f"trajectory {i}" for i in range(k)]
    if len(names) != k:
        raise PlanningError(f"{len(names)} names for {k} trajectories")
    for i in range(k):
        try:
            check_trajectory(array[i], name=names[i])
        except EncodingError as exc:
            raise PlanningError(str(exc)) from exc
    if ranks is None:
        rank_array = np.ones(k, dtype=int)
    else:
        rank_array = np.asarray(ranks)
        if rank_array.shape != (k,):
            raise PlanningError(f"ranks must have shape ({k},) for {k} trajectories, got {rank_array.shape}")
        if not np.issubdtype(rank_array.dtype, np.number) or not np.all(np.isfinite(rank_array)) \
                or np.any(rank_array != np.round(rank_array)) or np.any(rank_array < 1):
            raise PlanningError(f"ranks must be positive integers (1 = best), got {rank_array.tolist()}")
        rank_array = rank_array.astype(int)
    return array, rank_array


def rank_weights(ranks) -> np.ndarray:
    """Borda weights ``max(rank) + 1 - rank`` of ranks (1 = best), shape (K,)."""
    ranks = np.asarray(ranks, dtype=int)
    return (ranks.max() + 1 - ranks).astype(float)


def hamming(a, b) -> int:
    """Number of differing bits of two 9-bit outcomes."""
    return int(np.sum(check_outcome(a, "a") != check_outcome(b, "b")))


# --- Decoding ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DecodedPath:
    """A decoded outcome: the 11 points and the smooth timed path through them.

    Attributes
    ----------
    outcome : numpy.ndarray of int, shape (9,)
    points : numpy.ndarray, shape (11, 3)
        Start (D0), P1..P9, target; m, Kinect axes; ``encode(points) == outcome``.
    path : SmoothPath
        The smooth path through ``points``.
    donors : tuple of tuple of int
        For each passing point, the indices of the recordings it was built from.
    fallback : numpy.ndarray of bool, shape (9,)
        Points with no recording sharing the bit (built from all recordings).
    repaired : numpy.ndarray of bool, shape (9,)
        Points moved radially to respect the bit with the margin.
    rule : str
    """

    outcome: np.ndarray
    points: np.ndarray
    path: SmoothPath
    donors: tuple
    fallback: np.ndarray
    repaired: np.ndarray
    rule: str = "rank_weighted"


def _weights_for(rule, ranks, members):
    if rule == "mean":
        w = np.ones(len(members))
    elif rule == "rank_weighted":
        w = rank_weights(ranks)[members]
    else:  # best_ranked: the best-ranked member only (first on ties)
        w = np.zeros(len(members))
        w[int(np.argmin(ranks[members]))] = 1.0
    return w / w.sum()


def decode_outcome(outcome, trajectories, ranks=None, *, rule: str = "rank_weighted", margin: float = 0.005,
                   duration: float = DEFAULT_DURATION, rate: float = DEFAULT_RATE,
                   timing: str = "minimum_jerk") -> DecodedPath:
    """Turn a 9-bit outcome into an 11-point wrist path and a smooth timed path (Fig. 7).

    Rule (see :data:`ERRATA`, ``planning-decode-rule``): the target is the
    weighted mean of the recorded targets; passing point P_i is the weighted
    mean of the recorded P_i of the trajectories whose bit i equals
    ``outcome[i]``; a point within ``margin`` of its reference distance
    ``(i/10)|target|`` (or on the wrong side) is moved radially to reference
    ± margin.  So ``encode(result.points)`` equals ``outcome``.

    Parameters
    ----------
    outcome : array_like of 0/1, shape (9,), or str
        E.g. the CP-net optimum ``"000001111"``.
    trajectories : array_like, shape (K, 11, 3)
        Recorded trajectories, m, relative to D0.
    ranks : array_like of int, shape (K,), optional
        1 = best.  None: all equal (then ``rank_weighted`` equals ``mean``).
    rule : {"rank_weighted", "mean", "best_ranked"}, optional
        Weights of the recordings sharing a bit: Borda ``K + 1 - rank``,
        equal, or the best-ranked one only.
    margin : float, optional
        Least distance of a passing point from its reference distance, m
        (capped at a quarter of the reference distance).
    duration, rate, timing
        Passed to :func:`cpnet_lab.planning.metrics.smooth_path`.

    Returns
    -------
    DecodedPath

    Raises
    ------
    PlanningError
        Bad outcome (length, values), empty or malformed trajectory set, bad
        ranks, unknown rule, negative margin.
    """
    bits = check_outcome(outcome)
    array, rank_array = check_trajectory_set(trajectories, ranks)
    if rule not in RULES:
        raise PlanningError(f"rule must be one of {RULES}, got {rule!r}")
    if not (isinstance(margin, (int, float, np.floating)) and np.isfinite(margin) and margin >= 0):
        raise PlanningError(f"margin must be a non-negative number of metres, got {margin!r}")
    codes = np.array([encode(t) for t in array])
    everyone = np.arange(array.shape[0])
    target = _weights_for(rule, rank_array, everyone) @ array[:, -1]
    distance = float(np.linalg.norm(target))
    if distance <= 1e-9:
        raise PlanningError("the recorded targets average to the origin; the reference line is undefined")
    points = np.zeros((N_POINTS, 3))
    points[-1] = target
    donors, fallback, repaired = [], np.zeros(N_BITS, bool), np.zeros(N_BITS, bool)
    for i in range(1, N_POINTS - 1):
        bit = bits[i - 1]
        members = np.flatnonzero(codes[:, i - 1] == bit)
        if members.size == 0:
            members = everyone
            fallback[i - 1] = True
        p = _weights_for(rule, rank_array[members], np.arange(members.size)) @ array[members, i]
        reference = i / (N_POINTS - 1) * distance
        gap = min(float(margin), 0.25 * reference)
        wanted_low, wanted_high = (reference + gap, np.inf) if bit == 1 else (0.0, reference - gap)
        norm = float(np.linalg.norm(p))
        if not (wanted_low <= norm <= wanted_high) or (bit == 1 and norm <= reference):
            direction = p / norm if norm > 1e-12 else target / distance
            p = direction * (reference + gap if bit == 1 else reference - gap)
            repaired[i - 1] = True
        points[i] = p
        donors.append(tuple(int(m) for m in members))
    decoded_bits = encode(points)
    if not np.array_equal(decoded_bits, bits):  # cannot happen by construction; keep the guarantee explicit
        raise PlanningError(f"decoded points encode to {decoded_bits.tolist()}, not {bits.tolist()}")
    path = smooth_path(points, duration=duration, rate=rate, timing=timing)
    return DecodedPath(bits, points, path, tuple(donors), fallback, repaired, rule)


def find_outcome(outcome, trajectories) -> np.ndarray:
    """Indices of the trajectories whose encoding equals ``outcome`` (empty if it was never sampled)."""
    bits = check_outcome(outcome)
    array, _ = check_trajectory_set(trajectories)
    return np.flatnonzero([np.array_equal(encode(t), bits) for t in array])


def _knn_neighbours(array, query, k):
    """Target distances of all recordings and the indices of the k nearest (stable order)."""
    distances = np.linalg.norm(array[:, -1] - query, axis=1)
    return distances, np.argsort(distances, kind="stable")[:k]


def knn_baseline(trajectories, query_target=None, k: int = 3, weighting: str = "uniform") -> np.ndarray:
    """The K-nearest-neighbour planner the paper's introduction criticises.

    The k recordings whose targets are nearest ``query_target`` are averaged
    point by point.

    Parameters
    ----------
    trajectories : array_like, shape (K, 11, 3)
    query_target : array_like, shape (3,), optional
        Default: the mean recorded target.
    k : int, optional
        Neighbours, 1 <= k <= K.
    weighting : {"uniform", "distance"}, optional
        Equal weights or inverse target distance.

    Returns
    -------
    numpy.ndarray, shape (11, 3)
        Starts at D0 (the average of D0-relative starts is re-zeroed).
    """
    array, _ = check_trajectory_set(trajectories)
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= array.shape[0]:
        raise PlanningError(f"k must be an integer in [1, {array.shape[0]}], got {k!r}")
    if weighting not in ("uniform", "distance"):
        raise PlanningError(f"weighting must be 'uniform' or 'distance', got {weighting!r}")
    query = array[:, -1].mean(axis=0) if query_target is None else np.asarray(query_target, dtype=float)
    if query.shape != (3,) or not np.all(np.isfinite(query)):
        raise PlanningError(f"query_target must be a finite 3-vector, got {query_target!r}")
    distances, nearest = _knn_neighbours(array, query, k)
    w = np.ones(k) if weighting == "uniform" else 1.0 / np.maximum(distances[nearest], 1e-6)
    out = np.tensordot(w / w.sum(), array[nearest], axes=1)
    out[0] = 0.0
    return out


def best_ranked_baseline(trajectories, ranks) -> np.ndarray:
    """The best-ranked recording (first on ties), shape (11, 3)."""
    array, rank_array = check_trajectory_set(trajectories, ranks)
    return array[int(np.argmin(rank_array))].copy()


@dataclass(frozen=True)
class PlanStudy:
    """The decoded optimum beside what the alternatives give, on one recorded set (§1, §4 claims).

    Attributes
    ----------
    optimum : str
        The CP-net optimum, 9 digits.
    decoded : DecodedPath
        The optimum decoded from ``recorded`` and timed like the reaches.
    recorded : RecordedSet
    knn_points : numpy.ndarray, shape (11, 3)
        :func:`knn_baseline` with ``k`` neighbours (m, D0-relative).
    knn_neighbours : tuple of str
        Names of the recordings it averaged.
    best_name : str
        The best-ranked recording (:func:`best_ranked_baseline`).
    straight : SmoothPath
        The straight minimum-jerk reach to the decoded target in the same time.
    paths : dict of str to SmoothPath
        Every recording (by name, its own duration), ``"optimum"``, ``"knn"`` and
        ``"minimum jerk"`` — the input of :func:`cpnet_lab.planning.metrics.metrics_table`.
    k : int
    """

    optimum: str
    decoded: DecodedPath
    recorded: RecordedSet
    knn_points: np.ndarray
    knn_neighbours: tuple
    best_name: str
    straight: SmoothPath
    paths: dict
    k: int

    @property
    def sampled_as(self) -> tuple:
        """Names of the recordings whose encoding is the optimum (empty: never sampled)."""
        return tuple(n for n, p in zip(self.recorded.names, self.recorded.patterns) if p == self.optimum)

    def claims(self):
        """The plans side by side, one row each: the decoded optimum, the KNN planner, the best-ranked
        sample and the straight minimum-jerk reach.

        Returns
        -------
        pandas.DataFrame
            Indexed by ``plan``; columns ``pattern`` (its Fig. 5 code), ``hamming_to_optimum``,
            ``sampled_as`` (recordings with that code, "" if none), ``best_rank`` and
            ``best_score`` of those recordings (NaN if none), and ``min_margin`` (m, the smallest
            distance of a passing point from its reference: how close the code is to flipping).
        """
        import pandas as pd

        best_index = self.recorded.names.index(self.best_name)
        plans = {
            "CP-net optimum (decoded)": self.decoded.points,
            f"K-nearest neighbours (k={self.k})": self.knn_points,
            f"best-ranked sample ({self.best_name})": self.recorded.trajectories[best_index],
            "straight minimum-jerk reach": self.straight.points,
        }
        rows = {}
        for label, points in plans.items():
            code = "".join(map(str, encode(points, name=label)))
            same = [i for i, p in enumerate(self.recorded.patterns) if p == code]
            rows[label] = {
                "pattern": code,
                "hamming_to_optimum": hamming(code, self.optimum),
                "sampled_as": ", ".join(self.recorded.names[i] for i in same),
                "best_rank": float(min(self.recorded.ranks[i] for i in same)) if same else float("nan"),
                "best_score": float(max(self.recorded.scores[i] for i in same)) if same else float("nan"),
                "min_margin": float(np.abs(encoding_margins(points, name=label)).min()),
            }
        frame = pd.DataFrame.from_dict(rows, orient="index")
        frame.index.name = "plan"
        return frame


    def verdict(self) -> list:
        """The answers to the paper's claims as plain sentences, computed from this study.

        Returns
        -------
        list of str
        """
        claims = self.claims()
        rows = list(claims.index)
        opt, knn, best, straight = (claims.loc[r] for r in rows)
        k_total = len(self.recorded.names)
        out = []
        if self.sampled_as:
            out.append(f"Yes, the optimum {self.optimum} was sampled: recording(s) {opt['sampled_as']} have that "
                       f"code, best rank {int(opt['best_rank'])} of {k_total} (score {opt['best_score']:g}). "
                       "This example does not show an optimum found without sampling it.")
        else:
            out.append(f"No recording has the code {self.optimum}: the CP-net optimum was not sampled.")
        out.append(f"The KNN planner (mean of the {self.k} recordings nearest the target: "
                   f"{', '.join(self.knn_neighbours)}) gives {knn['pattern']}, {int(knn['hamming_to_optimum'])} "
                   f"bit(s) from the optimum (closest passing point {1000 * knn['min_margin']:.1f} mm from its "
                   "reference).")
        out.append(f"The best-ranked sample {self.best_name} is {best['pattern']}, "
                   f"{int(best['hamming_to_optimum'])} bit(s) from the optimum.")
        margins = encoding_margins(self.straight.points)
        tied = np.flatnonzero(np.abs(margins) < 1e-9)
        if tied.size:
            other = np.array([int(c) for c in straight["pattern"]])
            other[tied] = 1 - other[tied]
            points = ", ".join(f"P{i + 1}" for i in tied)
            out.append(f"The straight minimum-jerk reach lies on the boundary between {straight['pattern']} and "
                       f"{''.join(map(str, other))}: {points} is exactly on its reference (margin "
                       f"{np.abs(margins[tied]).max():.1e} m), a tie the strict 'greater than' rule makes 0 "
                       f"and '>=' would make 1; so it does not single out the optimum {self.optimum}.")
        else:
            out.append(f"The straight minimum-jerk reach encodes as {straight['pattern']} "
                       f"({'the optimum' if straight['pattern'] == self.optimum else 'not the optimum'}).")
        return out


def plan_study(optimum, recorded: RecordedSet, k: int = 3, *, rule: str = "rank_weighted",
               margin: float = 0.005, rate: float = DEFAULT_RATE, timing: str = "minimum_jerk") -> PlanStudy:
    """Decode the optimum and build the baselines and the paths to measure, all timed like the reaches.

    Parameters
    ----------
    optimum : str or array_like of 9 bits
        The CP-net optimum (e.g. ``reproduce_paper().optimum``).
    recorded : RecordedSet
        From :func:`recorded_trajectories`.
    k : int, optional
        Neighbours of the KNN baseline.
    rule, margin, timing : optional
        Passed to :func:`decode_outcome` (``timing`` also smooths the recordings and the KNN path).
    rate : float, optional
        Sampling rate of every path, Hz.

    Returns
    -------
    PlanStudy

    Raises
    ------
    PlanningError
        Bad outcome, empty or malformed set, bad ``k``.
    """
    if not isinstance(recorded, RecordedSet):
        raise PlanningError(f"plan_study needs a RecordedSet (recorded_trajectories()), got "
                            f"{type(recorded).__name__}")
    bits = check_outcome(optimum, "optimum")
    code = "".join(map(str, bits))
    # the median reach duration, rounded to whole control periods so the samples are exactly 1/rate apart
    _check_duration_rate(recorded.reach_duration, rate)
    duration = round(recorded.reach_duration * float(rate)) / float(rate)
    decoded = decode_outcome(bits, recorded.trajectories, recorded.ranks, rule=rule, margin=margin,
                             duration=duration, rate=rate, timing=timing)
    array, _ = check_trajectory_set(recorded.trajectories, recorded.ranks, recorded.names)
    knn = knn_baseline(array, k=k)
    _, nearest = _knn_neighbours(array, array[:, -1].mean(axis=0), k)
    best = int(np.argmin(recorded.ranks))
    straight = minimum_jerk(np.zeros(3), decoded.points[-1], duration, rate)
    paths_out = {name: smooth_path(t, duration=float(d), rate=rate, timing=timing)
                 for name, t, d in zip(recorded.names, array, recorded.durations)}
    paths_out["optimum"] = decoded.path
    paths_out["knn"] = smooth_path(knn, duration=duration, rate=rate, timing=timing)
    paths_out["minimum jerk"] = straight
    return PlanStudy(code, decoded, recorded, knn, tuple(recorded.names[i] for i in nearest),
                     recorded.names[best], straight, paths_out, int(k))


# --- Human -> robot mapping and replay ---------------------------------------------------------------

#: KR210 home configuration of the replay, rad: shoulder forward 34°, forearm at right angles to the
#: upper arm, wrist bent 69° (far from the wrist singularity q5 = 0 and the stretched elbow); the
#: gripper is then at (2.19, 0, 0.60) m, low in front of the robot, with room forward and up.
KR210_HOME = np.array([0.0, 0.6, 0.0, 0.0, 1.2, 0.0])


@dataclass(frozen=True)
class RobotPath:
    """A wrist path placed in a robot's workspace.

    Attributes
    ----------
    t : numpy.ndarray, shape (M,)
        s.
    poses : numpy.ndarray, shape (M, 4, 4)
        Target end-effector poses in the robot base frame (m).
    scale : float
    home : numpy.ndarray, shape (nq,)
        Configuration whose end-effector pose anchors the path (its position is
        the anchor point's, its orientation the constant tool orientation).
    dh_table : DHTable
    """

    t: np.ndarray
    poses: np.ndarray
    scale: float
    home: np.ndarray
    dh_table: DHTable = field(default=KR210)

    @property
    def positions(self) -> np.ndarray:
        """Target positions, shape (M, 3), m."""
        return self.poses[:, :3, 3]


def map_to_robot(path: SmoothPath, dh_table: DHTable = KR210, scale: float = 2.0, home=None,
                 rotation=ARM_FROM_KINECT, anchor: str = "centre") -> RobotPath:
    """Scale and place a D0-relative wrist path in a robot's workspace, orientation held constant.

    ``p(t) = p_home + scale * rotation @ (d(t) - d_anchor)``, ``R(t) = R_home``,
    where ``(R_home, p_home)`` is the end-effector pose at ``home`` and
    ``d_anchor`` the midpoint of start and target (``anchor="centre"``, so the
    motion stays around the well-conditioned home pose) or the start
    (``anchor="start"``).

    Parameters
    ----------
    path : SmoothPath
        Wrist path (m, D0-relative, Kinect axes).
    dh_table : DHTable, optional
        The robot (default :data:`~cpnet_lab.arm.kinematics.KR210`).
    scale : float, optional
        Positive scale factor of the human path.
    home : array_like, shape (nq,), optional
        Default :data:`KR210_HOME` for the KR210, mid-range otherwise.
    rotation : array_like, shape (3, 3), optional
        Kinect axes to robot base axes (default: the robot faces the way the subject faces).
    anchor : {"centre", "start"}, optional
        Which point of the human path is placed at the home position.

    Returns
    -------
    RobotPath
    """
    if anchor not in ("centre", "start"):
        raise PlanningError(f"anchor must be 'centre' or 'start', got {anchor!r}")
    if not isinstance(path, SmoothPath):
        raise PlanningError(f"map_to_robot needs a SmoothPath, got {type(path).__name__}")
    if isinstance(scale, bool) or not isinstance(scale, (int, float, np.floating)) or not np.isfinite(scale) \
            or scale <= 0:
        raise PlanningError(f"scale must be a positive number, got {scale!r}")
    if home is None:
        home = KR210_HOME if dh_table is KR210 else 0.5 * (dh_table.lower + dh_table.upper)
    home = np.array(home, dtype=float)
    pose_home = forward_kinematics(dh_table, home, enforce_limits=True).end_effector
    rotation = np.asarray(rotation, dtype=float)
    if rotation.shape != (3, 3) or np.abs(rotation.T @ rotation - np.eye(3)).max() > 1e-9:
        raise PlanningError("rotation must be a 3x3 rotation matrix")
    origin = path.position[0] if anchor == "start" else 0.5 * (path.position[0] + path.position[-1])
    offsets = path.position - origin
    poses = np.repeat(pose_home[None], len(path.t), axis=0)
    poses[:, :3, 3] = pose_home[:3, 3] + float(scale) * offsets @ rotation.T
    return RobotPath(path.t.copy(), poses, float(scale), home, dh_table)


@dataclass(frozen=True)
class Replay:
    """Joint-space replay of a path at the control rate.

    Attributes
    ----------
    t : numpy.ndarray, shape (M,)
        s.
    q, qd : numpy.ndarray, shape (M, nq)
        Joint angles (rad) and velocities (rad/s, central differences).
    targets : numpy.ndarray, shape (M, 3)
        Commanded end-effector positions, m.
    tracking_error : numpy.ndarray, shape (M,)
        Distance between commanded and reached (forward kinematics) positions, m.
    orientation_error : numpy.ndarray, shape (M,)
        rad, NaN for position-only replays.
    manipulability : numpy.ndarray, shape (M,)
        Yoshikawa manipulability along the path (full Jacobian for full-pose
        replays, translational part for position-only).
    velocity_ratio : numpy.ndarray, shape (nq,)
        Peak |qd| over each joint's speed limit (NaN when no finite limit is defined).
    ik : IKResult
    dh_table : DHTable
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    targets: np.ndarray
    tracking_error: np.ndarray
    orientation_error: np.ndarray
    manipulability: np.ndarray
    velocity_ratio: np.ndarray
    ik: IKResult
    dh_table: DHTable

    @property
    def rate(self) -> float:
        """Control rate, Hz."""
        return float((len(self.t) - 1) / (self.t[-1] - self.t[0]))

    def summary(self) -> dict:
        """``converged`` (fraction), ``max_tracking_error`` (m), ``min_manipulability``,
        ``max_velocity_ratio`` (NaN when no joint has a finite speed limit; ``velocity_limits`` then
        says "no limit defined"), ``rate`` (Hz), ``duration`` (s)."""
        limited = np.isfinite(self.velocity_ratio)
        return {
            "arm": self.dh_table.name,
            "waypoints": int(len(self.t)),
            "rate": self.rate,
            "duration": float(self.t[-1] - self.t[0]),
            "converged": float(np.mean(self.ik.converged)),
            "max_tracking_error": float(self.tracking_error.max()),
            "max_orientation_error": (float(np.nanmax(self.orientation_error))
                                      if not np.all(np.isnan(self.orientation_error)) else float("nan")),
            "min_manipulability": float(self.manipulability.min()),
            "max_velocity_ratio": float(self.velocity_ratio[limited].max()) if limited.any() else float("nan"),
            "velocity_limits": ("no limit defined" if not limited.any() else
                                "all joints" if limited.all() else f"{int(limited.sum())} joints"),
        }


def replay(path, dh_table: DHTable | None = None, q0=None, rotation=ARM_FROM_KINECT, **ik_options) -> Replay:
    """Solve the IK of a path at its sampling (control) rate.

    Parameters
    ----------
    path : RobotPath or SmoothPath
        A :class:`RobotPath` is replayed in full pose on its robot; a
        :class:`SmoothPath` (D0-relative wrist path) by wrist position on the
        human arm (placed by :func:`cpnet_lab.planning.metrics.to_arm_frame`).
    dh_table : DHTable, optional
        For a SmoothPath: the arm, default :data:`~cpnet_lab.arm.kinematics.HUMAN_ARM`.
    q0 : array_like, shape (nq,), optional
        Start configuration (default the RobotPath's ``home``; for the arm,
        the rest pose q = 0 — the hanging arm whose wrist is D0).
    rotation : array_like, shape (3, 3), optional
        For a SmoothPath, see :func:`cpnet_lab.planning.metrics.to_arm_frame`.
    **ik_options
        Passed to :func:`cpnet_lab.arm.kinematics.solve_ik`.  ``restarts``
        defaults to 0 here: a random restart may land on another IK branch,
        and a joint trajectory that jumps between 1 ms samples is no control
        order; a waypoint the warm-started solve misses is reported in
        ``ik.converged`` (and ``tracking_error``) instead.

    Notes
    -----
    The human arm starts at a singularity: at rest the elbow is straight
    (q3 = 0, its limit), so the wrist cannot move along the arm and the
    first few milliseconds of a reach that starts by lifting the wrist are
    tracked to about 1e-7 m rather than ``tol``.

    Returns
    -------
    Replay
    """
    if isinstance(path, RobotPath):
        table = path.dh_table
        targets = path.poses
        q0 = path.home if q0 is None else q0
        part = "full"
    elif isinstance(path, SmoothPath):
        table = HUMAN_ARM if dh_table is None else dh_table
        targets = to_arm_frame(path.position, table, rotation)
        q0 = np.clip(np.zeros(table.nq), table.lower, table.upper) if q0 is None else q0
        part = "position"
    else:
        raise PlanningError(f"replay needs a RobotPath or a SmoothPath, got {type(path).__name__}")
    ik_options.setdefault("restarts", 0)
    result = solve_ik(build_model(table), targets, q0=q0, **ik_options)
    t = path.t
    qd = np.gradient(result.q, t, axis=0)
    reached = forward_kinematics(table, result.q).position
    commanded = targets[:, :3, 3] if targets.ndim == 3 else targets
    limits = table.velocity_limits
    finite = np.isfinite(limits)
    ratio = np.full(table.nq, np.nan)
    ratio[finite] = np.abs(qd).max(axis=0)[finite] / limits[finite]
    return Replay(t.copy(), result.q, qd, commanded.copy(), np.linalg.norm(reached - commanded, axis=1),
                  result.orientation_error, manipulability(table, result.q, part=part), ratio, result, table)


def joint_trajectory_frame(run: Replay):
    """The replay as a table: ``t`` (s), joint angles ``q1..`` (rad), velocities ``qd1..`` (rad/s),
    commanded position ``x, y, z`` (m) and ``tracking_error`` (m)."""
    import pandas as pd

    names = run.dh_table.joint_names
    data = {"t": run.t}
    data.update({name: run.q[:, j] for j, name in enumerate(names)})
    data.update({f"{name}d": run.qd[:, j] for j, name in enumerate(names)})
    data.update({"x": run.targets[:, 0], "y": run.targets[:, 1], "z": run.targets[:, 2],
                 "tracking_error": run.tracking_error})
    return pd.DataFrame(data)


def save_joint_trajectory(run: Replay, name: str):
    """Write :func:`joint_trajectory_frame` to ``data/derived/<name>.csv`` (9 significant digits).

    Returns
    -------
    pathlib.Path
    """
    import re

    if not isinstance(name, str) or not re.match(r"^[A-Za-z0-9][A-Za-z0-9_\-]*$", name):
        raise PlanningError(f"file name {name!r} must be letters, digits, '_' or '-' (no path, no extension)")
    target = paths.ensure_dir(paths.derived_dir()) / f"{name}.csv"
    joint_trajectory_frame(run).to_csv(target, index=False, float_format="%.9g", lineterminator="\n")
    return target


# --- Figures ----------------------------------------------------------------------------------------

def plot_fig7(decoded: DecodedPath, trajectories, names: Sequence[str] | None = None, ax=None,
              rotation=ARM_FROM_KINECT):
    """Fig. 7: the optimum as a solid orange line, the recorded trajectories dashed.

    Drawn in 3-D in the subject's frame (x forward, y left, z up, D0 at the
    origin), start and target marked.

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    array, _ = check_trajectory_set(trajectories, names=names)
    names = list(names) if names is not None else [f"T{i + 1}" for i in range(array.shape[0])]
    rotation = np.asarray(rotation, dtype=float)
    if ax is None:
        fig = plt.figure(figsize=(8.0, 5.5))
        ax = fig.add_subplot(111, projection="3d")
        ax.view_init(elev=20, azim=-125)
    # every colour of tab20 but its two oranges, so only the optimum is orange
    palette = [plt.cm.tab20(i) for i in range(20) if i not in (2, 3)]
    for k, (name, traj) in enumerate(zip(names, array)):
        p = traj @ rotation.T
        ax.plot(p[:, 0], p[:, 1], p[:, 2], linestyle="--", linewidth=0.9, marker=".", markersize=3,
                alpha=0.8, color=palette[(2 * k) % len(palette) if len(names) <= 9 else k % len(palette)],
                label=name)
    dense = decoded.path.position @ rotation.T
    knots = decoded.points @ rotation.T
    ax.plot(dense[:, 0], dense[:, 1], dense[:, 2], color="tab:orange", linewidth=2.6,
            label="optimum " + "".join(map(str, decoded.outcome)))
    ax.scatter(knots[1:-1, 0], knots[1:-1, 1], knots[1:-1, 2], color="tab:orange", s=18, depthshade=False)
    ax.scatter(*knots[0], color="k", marker="o", s=40, depthshade=False, label="start (D0)")
    ax.scatter(*knots[-1], color="k", marker="*", s=120, depthshade=False, label="target")
    from matplotlib.ticker import MaxNLocator

    ax.set_xlabel("forward (m)", labelpad=8)
    ax.set_ylabel("left (m)", labelpad=8)
    ax.zaxis.set_rotate_label(False)     # else mplot3d turns "up (m)" upside down at this view
    ax.set_zlabel("up (m)", rotation=90, labelpad=6)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(nbins=4))
    ax.tick_params(labelsize=7)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7)
    ax.figure.subplots_adjust(left=0.0, right=0.78)
    return ax


def plot_joint_trajectories(runs: Sequence[Replay], fig=None):
    """Joint angles (top row) and velocities (bottom row, with ± speed limits) of replays.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    runs = list(runs)
    if not runs:
        raise PlanningError("plot_joint_trajectories needs at least one replay")
    fig = fig or plt.figure(figsize=(5.0 * len(runs), 6.0))
    axes = fig.subplots(2, len(runs), squeeze=False, sharex="col")
    for col, run in enumerate(runs):
        for j, name in enumerate(run.dh_table.joint_names):
            axes[0, col].plot(run.t, np.degrees(run.q[:, j]), label=name)
            line, = axes[1, col].plot(run.t, np.degrees(run.qd[:, j]), label=name)
            limit = run.dh_table.velocity_limits[j]
            if np.isfinite(limit) and np.abs(run.qd[:, j]).max() > 0.5 * limit:
                axes[1, col].axhline(np.degrees(limit), color=line.get_color(), linestyle=":", linewidth=0.8)
        axes[0, col].set_title(f"{run.dh_table.name}: replay at {run.rate:.0f} Hz")
        axes[0, col].set_ylabel("joint angle (deg)")
        axes[1, col].set_ylabel("joint velocity (deg/s)")
        axes[1, col].set_xlabel("t (s)")
        axes[0, col].legend(fontsize=7, ncol=3)
        axes[0, col].grid(alpha=0.3)
        axes[1, col].grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_metrics(table, columns=("dimensionless_jerk", "peak_to_mean_speed", "path_length",
                                 "max_deviation_from_minimum_jerk", "joint_travel"),
                 highlight: Sequence[str] = (), fig=None):
    """Bar charts of selected :func:`metrics_table` columns, reference values dotted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from cpnet_lab.planning.metrics import MINIMUM_JERK_DIMENSIONLESS_JERK, MINIMUM_JERK_PEAK_TO_MEAN

    columns = [c for c in columns if c in table.columns]
    if not columns:
        raise PlanningError("plot_metrics: none of the requested columns is in the table")
    fig = fig or plt.figure(figsize=(3.2 * len(columns), 3.8))
    axes = fig.subplots(1, len(columns), squeeze=False)[0]
    names = list(table.index)
    highlight = [n for n in highlight if n in names]
    # one colour per highlighted path; orange only for "optimum", as in Fig. 7
    others = iter(c for c in ("tab:blue", "tab:green", "tab:purple", "tab:red", "tab:brown", "tab:pink",
                              "tab:olive", "tab:cyan"))
    highlight_colour = {n: ("tab:orange" if n == "optimum" else next(others)) for n in highlight}
    colours = [highlight_colour.get(n, "0.6") for n in names]
    references = {"dimensionless_jerk": MINIMUM_JERK_DIMENSIONLESS_JERK,
                  "peak_to_mean_speed": MINIMUM_JERK_PEAK_TO_MEAN}
    for ax, column in zip(axes, columns):
        ax.barh(names, table[column].to_numpy(), color=colours)
        if column in references:
            ax.axvline(references[column], color="k", linestyle=":", linewidth=1, label="minimum jerk")
            ax.legend(fontsize=7)
        ax.set_title(column.replace("_", " "), fontsize=9)
        ax.invert_yaxis()
        ax.tick_params(labelsize=7)
    if highlight:
        from matplotlib.patches import Patch

        handles = [Patch(color=highlight_colour[n], label=n) for n in highlight] + [Patch(color="0.6", label="other")]
        fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
        fig.tight_layout(rect=(0, 0.07, 1, 1))
    else:
        fig.tight_layout()
    return fig


def plot_tracking_error(runs: Sequence[Replay], fig=None):
    """Tracking error (commanded vs reached position, m, log scale) and manipulability along replays.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    runs = list(runs)
    if not runs:
        raise PlanningError("plot_tracking_error needs at least one replay")
    fig = fig or plt.figure(figsize=(9.0, 3.6))
    left, right = fig.subplots(1, 2)
    for run in runs:
        left.semilogy(run.t, np.maximum(run.tracking_error, 1e-16), label=run.dh_table.name, linewidth=1)
        right.plot(run.t, run.manipulability / run.manipulability.max(), label=run.dh_table.name)
    left.set_xlabel("t (s)")
    left.set_ylabel("tracking error (m)")
    left.set_title("commanded vs reached position", fontsize=9)
    right.set_xlabel("t (s)")
    right.set_ylabel("manipulability / its maximum")
    right.set_title("distance from singularity", fontsize=9)
    right.set_ylim(0.0, 1.05)
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def replay_animation(runs: Sequence[Replay], frames: int = 60, fig=None):
    """3-D animation of replays side by side: stick arm, commanded path, traced path.

    Parameters
    ----------
    runs : sequence of Replay
    frames : int, optional
        Frames, sampled evenly over the reach.

    Returns
    -------
    matplotlib.animation.FuncAnimation
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    runs = list(runs)
    if not runs or not isinstance(frames, (int, np.integer)) or frames < 2:
        raise PlanningError("replay_animation needs at least one replay and frames >= 2")
    fig = fig or plt.figure(figsize=(4.5 * len(runs), 4.5))
    artists = []
    for col, run in enumerate(runs):
        ax = fig.add_subplot(1, len(runs), col + 1, projection="3d")
        ax.view_init(elev=20, azim=-135)
        joints = forward_kinematics(run.dh_table, run.q).joint_positions      # (M, nq + 2, 3)
        every = np.concatenate([joints.reshape(-1, 3), run.targets])
        centre = (every.max(axis=0) + every.min(axis=0)) / 2
        half = np.ptp(every, axis=0).max() / 2 * 1.05
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(centre[2] - half, centre[2] + half)
        ax.set_box_aspect((1, 1, 1))
        ax.plot(*run.targets.T, color="tab:orange", linewidth=1.2, linestyle="--", label="commanded")
        arm, = ax.plot([], [], [], color="0.25", linewidth=3, marker="o", markersize=3)
        trace, = ax.plot([], [], [], color="tab:blue", linewidth=1.5, label="end effector")
        ax.set_title(run.dh_table.name, fontsize=9)
        ax.legend(fontsize=7, loc="upper left")
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
        artists.append((run, joints, arm, trace))
    index = np.linspace(0, len(runs[0].t) - 1, int(frames)).round().astype(int)

    def update(frame):
        out = []
        for run, joints, arm, trace in artists:
            k = min(index[frame], len(run.t) - 1)
            arm.set_data_3d(joints[k, :, 0], joints[k, :, 1], joints[k, :, 2])
            tip = joints[: k + 1, -1]
            trace.set_data_3d(tip[:, 0], tip[:, 1], tip[:, 2])
            out += [arm, trace]
        return out

    return FuncAnimation(fig, update, frames=len(index), interval=50, blit=False)
