"""The reconstructed 10-trajectory data set of §4 and the seeded search that found it.

The paper learns Fig. 6 and Table 2 from "10 trajectories arranged according
to the score ... 45 comparisons" but publishes only Table 1's five outcomes.
This module reconstructs a data set on which the *literal* Alg. 2 + Alg. 3
(:mod:`cpnet_lab.learning.core` with default options) give exactly the published
results, and keeps the search that derived it:

* 10 distinct 9-bit outcomes containing Table 1's five (:data:`TABLE1_OUTCOMES`);
* a ranking (best first) in which every Table 1 pair ``T_gi > T_bi`` and
  Fig. 4's order ``T1 > T3 > T2`` hold;
* at the recommended thresholds (:data:`ALPHA1`, :data:`ALPHA2`), the
  structure is exactly Fig. 6 (:data:`FIG6_PARENTS`), the printed CPT rows are
  exactly Table 2 (:data:`TABLE2_ROWS`), and the optimum is ``000001111``.

Among the data sets that satisfy all of this, the search prefers *plausible*
ones: rankings that a simple comfort model agrees with.  The comfort model
(:func:`comfort`) says a reach is more comfortable the fewer times it crosses
the reference line (fewer 0/1 changes along P1..P9: a smooth, single-bend
path) and, on equal crossings, the closer its end stays to the reference line
before the target (more 1s among P6..P9, the points near the target).
:func:`plausibility` is the Kendall rank correlation between the ranking and
the comfort model, in [-1, 1].  The search maximises the documented
:func:`plausibility_score`, three terms of equal weight: that Kendall tau,
how high the subject ranks the learned optimum (the paper calls it the most
comfortable trajectory), and how wide the (alpha1, alpha2) window of exact
reproduction is (:func:`reproduction_window`).

The search (:func:`search_dataset`) is simulated annealing over the five free
outcomes and the ranking, seeded through :func:`cpnet_lab.rng.make_rng`: a
first phase for feasibility, a second among feasible sets for the score.
What it found (the optimum is ranked no higher than 8th in any exact set it
found) is recorded in :data:`ERRATA`.
Scores (:data:`SCORES`) are the subject's comfort marks, 10 (best) down to 1,
one per rank.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError
from cpnet_lab.learning.core import EvidenceCounts, LearningOptions, learn, learn_structure, table2
from cpnet_lab.learning.preferences import PreferenceDatabase, as_outcome, outcome_string
from cpnet_lab.rng import make_rng

__all__ = [
    "TABLE1_OUTCOMES",
    "TABLE1_PAIRS",
    "FIG4",
    "FIG6_PARENTS",
    "TABLE2_ROWS",
    "PAPER_OPTIMUM",
    "OUTCOMES",
    "NAMES",
    "SCORES",
    "ALPHA1",
    "ALPHA2",
    "SEARCH_SEED",
    "database",
    "comfort",
    "plausibility",
    "Plausibility",
    "plausibility_score",
    "optimum_rank",
    "reproduction_window",
    "SCORE_WEIGHTS",
    "WINDOW_FULL_AREA",
    "SEARCH_SCORE",
    "Check",
    "check_reproduction",
    "SearchResult",
    "search_dataset",
    "ERRATA",
]

#: Table 1's outcomes (digit strings P1..P9).
TABLE1_OUTCOMES = ("000000111", "000001111", "111111111", "111110000", "111100000")
#: Table 1's comparisons T_gi > T_bi (Table 1 as printed, T_g2 = 000001111).
TABLE1_PAIRS = (("000000111", "111111111"), ("000001111", "111110000"),
                ("111111111", "111100000"))
#: Fig. 4: T1 > T3 > T2.
FIG4 = {"T1": "000000111", "T2": "111110000", "T3": "111111111"}
FIG4_ORDER = ("T1", "T3", "T2")
#: Fig. 6: P7, P8, P9 -> P6 -> P1..P5.
FIG6_PARENTS = {"P1": ["P6"], "P2": ["P6"], "P3": ["P6"], "P4": ["P6"], "P5": ["P6"],
                "P6": ["P7", "P8", "P9"], "P7": [], "P8": [], "P9": []}
#: Table 2's nine printed rows: (variable, condition, preferred value).
TABLE2_ROWS = (
    ("P7", {}, 1), ("P8", {}, 1), ("P9", {}, 1),
    ("P6", {"P7": 1, "P8": 1, "P9": 1}, 1),
    ("P1", {"P6": 1}, 0), ("P2", {"P6": 1}, 0), ("P3", {"P6": 1}, 0),
    ("P4", {"P6": 1}, 0), ("P5", {"P6": 1}, 0),
)
#: The optimum of §4 with the missing ninth digit restored (see ERRATA).
PAPER_OPTIMUM = "000001111"

# ----------------------------------------------------------------------------------------
# The reconstructed data set: the best state of search_dataset(seed=SEARCH_SEED,
# iterations=SEARCH_ITERATIONS, refine_iterations=SEARCH_REFINE_ITERATIONS,
# optimum_weight=SEARCH_OPTIMUM_WEIGHT) (about 1.5 minutes; `python scripts/search_dataset.py`
# reruns it and says whether it still returns this set).
SEARCH_SEED = 1
SEARCH_ITERATIONS = 16000
SEARCH_REFINE_ITERATIONS = 4000
SEARCH_OPTIMUM_WEIGHT = 2.0
#: The 10 outcomes, best first.
OUTCOMES = ("111110100", "000000111", "111111111", "000000011", "111100000",
            "111110110", "111110101", "000001111", "000001011", "111110000")
#: Trajectory names: T1, T2, T3 are Fig. 4's; the others are numbered T4..T10 by rank.
NAMES = ("T4", "T1", "T3", "T5", "T6", "T7", "T8", "T9", "T10", "T2")
#: The subject's comfort scores, one per outcome (10 = most comfortable), best first.
SCORES = (10, 9, 8, 7, 6, 5, 4, 3, 2, 1)
#: Recommended thresholds, inside the region where the literal learner gives Fig. 6 and
#: Table 2 on this data set: alpha1 in [0, 0.467) and alpha2 in [0.667, 0.727)
#: (:func:`reproduction_window`).  alpha1 = 0.23 is the window's centre (the value
#: ``scripts/search_dataset.py`` recommends), alpha2 = 0.7 near the centre of its band.
ALPHA1 = 0.23
ALPHA2 = 0.7
#: plausibility_score(OUTCOMES).total (the first reconstruction scored 0.573).
SEARCH_SCORE = 0.638

ERRATA = (
    Erratum(
        key="dataset-optimum-eight-digits",
        where="§4, the optimal preference model",
        kind="erratum",
        paper="The optimum is printed with 8 digits: [0, 0, 0, 0, 0, 1, 1, 1].",
        ours="The optimum is 000001111 (nine digits, P1..P9).",
        why="Table 2's forward sweep gives P7 = P8 = P9 = 1, then P6 = 1, then P1..P5 = 0: "
            "five 0s and four 1s; one 1 was lost in print.",
    ),
    Erratum(
        key="dataset-optimum-sampled",
        where="Abstract and §1 ('the optimal trajectory ... even it not been sampled'), Table 1 vs §4",
        kind="erratum",
        paper="The abstract claims the optimum is obtained 'even it not been sampled', but the "
              "optimum 000001111 is Table 1's T_g2, a sampled trajectory.",
        ours="The reconstructed data set keeps Table 1, so it contains 000001111 (the subject ranks it "
             "low; see dataset-optimum-not-favourite). Notebook 06 checks the claim on the data "
             "(planning.PlanStudy.claims() reports whether the optimum's code is among the "
             "recordings) instead of assuming it.",
        why="Both statements cannot hold for the paper's data; Table 1 is data, the abstract a "
            "claim. The claim may hold in general, but the paper's one example does not show it.",
    ),
    Erratum(
        key="dataset-reconstructed",
        where="§4 ('We collected 10 trajectories ... 45 comparisons')",
        kind="reconstruction",
        paper="The 10 trajectories, their scores and the thresholds α1, α2 are not published.",
        ours="A seeded simulated-annealing search (dataset.search_dataset) finds 10 outcomes "
             "containing Table 1's, ranked consistently with Table 1 and Fig. 4, on which the "
             "literal Alg. 2 + Alg. 3 give exactly Fig. 6, Table 2 and the optimum; among them it "
             "prefers rankings a comfort model agrees with (Kendall tau). The comfort-model "
             "agreement of the chosen set is weak: plausibility_score gives tau 0.133 (its top "
             "trajectory T4 = 111110100 has one of the worst comfort-model scores), the optimum "
             "term 0.222 and the window term 0.283 (window area 0.0283 of the 0.1 that earns "
             "the full term), total 0.638. A set with tau 0.356 (the first reconstruction) "
             "scored 0.573: its window area was 0.0106 and its optimum ranked 9th, so the wider "
             "(alpha1, alpha2) window - a larger region for the explorer of notebook 04 - and "
             "the one-place better optimum outweighed the comfort agreement. Notebook 04 shows "
             "the three terms.",
        why="The published results can only be checked on some data; the search and its "
            "criteria are committed so the reconstruction can be rerun and questioned. The "
            "score weights are a choice (SCORE_WEIGHTS); with more weight on tau the search "
            "would prefer the first reconstruction.",
    ),
    Erratum(
        key="dataset-optimum-not-favourite",
        where="§4 ('the trajectory is more comfortable than others') vs the literal Alg. 2 + Alg. 3",
        kind="reconstruction",
        paper="The learned optimum 000001111 is presented as the most comfortable trajectory.",
        ours="In the reconstructed set the subject ranks 000001111 8th of 10 (plausibility_score: "
             "tau 0.133, optimum term 0.222, window 0.0283 -> 0.638; the first reconstruction, "
             "ranking it 9th with tau 0.356 and window 0.0106, scored 0.573). We found no data "
             "set that reproduces Fig. 6 + Table 2 + the optimum exactly with the optimum above "
             "8th: 17 seeded searches (16 with optimum_weight = 2, 16,000 + 4,000 steps, and "
             "the first one) gave 4 exact sets, the optimum 8th, 8th, 9th and 9th. The near "
             "misses with the optimum 2nd reproduce Fig. 6 but fail one literal Alg. 3 row "
             "'Pi | P6 = 1' (i in 1..5): T3 = 111111111 must beat T2 and 111100000, so it "
             "collects wins with Pi = 1 among the P6 = 1 outcomes, and the Sum test "
             "Sum(Pi=1|T_g, P6=1) > Sum(Pi=0|T_b, P6=1) then also holds (a conflict or the "
             "opposite preference) unless the P6 = 1 outcomes with Pi = 0 lose often, i.e. "
             "rank low - which includes the optimum. This is a search result, not a proof.",
        why="The literal Alg. 3 counts wins of whole outcomes rather than ceteris-paribus "
            "flips, so an outcome it prefers need not be one the subject ranked high; the "
            "paper's comfort claim is about Fig. 7's robot run, not about its own ranking.",
    ),
)


# --------------------------------------------------------------------------- plausibility
def comfort(outcome) -> float:
    """Comfort-model score of one encoded trajectory (higher = more comfortable).

    ``-crossings + 0.1 * (number of 1s among P6..P9)``, where ``crossings`` is
    the number of 0/1 changes along P1..P9.  Dimensionless.

    Parameters
    ----------
    outcome : str or sequence of int
        Nine binary digits P1..P9.

    Returns
    -------
    float
    """
    bits = as_outcome(outcome, where="comfort outcome").astype(int)
    crossings = int(np.count_nonzero(np.diff(bits)))
    return -crossings + 0.1 * int(bits[-4:].sum())


def plausibility(ranking: Sequence) -> float:
    """Kendall tau-a between a best-first ranking and :func:`comfort`, in [-1, 1].

    Pairs the comfort model scores equally count as 0.

    Parameters
    ----------
    ranking : sequence of outcomes
        Best first.

    Returns
    -------
    float
    """
    scores = [comfort(o) for o in ranking]
    k = len(scores)
    if k < 2:
        raise InputError(f"plausibility needs at least two ranked outcomes, got {k}")
    total = 0
    for i in range(k):
        for j in range(i + 1, k):
            total += np.sign(scores[i] - scores[j])
    return float(total) / (k * (k - 1) / 2)


def database(outcomes: Sequence | None = None, names: Sequence[str] | None = None
             ) -> PreferenceDatabase:
    """The preference database of a ranking (default: the reconstructed data set).

    Parameters
    ----------
    outcomes : sequence of outcomes, optional
        Best first; default :data:`OUTCOMES`.
    names : sequence of str, optional
        One label per outcome; default :data:`NAMES` for the default outcomes.

    Returns
    -------
    PreferenceDatabase
        45 comparisons for 10 outcomes, labelled with :data:`NAMES`.
    """
    if outcomes is None:
        outcomes, names = OUTCOMES, NAMES
    return PreferenceDatabase.from_ranking(list(outcomes), names=names)


# --------------------------------------------------------------------------- checking
@dataclass
class Check:
    """How far a ranking is from the published results at given thresholds.

    Attributes
    ----------
    structure_ok, table2_ok, optimum_ok, orders_ok : bool
    missing_edges, extra_edges : list of (parent, child)
    table2_mismatches : list of str
    optimum : str
    """

    structure_ok: bool
    table2_ok: bool
    optimum_ok: bool
    orders_ok: bool
    missing_edges: list
    extra_edges: list
    table2_mismatches: list
    optimum: str

    @property
    def ok(self) -> bool:
        """True when structure, Table 2, optimum and the Table 1 / Fig. 4 orders all match the paper."""
        return self.structure_ok and self.table2_ok and self.optimum_ok and self.orders_ok


def _edges(parents) -> set:
    return {(p, c) for c, ps in parents.items() for p in ps}


def orders_hold(ranking: Sequence[str]) -> list[str]:
    """The Table 1 / Fig. 4 orders that a best-first ranking violates (empty if none).

    Parameters
    ----------
    ranking : sequence of str
        Best-first outcomes.

    Returns
    -------
    list of str
        One description per violated order.
    """
    position = {outcome_string(as_outcome(o)): i for i, o in enumerate(ranking)}
    required = list(TABLE1_PAIRS) + [(FIG4[a], FIG4[b]) for a, b in
                                     zip(FIG4_ORDER, FIG4_ORDER[1:])]
    problems = []
    for better, worse in required:
        if better not in position or worse not in position:
            problems.append(f"{better} or {worse} missing")
        elif position[better] > position[worse]:
            problems.append(f"{better} must rank above {worse}")
    return problems


def check_reproduction(ranking: Sequence, alpha1: float, alpha2: float,
                       options: LearningOptions | None = None, **overrides) -> Check:
    """Compare what the learner gives on ``ranking`` with Fig. 6, Table 2 and the optimum.

    Parameters
    ----------
    ranking : sequence of outcomes
        Best first.
    alpha1, alpha2 : float
        Thresholds.
    options, **overrides
        Learner options (default: the paper-faithful readings).

    Returns
    -------
    Check
    """
    ranking = [outcome_string(as_outcome(o, 9, f"ranking[{i}]")) for i, o in enumerate(ranking)]
    db = PreferenceDatabase.from_ranking(ranking)
    result = learn(db, alpha1, alpha2, options, **overrides)
    got, want = _edges(result.parents), _edges(FIG6_PARENTS)
    mismatches = []
    for variable, condition, preferred in TABLE2_ROWS:
        try:
            row = result.cpt.lookup(variable, condition)
        except Exception:
            mismatches.append(f"{variable} | {condition}: no such row")
            continue
        if row.preferred != preferred:
            mismatches.append(f"{variable} | {condition}: learned {row.preferred} "
                              f"({row.status}), Table 2 {preferred}")
    return Check(structure_ok=got == want, table2_ok=not mismatches,
                 optimum_ok=result.optimum_string == PAPER_OPTIMUM,
                 orders_ok=not orders_hold(ranking), missing_edges=sorted(want - got),
                 extra_edges=sorted(got - want), table2_mismatches=mismatches,
                 optimum=result.optimum_string)


# --------------------------------------------------------------------------- the search
_ATTR = tuple(f"P{i}" for i in range(1, 10))
_IDX = {a: i for i, a in enumerate(_ATTR)}
_TARGET = np.zeros((9, 9), dtype=bool)          # _TARGET[m, n]: edge Pn -> Pm wanted
for _child, _ps in FIG6_PARENTS.items():
    for _p in _ps:
        _TARGET[_IDX[_child], _IDX[_p]] = True
_CHILDREN = np.array([bool(FIG6_PARENTS[a]) for a in _ATTR])
_OFF_DIAGONAL = ~np.eye(9, dtype=bool)
_ALPHA2_GRID = np.round(np.arange(0.50, 1.0, 0.005), 4)


def _bits(text: str) -> np.ndarray:
    return np.array([int(c) for c in text], dtype=np.int8)


def _pairs(rows: np.ndarray):
    i, j = np.triu_indices(len(rows), 1)
    return rows[i], rows[j]


def _structure_margin(counts: EvidenceCounts):
    """(violations, margin, alpha1, alpha2) of the best thresholds for Fig. 6.

    An edge Pn -> Pm is drawn (strict tests, edge threshold alpha2, no cycle)
    exactly when Pm is comparable and h[m, n] = max_b min(E(Pn=b|Pm), g1_b)
    exceeds alpha2.
    """
    with np.errstate(invalid="ignore"):
        h = np.nanmax(np.where(np.isnan(counts.g1), -1.0,
                               np.fmin(counts.conditional, counts.g1))[:, 0], axis=2)
    h = np.where(_OFF_DIAGONAL, h, -1.0)
    evidence = counts.evidence[:, 0]
    child_min = evidence[_CHILDREN].min()
    best = None
    for alpha1 in sorted({0.0, *[float(e) for e in evidence[~_CHILDREN] if e < child_min]}):
        comparable = evidence > alpha1
        hh = np.where(comparable[:, None], h, -1.0)
        lo = hh[_TARGET].min()
        hi = hh[~_TARGET].max()
        edges = hh[None, :, :] > _ALPHA2_GRID[:, None, None]
        violations = (edges != _TARGET[None]).sum(axis=(1, 2))
        k = int(np.argmin(violations))
        candidate = (int(violations[k]), float(lo - hi), alpha1, hi, lo)
        if best is None or (candidate[0], -candidate[1]) < (best[0], -best[1]):
            best = candidate
    return best


def _table2_violations(rows: np.ndarray) -> tuple[int, float]:
    """Printed Table 2 rows the literal Alg. 3 ('own' condition) gets wrong on a ranking,
    and the total deficit of the two Sum tests (in comparisons) over those rows."""
    k = len(rows)
    wins = (k - 1 - np.arange(k)).astype(float)        # pairs each rank wins
    losses = np.arange(k).astype(float)                 # pairs each rank loses
    bad = 0
    deficit = 0.0
    for variable, condition, preferred in TABLE2_ROWS:
        i = _IDX[variable]
        match = np.ones(k, dtype=bool)
        for p, v in condition.items():
            match &= rows[:, _IDX[p]] == v
        value = rows[:, i]
        g0 = wins[match & (value == 0)].sum()
        g1 = wins[match & (value == 1)].sum()
        b0 = losses[match & (value == 0)].sum()
        b1 = losses[match & (value == 1)].sum()
        zero_first, one_first = g0 > b1, g1 > b0
        got = 0 if (zero_first and not one_first) else 1 if (one_first and not zero_first) else None
        bad += got != preferred
        if preferred == 0:
            deficit += max(0.0, b1 - g0 + 1) + max(0.0, g1 - b0)
        else:
            deficit += max(0.0, b0 - g1 + 1) + max(0.0, g0 - b1)
    return bad, deficit


def _orders_violations(positions: dict) -> int:
    required = list(TABLE1_PAIRS) + [(FIG4[a], FIG4[b]) for a, b in
                                     zip(FIG4_ORDER, FIG4_ORDER[1:])]
    return sum(positions[b] > positions[w] for b, w in required)


def _window(counts: EvidenceCounts) -> tuple[float, list]:
    """Area of the (alpha1, alpha2) region where Alg. 2 draws exactly Fig. 6's edges.

    Uses the same ``h`` as :func:`_structure_margin` (strict tests, edge
    threshold alpha2): on each alpha1 segment with a constant comparable set
    the feasible alpha2 form one interval ``[max(hi, 0), lo)``.  The region
    is conservative: a point where an extra dependency passes the threshold
    but is then dropped for a cycle is not counted.

    Returns
    -------
    area : float
        In units of the unit square [0, 1] x [0, 1].
    segments : list of (alpha1_low, alpha1_high, alpha2_low, alpha2_high)
        The feasible rectangles, ``[low, high)`` in both coordinates.
    """
    with np.errstate(invalid="ignore"):
        h = np.nanmax(np.where(np.isnan(counts.g1), -1.0,
                               np.fmin(counts.conditional, counts.g1))[:, 0], axis=2)
    h = np.where(_OFF_DIAGONAL, h, -1.0)
    evidence = counts.evidence[:, 0]
    child_min = float(evidence[_CHILDREN].min())
    cuts = sorted({0.0, *[float(e) for e in evidence[~_CHILDREN] if e < child_min]})
    cuts.append(child_min)
    area, segments = 0.0, []
    for low, high in zip(cuts, cuts[1:]):
        if high <= low:
            continue
        comparable = evidence > low
        hh = np.where(comparable[:, None], h, -1.0)
        lo = float(hh[_TARGET].min())
        hi = max(float(hh[~_TARGET].max()), 0.0)
        if lo > hi:
            segments.append((low, high, hi, lo))
            area += (high - low) * (lo - hi)
    return area, segments


def optimum_rank(ranking: Sequence, optimum: str = PAPER_OPTIMUM) -> int:
    """1-based rank of ``optimum`` in a best-first ranking (len(ranking) + 1 if absent).

    Parameters
    ----------
    ranking : sequence of outcomes
        Best first.
    optimum : str
        Nine binary digits.

    Returns
    -------
    int
    """
    strings = [outcome_string(as_outcome(o, where=f"ranking[{i}]")) for i, o in enumerate(ranking)]
    return strings.index(optimum) + 1 if optimum in strings else len(strings) + 1


#: Weights of the plausibility score (see :func:`plausibility_score`).
SCORE_WEIGHTS = {"tau": 1.0, "optimum": 1.0, "window": 1.0}
#: Window area (of the unit alpha square) that earns the full window term.
WINDOW_FULL_AREA = 0.1


@dataclass
class Plausibility:
    """The documented plausibility score of a data set (higher is better).

    Attributes
    ----------
    tau : float
        Kendall tau-a between the ranking and :func:`comfort`, in [-1, 1].
    optimum_rank : int
        Rank of ``000001111`` (1 = the subject's favourite).
    optimum_term : float
        ``(k - optimum_rank) / (k - 1)``, in [0, 1] (1 when ranked first).
    window_area : float
        Area of the (alpha1, alpha2) region of exact reproduction (:func:`_window`).
    window_term : float
        ``min(1, window_area / WINDOW_FULL_AREA)``, in [0, 1].
    total : float
        ``tau + optimum_term + window_term`` (weights :data:`SCORE_WEIGHTS`), in [-1, 3].
    """

    tau: float
    optimum_rank: int
    optimum_term: float
    window_area: float
    window_term: float
    total: float


def plausibility_score(ranking: Sequence, counts: EvidenceCounts | None = None) -> Plausibility:
    """Score how plausible a reconstructed data set is (the search's objective).

    Three terms of equal weight, each in a unit range:

    * agreement with the comfort model: Kendall tau (:func:`plausibility`);
    * the paper's claim that the optimum is the most comfortable trajectory:
      ``(k - r) / (k - 1)`` with ``r`` the optimum's rank among the ``k``;
    * robustness of the reproduction: the area of the (alpha1, alpha2) region
      on which the literal learner gives exactly Fig. 6 (:func:`_window`),
      ``min(1, area / 0.1)``.

    The hard constraints (Table 1's outcomes, the orders, exact Fig. 6 +
    Table 2 + optimum) are not part of the score; see :func:`check_reproduction`.

    Parameters
    ----------
    ranking : sequence of outcomes
        Best first.
    counts : EvidenceCounts, optional
        Counts of the ranking's database (computed when omitted).

    Returns
    -------
    Plausibility
        ``tau``, ``optimum_term``, ``window_area``, ``window_term`` and ``total``
        (see :class:`Plausibility`).
    """
    ranking = [outcome_string(as_outcome(o, 9, f"ranking[{i}]")) for i, o in enumerate(ranking)]
    k = len(ranking)
    tau = plausibility(ranking)
    if counts is None:
        counts = EvidenceCounts(PreferenceDatabase.from_ranking(ranking))
    area, _ = _window(counts)
    rank = optimum_rank(ranking)
    optimum_term = max(0.0, (k - rank) / (k - 1))
    window_term = min(1.0, area / WINDOW_FULL_AREA)
    total = (SCORE_WEIGHTS["tau"] * tau + SCORE_WEIGHTS["optimum"] * optimum_term
             + SCORE_WEIGHTS["window"] * window_term)
    return Plausibility(float(tau), int(rank), float(optimum_term), float(area),
                        float(window_term), float(total))


def reproduction_window(ranking: Sequence | None = None) -> list:
    """The (alpha1, alpha2) rectangles on which Alg. 2 gives Fig. 6 for a ranking.

    Parameters
    ----------
    ranking : sequence of outcomes, optional
        Best first; default the reconstructed data set.

    Returns
    -------
    list of (alpha1_low, alpha1_high, alpha2_low, alpha2_high)
        ``[low, high)`` in both coordinates (strict tests, default options).
    """
    ranking = OUTCOMES if ranking is None else ranking
    counts = EvidenceCounts(PreferenceDatabase.from_ranking(list(ranking)))
    return _window(counts)[1]


@dataclass
class SearchResult:
    """Outcome of :func:`search_dataset`.

    Attributes
    ----------
    ranking : list of str
        Best first.
    alpha1, alpha2 : float
        Recommended thresholds: the centre of the widest feasible alpha2
        interval, on its alpha1 segment.
    alpha2_interval : (float, float)
        ``[low, high)``: every alpha2 in it gives Fig. 6 at ``alpha1``.
    plausibility : float
        Kendall tau against the comfort model (:func:`plausibility`).
    violations : int
        0 when the data set reproduces Fig. 6 + Table 2 + the orders.
    iterations : int
        Steps of the first (feasibility) phase.
    score : Plausibility or None
        The documented score (:func:`plausibility_score`) of ``ranking``.
    refine_iterations : int
        Steps of the second phase (feasible states only, maximising ``score.total``).
    phase1_ranking : list of str
        The best state of the first phase (the starting point of the second).
    """

    ranking: list
    alpha1: float
    alpha2: float
    alpha2_interval: tuple
    plausibility: float
    violations: int
    iterations: int
    score: Plausibility | None = None
    refine_iterations: int = 0
    phase1_ranking: list = field(default_factory=list)


def _energy(ranking: list[str]):
    rows = np.array([_bits(o) for o in ranking])
    better, worse = _pairs(rows)
    db = PreferenceDatabase(better, worse)
    counts = EvidenceCounts(db)
    s_viol, margin, alpha1, hi, lo = _structure_margin(counts)
    t_viol, t_deficit = _table2_violations(rows)
    o_viol = _orders_violations({o: i for i, o in enumerate(ranking)})
    violations = s_viol + t_viol + 3 * o_viol
    plaus = plausibility(ranking)
    # violations dominate; then a wide alpha2 interval; then plausibility
    energy = (10.0 * violations + 0.2 * t_deficit - 2.0 * max(min(margin, 0.2), -1.0)
              - plaus)
    return energy, violations, margin, alpha1, hi, lo, plaus, counts


def _propose(ranking: list[str], rng, fixed: set, pool: list[str]) -> list[str] | None:
    """One annealing move: swap two ranks, or replace a free outcome by a neighbour
    (one bit flipped, 30 % of moves) or a random outcome (20 %); None if the move
    would duplicate an outcome."""
    proposal = list(ranking)
    move = rng.random()
    if move < 0.5:
        i, j = rng.choice(len(proposal), size=2, replace=False)
        proposal[i], proposal[j] = proposal[j], proposal[i]
    else:
        slots = [i for i, o in enumerate(proposal) if o not in fixed]
        i = int(rng.choice(slots))
        if move < 0.8:
            bit = int(rng.integers(9))
            new = proposal[i][:bit] + ("1" if proposal[i][bit] == "0" else "0") + \
                proposal[i][bit + 1:]
        else:
            new = str(rng.choice(pool))
        if new in proposal:
            return None
        proposal[i] = new
    return proposal


def _recommended(counts: EvidenceCounts):
    """(alpha1, alpha2, (alpha2_low, alpha2_high)) at the centre of the widest alpha2 interval."""
    _, segments = _window(counts)
    if not segments:
        return float("nan"), float("nan"), (float("nan"), float("nan"))
    a1_low, a1_high, low, high = max(segments, key=lambda seg: (seg[3] - seg[2], -seg[0]))
    alpha1 = _inside(a1_low, a1_high, closed_low=True)
    alpha2 = _inside(low, high, closed_low=True)
    return alpha1, alpha2, (float(low), float(high))


def _inside(low: float, high: float, closed_low: bool) -> float:
    """The centre of [low, high), rounded to the fewest decimals (2..6) that stay inside."""
    centre = (low + high) / 2
    for decimals in range(2, 7):
        value = round(centre, decimals)
        if (value >= low if closed_low else value > low) and value < high:
            return float(value)
    return float(centre)


def search_dataset(seed: int | None = SEARCH_SEED, iterations: int = 4000, n_outcomes: int = 10,
                   temperature: float = 2.0, refine_iterations: int = 0,
                   refine_temperature: float = 0.2, optimum_weight: float = 0.0) -> SearchResult:
    """Seeded two-phase simulated annealing for a data set reproducing Fig. 6, Table 2
    and the optimum, then as plausible as possible.

    The state is a best-first ranking of ``n_outcomes`` distinct 9-bit
    outcomes that always contains Table 1's five.  A move swaps two ranks or
    replaces a free outcome by a neighbour (one bit flipped) or a random
    outcome.

    Phase 1 (``iterations`` steps) looks for feasibility.  Its energy is
    ``10 * violations + 0.2 * deficit - 2 * min(margin, 0.2) - plausibility``
    with ``deficit`` how many comparisons the printed Table 2 rows' Sum tests
    miss by, ``violations`` the Fig. 6 edge mismatches at the best thresholds +
    wrong printed Table 2 rows + 3 x violated Table 1 / Fig. 4 orders, and
    ``margin`` the width of the feasible alpha2 interval; ``optimum_weight *
    (r - 1) / (k - 1)`` is added to steer towards rankings with the optimum
    (rank ``r`` of ``k``) near the top (0 = the original search).

    Phase 2 (``refine_iterations`` steps, from phase 1's best state if it is
    feasible) accepts only feasible states (no violation) and maximises the
    documented :func:`plausibility_score` (comfort-model tau + optimum rank +
    width of the reproduction window).

    Parameters
    ----------
    seed : int or None
        Seed of :func:`cpnet_lab.rng.make_rng` (one stream for both phases).
    iterations : int
        Phase-1 annealing steps (geometric cooling to 1 % of ``temperature``).
    n_outcomes : int
        Size of the data set (10 in the paper).
    temperature : float
        Initial phase-1 temperature, in energy units.
    refine_iterations : int
        Phase-2 steps (0 = phase 1 only, the original search).
    refine_temperature : float
        Initial phase-2 temperature, in score units (cooled to 1 %).
    optimum_weight : float
        Phase-1 energy per unit of the optimum's normalised rank.

    Returns
    -------
    SearchResult
        The best state visited (lowest phase-1 energy, then highest score).
    """
    if n_outcomes < len(TABLE1_OUTCOMES) or n_outcomes > 512:
        raise InputError(f"n_outcomes must be between {len(TABLE1_OUTCOMES)} and 512, "
                         f"got {n_outcomes}")
    if iterations < 1:
        raise InputError(f"iterations must be positive, got {iterations}")
    if not np.isfinite(optimum_weight) or optimum_weight < 0:
        raise InputError(f"optimum_weight must be finite and >= 0, got {optimum_weight!r}")
    if refine_iterations < 0:
        raise InputError(f"refine_iterations must be >= 0, got {refine_iterations}")
    rng = make_rng(seed)
    fixed = set(TABLE1_OUTCOMES)
    pool = [format(v, "09b") for v in range(512) if format(v, "09b") not in fixed]
    free = list(rng.choice(pool, size=n_outcomes - len(fixed), replace=False))
    # start from the comfort-model order, Table 1 orders repaired by the energy
    ranking = sorted(list(TABLE1_OUTCOMES) + free, key=lambda o: -comfort(o))

    def energy(r):
        e = _energy(r)
        if optimum_weight:
            e = (e[0] + optimum_weight * (optimum_rank(r) - 1) / (len(r) - 1),) + e[1:]
        return e

    state = energy(ranking)
    best_ranking, best_state = list(ranking), state
    for step in range(iterations):
        t = temperature * (0.01 ** (step / max(iterations - 1, 1)))
        proposal = _propose(ranking, rng, fixed, pool)
        if proposal is None:
            continue
        candidate = energy(proposal)
        delta = candidate[0] - state[0]
        if delta <= 0 or rng.random() < math.exp(-delta / t):
            ranking, state = proposal, candidate
            if state[0] < best_state[0]:
                best_ranking, best_state = list(ranking), state
    phase1 = list(best_ranking)
    violations, counts = best_state[1], best_state[7]
    if violations == 0 and refine_iterations:
        ranking = list(best_ranking)
        score = plausibility_score(ranking, counts).total
        best_score = score
        for step in range(refine_iterations):
            t = refine_temperature * (0.01 ** (step / max(refine_iterations - 1, 1)))
            proposal = _propose(ranking, rng, fixed, pool)
            if proposal is None:
                continue
            candidate = _energy(proposal)
            if candidate[1] != 0:
                continue
            new_score = plausibility_score(proposal, candidate[7]).total
            delta = score - new_score
            if delta <= 0 or rng.random() < math.exp(-delta / t):
                ranking, score = proposal, new_score
                if score > best_score:
                    best_ranking, best_state, best_score = list(ranking), candidate, score
    violations, counts = best_state[1], best_state[7]
    alpha1, alpha2, interval = _recommended(counts)
    if violations:
        alpha1, alpha2, interval = float(best_state[3]), float("nan"), (float(best_state[4]),
                                                                         float(best_state[5]))
    return SearchResult(best_ranking, float(alpha1), alpha2, interval,
                        float(best_state[6]), int(violations), iterations,
                        plausibility_score(best_ranking, counts), refine_iterations, phase1)


# --------------------------------------------------------------------------- raw recordings
#: Name of the recording set the raw-data script writes for this data set.
RAW_SET = "learn10"
#: File holding the subject's scores, in data/raw/: CSV with columns ``file,name,score``.
RAW_SCORES_FILE = "learn10_scores.csv"


def raw_recordings() -> list[tuple[str, str, str, int]]:
    """The recordings to write into ``data/raw/`` for this data set.

    Returns
    -------
    list of (file, name, pattern, score)
        ``file`` is ``"learn10_<name>.json"`` (Azure Kinect JSON written by
        ``scripts/make_raw_data.py``), ``pattern`` the 9-bit encoding it must
        have, ``score`` the subject's comfort score; best first.
    """
    return [(f"{RAW_SET}_{name}.json", name, pattern, int(score))
            for name, pattern, score in zip(NAMES, OUTCOMES, SCORES)]
