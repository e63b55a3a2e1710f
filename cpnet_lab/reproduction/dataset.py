"""The §4 data set in one place: published targets, the reconstruction, its subject and search.

A facade over :mod:`~cpnet_lab.reproduction.published` (what the paper
prints), :mod:`~cpnet_lab.reproduction.reconstruction` (the ten reaches and
45 judgments), :mod:`~cpnet_lab.reproduction.subject` (the synthetic judge),
:mod:`~cpnet_lab.reproduction.feasibility` (does the learner reproduce the
paper, and where), :mod:`~cpnet_lab.reproduction.search` (how the data set
was found) and :mod:`~cpnet_lab.reproduction.targets` (the subject's targets on
the recordings).  Its :data:`ERRATA` record what the reconstruction is and what it
achieves; every number in them is checked by ``tests/reproduction/test_dataset.py``.

Examples
--------
>>> from cpnet_lab.reproduction import dataset
>>> dataset.check_reproduction(dataset.database(), dataset.ALPHA1, dataset.ALPHA2).ok
True
"""

from __future__ import annotations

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
    SEEDS, SUBJECT, raw_recordings, stored, wins,
)
from cpnet_lab.reproduction.search import TARGETS, SearchResult, search_dataset
from cpnet_lab.reproduction.sources import load_data
from cpnet_lab.reproduction.subject import Subject, human_likeness, summarise
from cpnet_lab.reproduction.targets import SubjectTargets, subject_targets

__all__ = ["TABLE1_OUTCOMES", "TABLE1_PAIRS", "FIG4", "FIG4_ORDER", "FIG6_PARENTS", "TABLE2_ROWS",
           "PAPER_OPTIMUM", "REQUIRED_ORDERS", "orders_hold", "OUTCOMES", "NAMES", "JUDGMENTS", "SCORES",
           "SEEDS", "ALPHA1", "ALPHA2", "SEARCH_SEED", "SUBJECT", "KINDS", "RANKING_OUTCOMES",
           "RANKING_NAMES", "RANKING_SCORES", "RANKING_ALPHA1", "RANKING_ALPHA2", "stored", "database",
           "wins", "RAW_SET", "RAW_SCORES_FILE", "RAW_JUDGMENTS_FILE", "raw_recordings", "Check",
           "check_reproduction", "check_learned", "Window", "Distance", "reproduction_window",
           "reproduction_distance", "TARGETS", "SearchResult", "search_dataset", "Subject",
           "human_likeness", "summarise", "SubjectTargets", "subject_targets", "ERRATA"]


def database(kind="judgments", names=None):
    """A view: the database of ``load_data("dataset", kind=kind)``, or of a best-first ranking.

    :func:`cpnet_lab.reproduction.sources.load_data` is the one way to the
    shipped data sets; this is its ``.database`` for the stored sets.

    Parameters
    ----------
    kind : {"judgments", "ranking"} or sequence of outcomes
        A stored set, or a best-first ranking of outcomes (every pair by rank).
    names : sequence of str, optional
        Labels of a given ranking.

    Returns
    -------
    PreferenceDatabase
        Labelled with the reaches' names.

    Examples
    --------
    >>> len(database()), len(database("ranking")), len(database(["11", "10", "00"]))
    (45, 45, 3)
    """
    if not isinstance(kind, str):
        from cpnet_lab.learning import PreferenceDatabase

        return PreferenceDatabase.from_ranking(list(kind), names=names)
    return load_data("dataset", kind=kind).database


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
