"""The reconstructed §4 data set: ten reaches, their codes, and the subject's 45 judgments.

The paper learns Fig. 6 and Table 2 from "10 trajectories ... 45 comparisons"
but publishes only Table 1's five outcomes.  This data set was found by the
committed, seeded search of :mod:`cpnet_lab.reproduction.search`
(``python scripts/search_dataset.py`` reruns it and says whether it still
returns this set):

* ten distinct 9-bit codes containing Table 1's five; a recording of each in
  ``data/raw`` (recording seed :data:`SEEDS`);
* one judgment per pair, made by the documented synthetic subject
  :data:`SUBJECT` (:mod:`cpnet_lab.reproduction.subject`: Bradley-Terry over the
  human-likeness of each recording, noise scale 15 mm); Table 1's three
  comparisons and Fig. 4's T1 > T3 > T2 among them;
* on it the literal Alg. 2 + Alg. 3 give exactly Fig. 6, Table 2 and
  ``000001111`` on a non-empty (alpha1, alpha2) window
  (:func:`cpnet_lab.reproduction.feasibility.reproduction_window`), which
  contains :data:`ALPHA1`, :data:`ALPHA2` (the window's recommended point).

The earlier ranking-based reconstruction (one total ranking, scores 10..1) is
kept for comparison: ``stored("ranking")``.  The one way to these sets as
preference databases is :func:`cpnet_lab.reproduction.sources.load_data`.

Examples
--------
>>> from cpnet_lab.reproduction import reconstruction
>>> [len(reconstruction.stored(kind)[3]) for kind in reconstruction.KINDS]
[45, 45]
>>> reconstruction.OUTCOMES[0]
'000001111'
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.errors import InputError
from cpnet_lab.reproduction.subject import Subject

__all__ = ["SUBJECT", "SEARCH_SEED", "OUTCOMES", "NAMES", "JUDGMENTS", "SCORES", "SEEDS", "ALPHA1",
           "ALPHA2", "RANKING_OUTCOMES", "RANKING_NAMES", "RANKING_SCORES", "RANKING_ALPHA1",
           "RANKING_ALPHA2", "KINDS", "stored", "wins", "RAW_SET", "RAW_SCORES_FILE",
           "RAW_JUDGMENTS_FILE", "raw_recordings"]

#: The synthetic subject: Bradley-Terry over human-likeness, noise scale 15 mm.
SUBJECT = Subject(15.0)
#: Seed of search_dataset() that returns this set (with its default lengths, about 30 s).
SEARCH_SEED = 0
#: The ten codes, in order of wins (ties by human-likeness).
OUTCOMES = ("000001111", "000010101", "000010010", "000000111", "111100011", "000001110",
            "000001101", "111111111", "111110000", "111100000")
#: Names: T1, T2, T3 are Fig. 4's; the others T4..T10 in the order above.
NAMES = ("T4", "T5", "T6", "T1", "T7", "T8", "T9", "T3", "T2", "T10")
#: Recording seed of each reach in data/raw (3000 + the code read as a binary number).
SEEDS = tuple(3000 + int(code, 2) for code in OUTCOMES)
#: The subject's 45 judgments (better, worse).
JUDGMENTS = (
    ("T4", "T1"), ("T1", "T3"), ("T1", "T2"), ("T1", "T10"), ("T6", "T1"), ("T5", "T1"), ("T1", "T7"),
    ("T1", "T8"), ("T1", "T9"), ("T4", "T3"), ("T4", "T2"), ("T4", "T10"), ("T6", "T4"), ("T4", "T5"),
    ("T7", "T4"), ("T4", "T8"), ("T4", "T9"), ("T3", "T2"), ("T3", "T10"), ("T6", "T3"), ("T5", "T3"),
    ("T7", "T3"), ("T8", "T3"), ("T9", "T3"), ("T2", "T10"), ("T6", "T2"), ("T5", "T2"), ("T7", "T2"),
    ("T8", "T2"), ("T9", "T2"), ("T6", "T10"), ("T5", "T10"), ("T7", "T10"), ("T8", "T10"),
    ("T9", "T10"), ("T6", "T5"), ("T6", "T7"), ("T8", "T6"), ("T9", "T6"), ("T5", "T7"), ("T5", "T8"),
    ("T5", "T9"), ("T7", "T8"), ("T7", "T9"), ("T8", "T9"),
)
#: Recommended thresholds: the recommended point of the reproduction window (tests check it).
ALPHA1 = 0.27
ALPHA2 = 0.71

#: The earlier ranking-based reconstruction (best first; scores 10..1), for comparison.
RANKING_OUTCOMES = ("111110100", "000000111", "111111111", "000000011", "111100000",
                    "111110110", "111110101", "000001111", "000001011", "111110000")
RANKING_NAMES = ("T4", "T1", "T3", "T5", "T6", "T7", "T8", "T9", "T10", "T2")
RANKING_SCORES = (10, 9, 8, 7, 6, 5, 4, 3, 2, 1)
RANKING_ALPHA1 = 0.23
RANKING_ALPHA2 = 0.7

#: The two stored data sets.
KINDS = ("judgments", "ranking")


def wins(names=NAMES, judgments=JUDGMENTS) -> np.ndarray:
    """Comparisons each name wins, shape (len(names),)."""
    index = {n: k for k, n in enumerate(names)}
    return np.bincount([index[b] for b, _ in judgments], minlength=len(names))


#: The judged set's scores: the wins of each trajectory (of 9), in NAMES order.
SCORES = tuple(int(w) for w in wins())


def stored(kind: str = "judgments"):
    """``(names, outcomes, scores, judgments)`` of a stored data set.

    Parameters
    ----------
    kind : {"judgments", "ranking"}

    Returns
    -------
    tuple
        Judgments as ``(better, worse)`` names (from the ranking for ``"ranking"``).
    """
    if not isinstance(kind, str) or kind not in KINDS:
        raise InputError(f"kind must be one of {KINDS}, got {kind!r}")
    if kind == "judgments":
        return NAMES, OUTCOMES, SCORES, JUDGMENTS
    pairs = tuple((RANKING_NAMES[i], RANKING_NAMES[j]) for i in range(10) for j in range(i + 1, 10))
    return RANKING_NAMES, RANKING_OUTCOMES, RANKING_SCORES, pairs


#: Name of the recording set the raw-data script writes for this data set.
RAW_SET = "learn10"
#: Scores file in data/raw/: CSV ``file,name,score`` (score = wins).
RAW_SCORES_FILE = "learn10_scores.csv"
#: Judgments file in data/raw/: CSV ``better,worse`` (trajectory names).
RAW_JUDGMENTS_FILE = "learn10_judgments.csv"


def raw_recordings() -> list[tuple[str, str, str, int]]:
    """The recordings of this data set: ``(file, name, pattern, score)`` in :data:`OUTCOMES` order.

    Returns
    -------
    list of (str, str, str, int)
        ``file`` is ``"learn10_<name>.json"``, ``score`` the wins.
    """
    return [(f"{RAW_SET}_{name}.json", name, pattern, int(score))
            for name, pattern, score in zip(NAMES, OUTCOMES, SCORES)]
