"""A second learner: consistency-based layering (:class:`ConsistencyLearner`).

A learner in the line of Dimopoulos, Michael and Athienitou (IJCAI 2009, "Ceteris
paribus preference elicitation with predictive guarantees"): it builds an acyclic CP-net
of in-degree at most ``max_parents`` layer by layer, placing at each step a variable
whose examples are explained by the smallest parent set drawn from the variables
already placed.

Footing of the consistency learner: if an acyclic CP-net entails ``o > o'`` and ``X``
is a variable on which the outcomes differ while they agree on every ancestor of ``X``,
then the CPT of ``X`` prefers ``o[X]`` in the parent context of ``o`` (proof in
:func:`learn_consistent_cpnet`).  For a swap comparison the condition is also
sufficient, so on swap data the learner returns a net that *entails* every comparison
whenever a net of in-degree ``<= max_parents`` does; on general comparisons the
learned net's ordering query (:meth:`TableNet.orient`) reproduces every comparison
whenever one exists.  The parent sets are smallest per layer, not globally smallest
(that problem is NP-hard); ``tolerance`` admits a fraction of violated examples.
"""

from __future__ import annotations

import itertools

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import LearningError
from cpnet_lab.learning.arrays import Comparisons, TableNet, comparisons_from_database
from cpnet_lab.learning.learner import Learner

__all__ = ["ConsistencyLearner", "learn_consistent_cpnet"]


def _subset_violations(labels: np.ndarray, outcomes: np.ndarray, subsets: list, size: int):
    """Minority counts per context and majority tables (ties -> -1) of ``labels`` for each parent subset.

    The context of a row is ``sum_j outcomes[row, subset[j]] << j``; all subsets have ``size``
    parents.  Returns the violations (list of int, one per subset) and the tables,
    ``(len(subsets), 2**size)`` int8.
    """
    n_codes = 2 ** size
    if size == 0:
        codes = np.zeros((outcomes.shape[0], len(subsets)), dtype=np.int64)
    else:
        weights = np.left_shift(1, np.arange(size, dtype=np.int64))
        codes = outcomes[:, np.asarray(subsets, dtype=np.intp)].astype(np.int64) @ weights     # (rows, subsets)
    index = (np.arange(len(subsets), dtype=np.int64) * n_codes + codes) * 2 + labels[:, None]
    counts = np.bincount(index.ravel(), minlength=len(subsets) * n_codes * 2).reshape(len(subsets), n_codes, 2)
    violations = counts.min(axis=2).sum(axis=1)
    tables = np.where(counts[..., 1] > counts[..., 0], 1, np.where(counts[..., 0] > counts[..., 1], 0, -1))
    return [int(v) for v in violations], tables.astype(np.int8)


