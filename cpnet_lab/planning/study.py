"""The decoded optimum beside the alternatives, and the answers to §4's claims as sentences."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import PlanningError
from cpnet_lab.planning.baselines import knn_baseline, knn_neighbours
from cpnet_lab.planning.decoding import DecodedPath, check_outcome, check_trajectory_set, decode_outcome, hamming
from cpnet_lab.planning.jerk_decoding import DEFAULT_MARGIN, JerkDecoding, decode_minimum_jerk
from cpnet_lab.planning.metrics import (DEFAULT_RATE, MINIMUM_JERK_DIMENSIONLESS_JERK, SmoothPath, _check_duration_rate,
                                        minimum_jerk, smooth_path)
from cpnet_lab.recordings.encoding import encode, encoding_margins
from cpnet_lab.reproduction import RecordedSet

__all__ = ["JERK_RATIO_LIMIT", "PlanStudy", "plan_study", "ERRATA"]

#: Largest dimensionless jerk of a human-like plan, as a multiple of the minimum-jerk value sqrt(360).
JERK_RATIO_LIMIT = Fraction(13, 10)


@dataclass(frozen=True)
class PlanStudy:
    """The decoded optimum beside what the alternatives give, on one recorded set (§1, §4 claims).

    Attributes
    ----------
    optimum : str
        The CP-net optimum, 9 digits.
    smoothest : JerkDecoding
        The minimum-jerk reach with the optimum's code (:func:`decode_minimum_jerk`), to the
        decoded target over the median reach duration: the plan of Fig. 7.
    decoded : DecodedPath
        The rank-weighted decoding from ``recorded`` (:func:`decode_outcome`), the data-driven
        alternative.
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
        Every recording (by name, its own duration), ``"optimum"`` (the minimum-jerk decoding),
        ``"rank-weighted"``, ``"knn"`` and ``"minimum jerk"`` (the straight reach) — the input of
        :func:`cpnet_lab.planning.metrics.metrics_table`.
    k : int
    """

    optimum: str
    smoothest: JerkDecoding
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
            "CP-net optimum (minimum-jerk decoding)": self.smoothest.points,
            "CP-net optimum (rank-weighted decoding)": self.decoded.points,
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
        opt, _, knn, best, straight = (claims.loc[r] for r in claims.index)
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

    def human_likeness(self, table):
        """The human-likeness checks of the decoded optimum, from a :func:`metrics_table` of :attr:`paths`.

        Returns
        -------
        pandas.DataFrame
            One row per check (``one speed peak``, ``dimensionless jerk <= 1.3 x minimum jerk``,
            ``code margin >= margin``): ``value``, ``limit`` and ``holds`` (bool).
        """
        import pandas as pd

        row = table.loc["optimum"]
        ratio = row["dimensionless_jerk"] / MINIMUM_JERK_DIMENSIONLESS_JERK
        checks = {
            "speed peaks": (int(row["speed_peaks"]), 1, int(row["speed_peaks"]) == 1),
            "dimensionless jerk / minimum-jerk value": (float(ratio), float(JERK_RATIO_LIMIT),
                                                        Fraction(ratio) <= JERK_RATIO_LIMIT),
            "code margin (m)": (float(row["code_margin"]), self.smoothest.margin,
                                Fraction(float(row["code_margin"])) >= Fraction(self.smoothest.margin)),
        }
        frame = pd.DataFrame.from_dict(checks, orient="index", columns=["value", "limit", "holds"])
        frame.index.name = "check"
        return frame

    def claim_support(self, table) -> list:
        """Sentences saying which §4 claims the metrics support, computed from ``table``.

        Returns
        -------
        list of str
        """
        checks = self.human_likeness(table)
        dj = table["dimensionless_jerk"]
        recordings = list(self.recorded.names)
        smoother = [n for n in recordings if dj[n] < dj["optimum"]]
        peaks = table.loc[recordings, "speed_peaks"].astype(int)
        out = []
        verdict = "supported" if bool(checks["holds"].all()) else "not supported"
        out.append(f"'Human like movement characteristics': {verdict} for the minimum-jerk decoding — "
                   f"{int(checks.loc['speed peaks', 'value'])} speed peak(s), dimensionless jerk "
                   f"{dj['optimum']:.2f} = {checks.loc['dimensionless jerk / minimum-jerk value', 'value']:.3f} × "
                   f"the minimum-jerk value (limit {float(JERK_RATIO_LIMIT):g}), code margin "
                   f"{1000 * checks.loc['code margin (m)', 'value']:.2f} mm.")
        out.append(f"Smoother than the recordings: {len(recordings) - len(smoother)} of {len(recordings)} recordings "
                   f"have a larger dimensionless jerk ({dj[recordings].min():.1f} to {dj[recordings].max():.1f}), "
                   f"{int((peaks == 1).sum())} of {len(recordings)} have a single speed peak; the rank-weighted "
                   f"decoding has {dj['rank-weighted']:.1f} and {int(table.loc['rank-weighted', 'speed_peaks'])} "
                   f"peak(s), the KNN plan {dj['knn']:.1f} and {int(table.loc['knn', 'speed_peaks'])}.")
        out.append("'Efficiency and comfort': not measured by these numbers — smoothness is a model of human "
                   "reaching (Flash & Hogan 1985), comfort only the subject's scores can say; and the smoothness "
                   "comes from the decoding (the minimum-jerk model), not from the CP-net, which fixes only "
                   "which side of the reference each passing point lies on.")
        return out


def plan_study(optimum, recorded: RecordedSet, k: int = 3, *, rule: str = "rank_weighted",
               margin: float = DEFAULT_MARGIN, rate: float = DEFAULT_RATE, timing: str = "minimum_jerk",
               shape_weight: float = 0.0) -> PlanStudy:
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
        Passed to :func:`decode_outcome` (``timing`` also smooths the recordings and the KNN path);
        ``margin`` also to :func:`decode_minimum_jerk`.
    shape_weight : float, optional
        Pull of the minimum-jerk decoding towards the recordings' mean shape (0: none).
    rate : float, optional
        Sampling rate of every path, Hz.

    Returns
    -------
    PlanStudy

    Raises
    ------
    PlanningError
        Bad outcome, empty or malformed set, bad ``k``.

    Examples
    --------
    >>> from cpnet_lab.reproduction import recorded_trajectories
    >>> study = plan_study("000001111", recorded_trajectories("raw"), rate=100.0)
    >>> study.smoothest.status, study.best_name, study.knn_neighbours
    ('optimal', 'T4', ('T8', 'T6', 'T2'))
    >>> list(study.paths)[-4:]
    ['optimum', 'rank-weighted', 'knn', 'minimum jerk']
    """
    if not isinstance(recorded, RecordedSet):
        raise PlanningError(f"plan_study needs a RecordedSet (recorded_trajectories()), got "
                            f"{type(recorded).__name__}")
    bits = check_outcome(optimum, "optimum")
    code = "".join(map(str, bits))
    # the median reach duration, rounded to whole control periods so the samples are exactly 1/rate apart
    median = float(np.median(recorded.durations))
    _check_duration_rate(median, rate)
    duration = round(median * float(rate)) / float(rate)
    decoded = decode_outcome(bits, recorded.trajectories, recorded.ranks, rule=rule, margin=margin,
                             duration=duration, rate=rate, timing=timing)
    array, _ = check_trajectory_set(recorded.trajectories, recorded.ranks, recorded.names)
    smoothest = decode_minimum_jerk(bits, decoded.points[-1], duration, margin=margin, rate=rate,
                                    mean_shape=array.mean(axis=0), shape_weight=shape_weight)
    knn = knn_baseline(array, k=k)
    _, nearest = knn_neighbours(array, array[:, -1].mean(axis=0), k)
    best = int(np.argmin(recorded.ranks))
    straight = minimum_jerk(np.zeros(3), decoded.points[-1], duration, rate)
    paths_out = {name: smooth_path(t, duration=float(d), rate=rate, timing=timing)
                 for name, t, d in zip(recorded.names, array, recorded.durations)}
    paths_out["optimum"] = smoothest.path
    paths_out["rank-weighted"] = decoded.path
    paths_out["knn"] = smooth_path(knn, duration=duration, rate=rate, timing=timing)
    paths_out["minimum jerk"] = straight
    return PlanStudy(code, smoothest, decoded, recorded, knn, tuple(recorded.names[i] for i in nearest),
                     recorded.names[best], straight, paths_out, int(k))


# --- Errata ----------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="planning-recorded-source",
        where="§4 ('We collected 10 trajectories and arranged these trajectories according to the score')",
        kind="reconstruction",
        paper="The 10 scored recordings are not published.",
        ours="recorded_trajectories(source='auto'): data/raw/learn10_scores.csv and the learn10_<name>.json "
             "recordings it lists, each through the default §2.3 chain, when they exist; otherwise the same "
             "recordings generated in memory by cpnet_lab.synthetic.simulate (seeds SIMULATED_SEED + k) and run "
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
)
