"""How robust is §4's result? Fig. 6, Table 2 and the optimum under fresh subjects.

Draw many subjects from the data set's model (:data:`cpnet_lab.reproduction.SUBJECT`,
Bradley-Terry over the human-likeness of the ten recorded reaches): each gives
fresh judgments of the same ten reaches.  For each subject:

* the literal Alg. 2 + Alg. 3 (:func:`cpnet_lab.reproduction.reproduction_window`,
  the learner's own code, cycle step included) — on which (alpha1, alpha2)
  does it learn exactly Fig. 6, Table 2 and ``000001111``?
* the consistency learner (:func:`cpnet_lab.learning.consistency.learn_consistent_cpnet`,
  in-degree at most 3, the in-degree of Fig. 6's P6) — does it learn Fig. 6's
  structure, Table 2's printed preferences and the optimum, per tolerance?

Table 1's and Fig. 4's printed comparisons are not imposed on the fresh
subjects; :attr:`RobustnessStudy.orders_share` says how often they hold.

Examples
--------
>>> from cpnet_lab.validation.robustness import robustness_study
>>> study = robustness_study(n_subjects=5, seed=1, grid_step=0.25)
>>> study.frequency.shape, len(study.consistency)
((5, 5), 4)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cpnet_lab.errors import InputError
from cpnet_lab.learning import EvidenceCounts, PreferenceDatabase
from cpnet_lab.rng import make_rng

__all__ = ["MAX_SUBJECTS", "RobustnessStudy", "robustness_study", "TOLERANCES"]

#: Budget of one study, subjects.
MAX_SUBJECTS = 20_000
#: Tolerances of the consistency learner in the study.
TOLERANCES = (0.0, 0.1, 0.2, 0.3)


@dataclass
class RobustnessStudy:
    """Result of :func:`robustness_study`.

    Attributes
    ----------
    n_subjects : int
    alpha1, alpha2 : numpy.ndarray
        Grid of the literal learner's thresholds.
    frequency : numpy.ndarray, shape (len(alpha1), len(alpha2))
        Share of subjects on whose judgments the literal learner gives Fig. 6,
        Table 2 and the optimum at that point.
    any_window : float
        Share of subjects with a non-empty exact window anywhere.
    structure_frequency : numpy.ndarray, shape (len(alpha1), len(alpha2))
        Share of subjects on whose judgments Alg. 2 gives Fig. 6's structure there.
    table2_share : float
        Share of subjects for which Alg. 3 on Fig. 6's parents gives Table 2 and the optimum.
    mean_mismatches : numpy.ndarray, shape (len(alpha1), len(alpha2))
        Mean over subjects of the edges in which Alg. 2's structure differs from Fig. 6 there.
    edge_mismatches : numpy.ndarray of int, shape (n_subjects,)
        Per subject, the fewest edges by which Alg. 2's structure misses Fig. 6 at any (alpha1, alpha2).
    window_areas : numpy.ndarray, shape (n_subjects,)
    orders_share : float
        Share of subjects whose judgments respect Table 1 and Fig. 4.
    consistency : pandas.DataFrame
        Per tolerance: shares of subjects for which the consistency learner gives
        Fig. 6's structure, Table 2's preferences, the optimum, and all three.
    shipped : tuple of (float, float)
        The data set's recommended (alpha1, alpha2).
    noise_scale : float
        The subjects' Bradley-Terry noise scale, mm of human-likeness.
    """

    n_subjects: int
    alpha1: np.ndarray
    alpha2: np.ndarray
    frequency: np.ndarray
    any_window: float
    structure_frequency: np.ndarray
    table2_share: float
    mean_mismatches: np.ndarray
    edge_mismatches: np.ndarray
    window_areas: np.ndarray
    orders_share: float
    consistency: object
    shipped: tuple
    noise_scale: float

    def table(self, alpha1_values=(0.0, 0.2, 0.4), alpha2_values=(0.6, 0.65, 0.7, 0.75, 0.8)):
        """The frequency at a few grid points, as a DataFrame (rows alpha1, columns alpha2)."""
        import pandas as pd

        rows = [int(np.argmin(np.abs(self.alpha1 - a))) for a in alpha1_values]
        cols = [int(np.argmin(np.abs(self.alpha2 - a))) for a in alpha2_values]
        frame = pd.DataFrame(self.frequency[np.ix_(rows, cols)], index=[f"α1 = {self.alpha1[r]:g}" for r in rows],
                             columns=[f"α2 = {self.alpha2[c]:g}" for c in cols])
        return frame


def _consistency_hits(db: PreferenceDatabase, tolerance: float):
    from cpnet_lab.reproduction import FIG6_PARENTS, PAPER_OPTIMUM, TABLE2_ROWS
    from cpnet_lab.learning.consistency import learn_consistent_cpnet

    net = learn_consistent_cpnet(db, max_parents=3, tolerance=tolerance,
                                 as_cpnet=False)
    want = {(p, c) for c, ps in FIG6_PARENTS.items() for p in ps}
    structure = net.named_edges() == want
    optimum = "".join(str(int(v)) for v in net.optimum()[0]) == PAPER_OPTIMUM
    context = np.array([[int(c) for c in PAPER_OPTIMUM]])
    names = list(db.attributes)
    table2 = structure and all(int(net.preferred(context, names.index(v))[0]) == value
                               for v, _, value in TABLE2_ROWS)
    return structure, table2, optimum


def robustness_study(n_subjects: int = 1000, seed: int = 0, grid_step: float = 0.02,
                     source: str = "auto", tolerances=TOLERANCES,
                     noise_scale: float | None = None) -> RobustnessStudy:
    """Draw subjects from the data set's model and count how often §4's result is learned.

    Parameters
    ----------
    n_subjects : int
        Subjects drawn (fresh judgment noise, the same ten recorded reaches).
    seed : int
        Seed of :func:`cpnet_lab.rng.make_rng`.
    grid_step : float
        Step of the (alpha1, alpha2) grid in [0, 1].
    source : {"auto", "raw", "simulated"}
        Where the recordings (and so the human-likeness scores) come from.
    tolerances : sequence of float
        Tolerances of the consistency learner.
    noise_scale : float, optional
        Noise of the simulated subjects, mm of human-likeness (a positive
        number); default the data set's subject,
        ``cpnet_lab.reproduction.SUBJECT.scale``.

    Returns
    -------
    RobustnessStudy
    """
    import pandas as pd

    from cpnet_lab.reproduction import (ALPHA1, ALPHA2, SUBJECT, Subject, human_likeness, orders_hold,
                                        recorded_trajectories)
    from cpnet_lab.reproduction.feasibility import learner_windows

    if isinstance(n_subjects, bool) or not isinstance(n_subjects, (int, np.integer)) or \
            not 1 <= n_subjects <= MAX_SUBJECTS:
        raise InputError(f"n_subjects must be an integer in [1, {MAX_SUBJECTS}] (about 0.1 s each), "
                         f"got {n_subjects!r}")
    if isinstance(grid_step, bool) or not isinstance(grid_step, (int, float)) or not 0.001 <= grid_step <= 0.5:
        raise InputError(f"grid_step must be a number in [0.001, 0.5], got {grid_step!r}")
    if noise_scale is not None and (isinstance(noise_scale, bool) or not isinstance(noise_scale, (int, float))
                                    or not np.isfinite(noise_scale) or noise_scale <= 0):
        raise InputError(f"noise_scale must be a positive finite number of mm (or None), got {noise_scale!r}")
    subject = SUBJECT if noise_scale is None else Subject(noise_scale)
    recorded = recorded_trajectories(source)
    codes = list(recorded.patterns)
    h = np.array([human_likeness(t) for t in recorded.trajectories])
    first = subject.judge(h, make_rng(seed), draws=n_subjects)
    i, j = np.triu_indices(len(codes), 1)
    grid = np.round(np.arange(0.0, 1.0 + grid_step / 2, grid_step), 6)
    counts = np.zeros((len(grid), len(grid)))
    structure_counts = np.zeros((len(grid), len(grid)))
    mismatch_sum = np.zeros((len(grid), len(grid)))
    table2_ok = 0
    areas = np.zeros(n_subjects)
    mismatches = np.zeros(n_subjects, dtype=int)
    orders_ok = 0
    hits = np.zeros((len(tolerances), 3))
    for s in range(n_subjects):
        better = np.where(first[s], i, j)
        worse = np.where(first[s], j, i)
        db = PreferenceDatabase([codes[b] for b in better], [codes[w] for w in worse])
        orders_ok += not orders_hold(db)
        window, structure, table2 = learner_windows(EvidenceCounts(db))
        areas[s] = window.area
        _add(counts, grid, window)
        mismatches[s] = structure.fewest_edge_mismatches
        for a1_low, a1_high, a2_low, a2_high, value in structure.cell_mismatches:
            mismatch_sum[np.ix_(_within(grid, a1_low, a1_high), _within(grid, a2_low, a2_high))] += value
        _add(structure_counts, grid, structure)
        table2_ok += table2
        for k, tolerance in enumerate(tolerances):
            hits[k] += _consistency_hits(db, tolerance)
    consistency = pd.DataFrame(hits / n_subjects, columns=["Fig. 6", "Table 2", "optimum"],
                               index=pd.Index(list(tolerances), name="tolerance"))
    consistency["all three"] = consistency[["Fig. 6", "Table 2"]].min(axis=1)
    return RobustnessStudy(n_subjects, grid, grid, counts / n_subjects, float(np.mean(areas > 0)),
                           structure_counts / n_subjects, table2_ok / n_subjects, mismatch_sum / n_subjects,
                           mismatches, areas,
                           orders_ok / n_subjects, consistency, (ALPHA1, ALPHA2), float(subject.scale))


def _within(grid: np.ndarray, low, high) -> np.ndarray:
    """Grid points in the cell [low, high), the top cell closed at 1."""
    return (grid >= float(low)) & ((grid < float(high)) | ((float(high) == 1.0) & (grid == 1.0)))


def _add(counts: np.ndarray, grid: np.ndarray, window) -> None:
    for a1_low, a1_high, a2_low, a2_high in window.rectangles:
        counts[np.ix_(_within(grid, a1_low, a1_high), _within(grid, a2_low, a2_high))] += 1


