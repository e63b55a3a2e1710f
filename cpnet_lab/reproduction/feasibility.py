"""One definition of "the data reproduce the paper": the learner's own Alg. 2 + Alg. 3.

A data set reproduces §4 at thresholds ``(alpha1, alpha2)`` when the literal
learner (:func:`cpnet_lab.learning.learn` with default options: strict tests,
edges drawn in decreasing g3 order, the lowest-g3 edge of a cycle removed)
gives exactly Fig. 6's structure, Table 2's nine printed rows and the optimum
``000001111``, and the data respect Table 1's and Fig. 4's comparisons.
:func:`check_reproduction` tests one point; :func:`reproduction_window` finds
every such point.  Both call the same learner code, so they cannot disagree.

The window is exact: with strict tests every quantity Alg. 2 compares with a
threshold is a ratio of counts (an evidence, a conditional evidence, a g1), so
the learned result is constant on each cell ``[a_k, a_{k+1}) x [b_l, b_{l+1})``
between consecutive such ratios.  The learner is run once per cell, at its
centre (never on a breakpoint, so floating-point rounding of a ratio cannot
decide a test); Alg. 3 does not depend on the thresholds, so its rows are
learned once per data set.

Examples
--------
>>> from cpnet_lab.reproduction import feasibility, reconstruction, sources
>>> db = sources.load_data("dataset").database
>>> feasibility.check_reproduction(db, reconstruction.ALPHA1, reconstruction.ALPHA2).ok
True
>>> window = feasibility.reproduction_window(db)
>>> window.contains(reconstruction.ALPHA1, reconstruction.ALPHA2)
True
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Sequence

import numpy as np

from cpnet_lab.errors import InputError, LearningError
from cpnet_lab.learning import (
    EvidenceCounts, Learned, LearningOptions, PreferenceDatabase, as_outcome, learn, learn_cpt,
    optimal_sweep, outcome_string,
)
from cpnet_lab.learning.counts import learned_edges
from cpnet_lab.learning.exact import exact_threshold
from cpnet_lab.reproduction.published import FIG6_PARENTS, PAPER_OPTIMUM, TABLE2_ROWS, orders_hold

__all__ = ["Check", "check_reproduction", "check_learned", "Window", "reproduction_window",
           "as_database", "breakpoints", "Distance", "reproduction_distance", "structure_window", "table2_holds",
           "learner_windows"]


@dataclass
class Check:
    """How far what the learner gives is from Fig. 6, Table 2, the optimum and the printed orders.

    Attributes
    ----------
    structure_ok, table2_ok, optimum_ok, orders_ok : bool
    missing_edges, extra_edges : list of (parent, child)
    table2_mismatches : list of str
    optimum : str
    order_problems : list of str
    """

    structure_ok: bool
    table2_ok: bool
    optimum_ok: bool
    orders_ok: bool
    missing_edges: list
    extra_edges: list
    table2_mismatches: list
    optimum: str
    order_problems: list

    @property
    def ok(self) -> bool:
        """True when structure, Table 2, optimum and the Table 1 / Fig. 4 orders all match the paper."""
        return self.structure_ok and self.table2_ok and self.optimum_ok and self.orders_ok

    @property
    def violations(self) -> int:
        """Number of mismatches: edges + Table 2 rows + optimum + printed orders (0 when :attr:`ok`)."""
        return (len(self.missing_edges) + len(self.extra_edges) + len(self.table2_mismatches)
                + (not self.optimum_ok) + len(self.order_problems))


def as_database(source) -> PreferenceDatabase:
    """A preference database from a best-first ranking, a database, or counts.

    Parameters
    ----------
    source : sequence of outcomes, PreferenceDatabase or EvidenceCounts
        A sequence is read as a best-first ranking (every pair judged by rank).

    Returns
    -------
    PreferenceDatabase
    """
    if isinstance(source, EvidenceCounts):
        return source.db
    if isinstance(source, PreferenceDatabase):
        return source
    if isinstance(source, (str, bytes)) or not hasattr(source, "__len__"):
        raise InputError(f"expected a best-first ranking, a PreferenceDatabase or EvidenceCounts, "
                         f"got {type(source).__name__} {source!r}"[:200])
    ranking = [outcome_string(as_outcome(o, 9, f"ranking[{i}]")) for i, o in enumerate(source)]
    return PreferenceDatabase.from_ranking(ranking)


def _edges(parents) -> set:
    return {(p, c) for c, ps in parents.items() for p in ps}


def _table2_mismatches(cpt) -> list[str]:
    mismatches = []
    for variable, condition, preferred in TABLE2_ROWS:
        try:
            row = cpt.lookup(variable, condition)
        except LearningError:
            mismatches.append(f"{variable} | {condition}: no such row")
            continue
        if row.preferred != preferred:
            mismatches.append(f"{variable} | {condition}: learned {row.preferred} ({row.status}), "
                              f"Table 2 {preferred}")
    return mismatches


def check_learned(learned: Learned, db: PreferenceDatabase) -> Check:
    """Compare one learner result on ``db`` with Fig. 6, Table 2, the optimum and the orders.

    Parameters
    ----------
    learned : Learned
        :func:`cpnet_lab.learning.learn` on ``db``.
    db : PreferenceDatabase

    Returns
    -------
    Check
    """
    got, want = _edges(learned.parents), _edges(FIG6_PARENTS)
    problems = orders_hold(db)
    return Check(structure_ok=got == want, table2_ok=not (mismatches := _table2_mismatches(learned.cpt)),
                 optimum_ok=learned.optimum_string == PAPER_OPTIMUM, orders_ok=not problems,
                 missing_edges=sorted(want - got), extra_edges=sorted(got - want),
                 table2_mismatches=mismatches, optimum=learned.optimum_string, order_problems=problems)


def check_reproduction(source, alpha1: float, alpha2: float, options: LearningOptions | None = None,
                       **overrides) -> Check:
    """Run the learner on ``source`` at ``(alpha1, alpha2)`` and compare with the paper.

    Parameters
    ----------
    source : sequence of outcomes, PreferenceDatabase or EvidenceCounts
        A best-first ranking or a database of judgments.
    alpha1, alpha2 : float
        Thresholds in [0, 1].
    options, **overrides
        Learner options (default: the paper-faithful readings).

    Returns
    -------
    Check

    Examples
    --------
    >>> check_reproduction(["000001111", "111111111", "000000111"], 0.2, 0.7).ok
    False
    """
    db = as_database(source)
    counts = source if isinstance(source, EvidenceCounts) else db
    return check_learned(learn(counts, alpha1, alpha2, options, **overrides), db)


def breakpoints(counts: EvidenceCounts) -> tuple[list, list]:
    """The thresholds at which Alg. 2's result can change, as exact fractions.

    Parameters
    ----------
    counts : EvidenceCounts

    Returns
    -------
    alpha1_cuts, alpha2_cuts : list of fractions.Fraction
        Sorted, starting at 0: the distinct unconditional evidences (alpha1),
        and the distinct conditional evidences and g1 scores (alpha2), all in [0, 1).
    """
    denominator = max(1, counts.n_pairs)

    def exact(values) -> set:
        flat = [v for v in np.asarray(values, dtype=object).ravel()
                if v is not None and not (isinstance(v, float) and np.isnan(v))]
        return {Fraction(v).limit_denominator(denominator) for v in set(flat)}

    a1 = sorted({Fraction(0)} | {v for v in exact(counts.evidence) if v < 1})
    a2 = sorted({Fraction(0)} | {v for v in exact(counts.conditional) | exact(counts.g1) if v < 1})
    return a1, a2


@dataclass
class Window:
    """The (alpha1, alpha2) region where the learner reproduces the paper.

    Attributes
    ----------
    rectangles : list of (alpha1_low, alpha1_high, alpha2_low, alpha2_high)
        Exact fractions, ``[low, high)`` in both coordinates (``high = 1`` is
        included when the cell reaches 1); contiguous cells merged along alpha2.
    cells : int
        Cells of the breakpoint grid the learner was run on.
    fewest_edge_mismatches : int or None
        Over all cells, the fewest edges in which Alg. 2's structure differs from Fig. 6
        (0 when some cell gives Fig. 6's structure).
    cell_mismatches : list of (alpha1_low, alpha1_high, alpha2_low, alpha2_high, int)
        Per cell, the edges in which Alg. 2's structure differs from Fig. 6
        (:func:`structure_window` only).
    """

    rectangles: list
    cells: int
    fewest_edge_mismatches: int | None = None
    cell_mismatches: list | None = None

    def __iter__(self):
        return iter([tuple(float(v) for v in r) for r in self.rectangles])

    def __len__(self) -> int:
        return len(self.rectangles)

    def __bool__(self) -> bool:
        return bool(self.rectangles)

    @property
    def area(self) -> float:
        """Area of the region, in units of the unit square."""
        return float(sum((r[1] - r[0]) * (r[3] - r[2]) for r in self.rectangles))

    def contains(self, alpha1: float, alpha2: float) -> bool:
        """Whether ``(alpha1, alpha2)`` lies in the region (exact comparison)."""
        a1, a2 = Fraction(alpha1), Fraction(alpha2)
        return any(r[0] <= a1 < r[1] and r[2] <= a2 < r[3] for r in self.rectangles)

    def recommended(self) -> tuple[float, float]:
        """The centre of the widest-in-alpha2 rectangle, each coordinate rounded to the fewest
        decimals (2..6) that stay inside it; (nan, nan) for an empty window."""
        if not self.rectangles:
            return float("nan"), float("nan")
        r = max(self.rectangles, key=lambda r: (r[3] - r[2], r[1] - r[0], -r[0]))
        return _inside(r[0], r[1]), _inside(r[2], r[3])


def _inside(low: Fraction, high: Fraction) -> float:
    centre = (low + high) / 2
    for decimals in range(2, 7):
        value = round(float(centre), decimals)
        if low <= Fraction(value) < high:
            return value
    return float(centre)


def _options_of(options, overrides) -> LearningOptions:
    opts = options if options is not None else LearningOptions()
    if overrides:
        from dataclasses import replace
        opts = replace(opts, **overrides)
    if not opts.strict:
        raise InputError("reproduction_window needs strict=True (cells are half-open)")
    return opts


def _scan(counts: EvidenceCounts, opts: LearningOptions, mismatches: list | None = None):
    """(rectangles, cells, fewest edge mismatches with Fig. 6 over all cells); appends
    ``(lo1, hi1, lo2, hi2, mismatch)`` per cell to ``mismatches`` when given."""
    a1_cuts, a2_cuts = breakpoints(counts)
    want = _edges(FIG6_PARENTS)
    rectangles, cells, fewest = [], 0, len(want) + counts.db.n_attributes ** 2
    a1_edges = a1_cuts + [Fraction(1)]
    a2_edges = a2_cuts + [Fraction(1)]
    # each cell is learned at its centre, read as learn_structure reads a float threshold
    a2_centres = [exact_threshold("alpha2", float((lo2 + hi2) / 2)) for lo2, hi2 in zip(a2_edges, a2_edges[1:])]
    drawn: dict = {}
    for lo1, hi1 in zip(a1_edges, a1_edges[1:]):
        run = None
        alpha1 = exact_threshold("alpha1", float((lo1 + hi1) / 2))
        for (lo2, hi2), alpha2 in zip(zip(a2_edges, a2_edges[1:]), a2_centres):
            cells += 1
            mismatch = len(set(learned_edges(counts, alpha1, alpha2, opts, drawn)) ^ want)
            fewest = min(fewest, mismatch)
            if mismatches is not None:
                mismatches.append((lo1, hi1, lo2, hi2, mismatch))
            if mismatch == 0:
                run = (lo2, hi2) if run is None else (run[0], hi2)
            elif run is not None:
                rectangles.append((lo1, hi1, *run))
                run = None
        if run is not None:
            rectangles.append((lo1, hi1, *run))
    return rectangles, cells, fewest


def _alpha_free_problems(db: PreferenceDatabase, opts: LearningOptions, orders: bool = True) -> int:
    """Table 2 rows and optimum that Fig. 6's CPTs get wrong, plus violated orders (if ``orders``)."""
    cpt = learn_cpt(db, FIG6_PARENTS, opts)
    optimum = "".join("?" if v is None else str(v) for v in optimal_sweep(cpt, db.attributes).values())
    return len(_table2_mismatches(cpt)) + (optimum != PAPER_OPTIMUM) + (len(orders_hold(db)) if orders else 0)


@dataclass
class Distance:
    """How far a data set is from reproducing the paper at any thresholds.

    Attributes
    ----------
    violations : int
        Fewest Fig. 6 edge mismatches over all (alpha1, alpha2) + Table 2 rows and optimum that
        Fig. 6's CPTs (Alg. 3 does not depend on the thresholds) get wrong + violated printed
        orders; 0 exactly when :attr:`window` is not empty.
    window : Window
    """

    violations: int
    window: Window


def reproduction_distance(source, options: LearningOptions | None = None, orders: bool = True,
                          **overrides) -> Distance:
    """The search's feasibility measure: :class:`Distance` of a data set (same learner code).

    Parameters
    ----------
    source : sequence of outcomes, PreferenceDatabase or EvidenceCounts
    options, **overrides
        Learner options.
    orders : bool
        Require Table 1's and Fig. 4's comparisons (default); False checks only
        what the learner gives (Fig. 6, Table 2, optimum).

    Returns
    -------
    Distance
    """
    db = as_database(source)
    counts = source if isinstance(source, EvidenceCounts) else EvidenceCounts(db)
    opts = _options_of(options, overrides)
    rectangles, cells, fewest = _scan(counts, opts)
    other = _alpha_free_problems(db, opts, orders)
    window = Window(rectangles if other == 0 else [], cells, fewest)
    return Distance(fewest + other, window)


def structure_window(source, options: LearningOptions | None = None, **overrides) -> Window:
    """Every (alpha1, alpha2) at which Alg. 2 alone gives Fig. 6's structure (CPTs not checked).

    Parameters
    ----------
    source : sequence of outcomes, PreferenceDatabase or EvidenceCounts
    options, **overrides
        Learner options.

    Returns
    -------
    Window
    """
    db = as_database(source)
    counts = source if isinstance(source, EvidenceCounts) else EvidenceCounts(db)
    mismatches: list = []
    rectangles, cells, fewest = _scan(counts, _options_of(options, overrides), mismatches)
    return Window(rectangles, cells, fewest, mismatches)


def table2_holds(source, options: LearningOptions | None = None, **overrides) -> bool:
    """Whether Alg. 3 on Fig. 6's parents gives Table 2's printed rows and the optimum (no thresholds)."""
    return _alpha_free_problems(as_database(source), _options_of(options, overrides), orders=False) == 0


def learner_windows(source, options: LearningOptions | None = None, **overrides) -> tuple[Window, Window, bool]:
    """What the learner gives over all (alpha1, alpha2), from one scan of the cells.

    Takes the arguments of :func:`structure_window`.

    Returns
    -------
    reproduction : Window
        ``reproduction_window(source, options, orders=False)``.
    structure : Window
        ``structure_window(source, options)``.
    table2 : bool
        ``table2_holds(source, options)``.

    Examples
    --------
    >>> ranking = ["000001111", "111111111", "000000111"]
    >>> found = learner_windows(ranking)
    >>> found[0] == reproduction_window(ranking, orders=False), found[1] == structure_window(ranking)
    (True, True)
    """
    db = as_database(source)
    counts = source if isinstance(source, EvidenceCounts) else EvidenceCounts(db)
    opts = _options_of(options, overrides)
    mismatches: list = []
    rectangles, cells, fewest = _scan(counts, opts, mismatches)
    other = _alpha_free_problems(db, opts, orders=False)
    return (Window(rectangles if other == 0 else [], cells, fewest),
            Window(rectangles, cells, fewest, mismatches), other == 0)


def reproduction_window(source, options: LearningOptions | None = None, orders: bool = True,
                        **overrides) -> Window:
    """Every (alpha1, alpha2) at which :func:`check_reproduction` is ok, computed exactly.

    Parameters
    ----------
    source : sequence of outcomes, PreferenceDatabase or EvidenceCounts
        A best-first ranking or a database of judgments.
    options, **overrides
        Learner options (strict tests are assumed for the cell argument; a
        non-strict reading raises InputError).
    orders : bool
        Also require Table 1's and Fig. 4's comparisons (default).

    Returns
    -------
    Window
        Empty when no threshold reproduces the paper (or the orders fail).

    Examples
    --------
    >>> reproduction_window(["000001111", "111111111", "000000111"]).area
    0.0
    """
    return reproduction_distance(source, options, orders, **overrides).window