def learn_consistent_cpnet(comparisons, max_parents: int = 2, tolerance: float = 0.0,
                           as_cpnet: bool = True):
    """Learn an acyclic binary CP-net of bounded in-degree consistent with comparisons.

    Greedy layering after Dimopoulos, Michael and Athienitou (2009).  Keep a
    set ``S`` of placed variables (initially empty).  A comparison is *active*
    while none of its differing variables is placed.  For an unplaced variable
    ``X`` and a candidate parent set ``U`` of ``S`` with ``|U| <= max_parents``,
    the examples of ``X`` are the active comparisons that differ on ``X``, each
    saying "in context ``o[U]`` prefer ``o[X]``"; their *violations* are the
    minority counts per context.  Each step places the pair ``(X, U)`` with the
    smallest ``|U|`` whose violations are at most ``tolerance`` times the
    number of examples of ``X`` (ties: fewer violations, then lower index),
    with the majority CPT.

    Why it is sound: if an acyclic net entails ``o > o'`` and ``X`` differs
    while no ancestor of ``X`` does, project an improving flipping sequence from
    ``o'`` to ``o`` onto ``X`` and its ancestors: the ancestors start and end
    equal, and an acyclic net has no improving cycle, so they never flip; ``X``
    then flips in one fixed context, hence exactly once, towards its preferred
    value.  At the step placing ``X``, the parents of ``X`` lie in ``S`` and no
    differing variable of an active comparison does, so the learner demands
    exactly this necessary condition.  Completeness: if some net ``N*`` of
    in-degree ``<= max_parents`` meets all conditions, the unplaced variable
    first in ``N*``'s topological order has its ``N*`` parents in ``S`` and is
    consistent with them, so with ``tolerance=0`` the layering never gets stuck.

    Parameters
    ----------
    comparisons : PreferenceDatabase or Comparisons
        The training comparisons (``better[r] > worse[r]``).
    max_parents : int, optional
        In-degree bound ``k >= 0`` (default 2).
    tolerance : float, optional
        Admitted fraction of violated examples per variable, in ``[0, 0.5]``.
        ``0`` (default) is the exact consistency learner; a value near the
        expected noise rate makes it robust to flipped comparisons.  If at
        some step no pair meets the tolerance, the pair with the lowest
        violation rate (largest sets allowed) is placed and counted in
        ``diagnostics["relaxed_steps"]``.
    as_cpnet : bool, optional
        Return a :class:`cpnet_lab.cpnet.network.CPNet` (default) or a :class:`TableNet`.

    Returns
    -------
    CPNet or TableNet
        With attribute ``diagnostics`` (dict): ``order`` (placement order),
        ``violations`` per variable, ``relaxed_steps``, ``consistent``.

    Raises
    ------
    LearningError
        For a bad ``max_parents`` or ``tolerance``, or data that is neither
        a PreferenceDatabase nor :class:`Comparisons`.

    Examples
    --------
    The ranking ``11 > 10 > 00 > 01`` says: prefer ``P1 = 1``, and ``P2`` as ``P1``:

    >>> from cpnet_lab.learning import PreferenceDatabase
    >>> db = PreferenceDatabase.from_ranking(["11", "10", "00", "01"])
    >>> net = learn_consistent_cpnet(db, max_parents=1)
    >>> net, net.parents["P2"], net.diagnostics["consistent"]
    (<CPNet: 2 variables, 1 edge, acyclic>, ('P1',), True)
    """
    if not isinstance(comparisons, Comparisons):
        if not (hasattr(comparisons, "better") and hasattr(comparisons, "worse")):
            raise LearningError(f"learn_consistent_cpnet needs a PreferenceDatabase or Comparisons, "
                                f"got {type(comparisons).__name__}")
        comparisons = comparisons_from_database(comparisons)
    n = comparisons.n_variables
    if isinstance(max_parents, bool) or not isinstance(max_parents, (int, np.integer)) or not 0 <= max_parents < n:
        raise LearningError(f"max_parents must be an integer in [0, {n - 1}] for {n} variables, got {max_parents!r}")
    if not (isinstance(tolerance, (int, float, np.floating)) and 0.0 <= float(tolerance) <= 0.5):
        raise LearningError(f"tolerance must be a fraction in [0, 0.5], got {tolerance!r}")
    better = comparisons.better
    differs = comparisons.better != comparisons.worse
    active = np.ones(len(comparisons), dtype=bool)
    placed: list[int] = []
    parents: dict[int, tuple[int, ...]] = {}
    tables: dict[int, np.ndarray] = {}
    violations_of: dict[int, int] = {}
    relaxed = 0
    while len(placed) < n:
        unplaced = [x for x in range(n) if x not in parents]
        examples = {x: np.flatnonzero(active & differs[:, x]) for x in unplaced}
        choice = None
        fallback = None
        for size in range(0, min(max_parents, len(placed)) + 1):
            for x in unplaced:
                rows = examples[x]
                labels = better[rows, x].astype(np.int64)
                allowed = int(np.floor(float(tolerance) * rows.size + 1e-9))
                subsets = list(itertools.combinations(placed, size))
                violations, subset_tables = _subset_violations(labels, better[rows], subsets, size)
                for subset, bad, table in zip(subsets, violations, subset_tables):
                    rate = bad / rows.size if rows.size else 0.0
                    key = (bad > allowed, size, rate, x)
                    candidate = (key, x, subset, table, bad, labels)
                    if bad <= allowed and (choice is None or key < choice[0]):
                        choice = candidate
                    fkey = (rate, size, x)
                    if fallback is None or fkey < fallback[0]:
                        fallback = (fkey, x, subset, table, bad, labels)
            if choice is not None:
                break
        if choice is None:
            relaxed += 1
            _, x, subset, table, bad, labels = fallback
        else:
            _, x, subset, table, bad, labels = choice
        default = 1 if 2 * int(labels.sum()) >= labels.size else 0
        table = np.where(table < 0, default, table).astype(np.int8)
        parents[x] = tuple(subset)
        tables[x] = table
        violations_of[x] = bad
        placed.append(x)
        active &= ~differs[:, x]
    net = TableNet(comparisons.attributes, tuple(parents[i] for i in range(n)), tuple(tables[i] for i in range(n)))
    diagnostics = {
        "order": [comparisons.attributes[i] for i in placed],
        "violations": {comparisons.attributes[i]: violations_of[i] for i in range(n)},
        "relaxed_steps": relaxed,
        "consistent": sum(violations_of.values()) == 0,
        "max_parents": int(max_parents),
        "tolerance": float(tolerance),
    }
    result = net.to_cpnet() if as_cpnet else net
    try:
        result.diagnostics = diagnostics
    except AttributeError:
        object.__setattr__(result, "diagnostics", diagnostics)
    return result


