"""The §4 data set in one place: published targets, the reconstruction, its subject and search.

A facade over :mod:`~cpnet_lab.reproduction.published` (what the paper
prints), :mod:`~cpnet_lab.reproduction.reconstruction` (the ten reaches and
45 judgments), :mod:`~cpnet_lab.reproduction.subject` (the synthetic judge),
:mod:`~cpnet_lab.reproduction.feasibility` (does the learner reproduce the
paper, and where) and :mod:`~cpnet_lab.reproduction.search` (how the data set
was found).  Its :data:`ERRATA` record what the reconstruction is and what it
achieves; every number in them is checked by ``tests/test_dataset.py``.

Examples
--------
>>> from cpnet_lab.reproduction import dataset
>>> dataset.check_reproduction(dataset.database(), dataset.ALPHA1, dataset.ALPHA2).ok
True
"""

from __future__ import annotations

from dataclasses import dataclass

from cpnet_lab.errata import Erratum
from cpnet_lab.reproduction.feasibility import (
    Check, Distance, Window, check_learned, check_reproduction, reproduction_distance, reproduction_window,
)
from cpnet_lab.reproduction.published import (
    FIG4, FIG4_ORDER, FIG6_PARENTS, PAPER_OPTIMUM, REQUIRED_ORDERS, TABLE1_OUTCOMES, TABLE1_PAIRS,
    TABLE2_ROWS, orders_hold,
)
from cpnet_lab.reproduction.reconstruction import (
    ALPHA1, ALPHA2, JUDGMENTS, KINDS, NAMES, OUTCOMES, RANKING_ALPHA1, RANKING_ALPHA2, RANKING_NAMES,
    RANKING_OUTCOMES, RANKING_SCORES, RAW_JUDGMENTS_FILE, RAW_SCORES_FILE, RAW_SET, SCORES, SEARCH_SEED,
    SEEDS, SUBJECT, database, raw_recordings, stored, wins,
)
from cpnet_lab.reproduction.search import TARGETS, SearchResult, search_dataset
from cpnet_lab.reproduction.subject import Subject, human_likeness, summarise

__all__ = ["TABLE1_OUTCOMES", "TABLE1_PAIRS", "FIG4", "FIG4_ORDER", "FIG6_PARENTS", "TABLE2_ROWS",
           "PAPER_OPTIMUM", "REQUIRED_ORDERS", "orders_hold", "OUTCOMES", "NAMES", "JUDGMENTS", "SCORES",
           "SEEDS", "ALPHA1", "ALPHA2", "SEARCH_SEED", "SUBJECT", "KINDS", "RANKING_OUTCOMES",
           "RANKING_NAMES", "RANKING_SCORES", "RANKING_ALPHA1", "RANKING_ALPHA2", "stored", "database",
           "wins", "RAW_SET", "RAW_SCORES_FILE", "RAW_JUDGMENTS_FILE", "raw_recordings", "Check",
           "check_reproduction", "check_learned", "Window", "Distance", "reproduction_window",
           "reproduction_distance", "TARGETS", "SearchResult", "search_dataset", "Subject",
           "human_likeness", "summarise", "SubjectTargets", "subject_targets", "ERRATA"]


@dataclass
class SubjectTargets:
    """The three targets of the judged data set, computed from the recordings.

    Attributes
    ----------
    summary : JudgmentSummary
        Optimum wins, agreement, log-likelihood, its percentile, Kendall tau.
    frame : pandas.DataFrame
        One row per trajectory: code, human-likeness (mm), wins.
    fitted_scale : float
        Maximum-likelihood noise scale of the judgments, mm.
    source : str
        Where the trajectories came from (``"raw"`` or ``"simulated"``).
    """

    summary: object
    frame: object
    fitted_scale: float
    source: str

    def table(self):
        """The targets as a DataFrame: value, target, met."""
        import pandas as pd

        s = self.summary
        return pd.DataFrame({
            "value": [s.optimum_wins, round(s.agreement, 4), round(s.percentile, 1)],
            "target": [f">= {TARGETS['optimum_wins']} of 9", f">= {TARGETS['agreement']:.0%}",
                       f">= {TARGETS['percentile']:g}th percentile"],
            "met": [s.optimum_wins >= TARGETS["optimum_wins"], s.agreement >= TARGETS["agreement"],
                    s.percentile >= TARGETS["percentile"]],
        }, index=["optimum wins", "agreement with human-likeness", "log-likelihood percentile"])