class ConsistencyLearner(Learner):
    """The consistency learner (:func:`learn_consistent_cpnet`) as a :class:`Learner`.

    Parameters
    ----------
    max_parents : int, optional
        In-degree bound (default 2).
    tolerance : float, optional
        Admitted fraction of violated examples per variable, in ``[0, 0.5]``.

    Attributes
    ----------
    cpnet_ : CPNet
    diagnostics_ : dict
        ``order``, ``violations``, ``relaxed_steps``, ``consistent``, ...

    Examples
    --------
    >>> from cpnet_lab.learning import PreferenceDatabase
    >>> db = PreferenceDatabase.from_ranking(["11", "10", "00", "01"])
    >>> ConsistencyLearner(max_parents=1).fit(db).diagnostics_["order"]
    ['P1', 'P2']
    """

    def __init__(self, max_parents: int = 2, tolerance: float = 0.0):
        self.max_parents, self.tolerance = max_parents, tolerance

    def _fit(self, db):
        net = learn_consistent_cpnet(db, self.max_parents, self.tolerance)
        return net, net.diagnostics


# ---------------------------------------------------------------------- errata
ERRATA = (
    Erratum(
        key="learning-consistency-learner-nonswap",
        where="beyond the paper (second learner); Dimopoulos et al. 2009",
        kind="interpretation",
        paper="Dimopoulos et al. learn acyclic CP-nets from comparisons under an entailment assumption",
        ours=("swap comparisons are used exactly (consistency = entailment); a non-swap comparison "
              "o > o' constrains only the first of its differing variables placed in the layering, "
              "which must prefer o's value in o's parent context"),
        why=("this is a necessary condition of entailment for any acyclic net (the differing "
             "variable has no differing ancestor), and the one the greedy layering can check; "
             "the learned net then reproduces every comparison under the ordering query"),
    ),
    Erratum(
        key="learning-consistency-learner-defaults",
        where="beyond the paper (second learner)",
        kind="interpretation",
        paper="a consistent net must orient every example; contexts never seen are unconstrained",
        ours=("a CPT row with no example copies the variable's majority preference over all its "
              "examples, 1 > 0 on a tie; with tolerance > 0 each context takes its majority value"),
        why="keeps the learned CPT complete so the optimum and every comparison are defined",
    ),
)