def subject_targets(source: str = "auto", directory=None, draws: int = 2000, seed: int = 0) -> SubjectTargets:
    """Human-likeness of each recording and the three targets of the judgments.

    Parameters
    ----------
    source : {"auto", "raw", "simulated"}
        Where the recordings come from (:func:`cpnet_lab.reproduction.sources.recorded_trajectories`).
    directory : path, optional
    draws, seed : int
        Simulated subjects for the log-likelihood percentile.

    Returns
    -------
    SubjectTargets
    """
    import numpy as np
    import pandas as pd

    from cpnet_lab.reproduction.sources import load_data, recorded_trajectories

    recorded = recorded_trajectories(source, directory)
    data = load_data(recorded.source, directory) if recorded.source == "raw" else load_data("dataset")
    h = np.array([human_likeness(t) for t in recorded.trajectories])
    index = {n: k for k, n in enumerate(recorded.names)}
    judgments = [(index[b], index[w]) for b, w in data.judgments]
    summary = summarise(SUBJECT, h, judgments, recorded.patterns.index(PAPER_OPTIMUM), draws, seed)
    wins_of = np.bincount([b for b, _ in judgments], minlength=len(h))
    frame = pd.DataFrame({"code": list(recorded.patterns), "human-likeness (mm)": np.round(h, 2),
                          "wins": wins_of}, index=pd.Index(recorded.names, name="trajectory"))
    return SubjectTargets(summary, frame, SUBJECT.fit(h, judgments).scale, recorded.source)

ERRATA = (
    Erratum(
        key="dataset-reconstructed",
        where="§4 ('We collected 10 trajectories ... 45 comparisons')",
        kind="reconstruction",
        paper="The 10 trajectories, the subject's 45 comparisons and the thresholds α1, α2 are not "
              "published; the paper says only that the trajectories were arranged by score.",
        ours="Ten synthetic reaches (data/raw/learn10_*.json) judged pairwise by a documented synthetic "
             "subject (reproduction.subject: Bradley-Terry over each recording's human-likeness, the "
             "negated RMS deviation from the minimum-jerk reach to the same target, Flash & Hogan 1985; "
             "noise scale 15 mm). A seeded search (scripts/search_dataset.py, seed 0, about 30 s; it starts "
             "from an exact ranking-based set found by an independent review, search.START) chose "
             "the codes and the judgments so that the literal Alg. 2 + Alg. 3 (cycle step included) give "
             "Fig. 6, Table 2 and 000001111 for α1 in [0, 8/15) and α2 in [2/3, 3/4) (area 0.0444), with "
             "Table 1's and Fig. 4's comparisons. Targets: the optimum wins 7 of its 9 comparisons; "
             "34 of the 45 judgments (76%) agree with the human-likeness order; their log-likelihood "
             "-24.25 is at percentile 49 of 2,000 subjects simulated from the same model (Kendall tau "
             "between wins and human-likeness 0.49; the maximum-likelihood noise scale of the judgments "
             "is 14.8 mm).",
        why="Pairwise judgments with ordinary noise are the natural reading of '45 comparison data'; a "
            "subject computed from the recordings makes the data set a model that can be questioned, "
            "and the search is committed so the reconstruction can be rerun.",
    ),
    Erratum(
        key="dataset-ranking-alternative",
        where="§4 ('arranged according to the score')",
        kind="reconstruction",
        paper="The trajectories were 'arranged according to the score'.",
        ours="The earlier reconstruction, one total ranking (scores 10..1), stays available as "
             "database('ranking') / stored('ranking'): it also reproduces Fig. 6, Table 2 and the "
             "optimum, but ranks 000001111 8th of 10, so the optimum wins 2 of its 9 comparisons.",
        why="Kept for comparison: under a total ranking the literal Alg. 3 needs the optimum ranked low "
            "in the sets the earlier search found; pairwise judgments remove that tension.",
    ),
)
