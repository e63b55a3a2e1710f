"""Alg. 3: the CPT of every attribute given its parents, and the forward sweep to the optimum.

The literal rule compares, for each CPT row (a parent assignment), four sums
over all comparisons: ``Sum(Pi=v|T_g)`` counts the preferred outcomes with
``Pi = v`` and ``Sum(Pi=v|T_b)`` the less-preferred ones (stored as
``sum_g0, sum_g1, sum_b0, sum_b1``; not to be confused with Alg. 2's score
``g1``).  ``Sum(0|T_g) > Sum(1|T_b)`` gives ``0 ≻ 1``, ``Sum(1|T_g) >
Sum(0|T_b)`` gives ``1 ≻ 0``; both or neither flag the row, which is then
left out of the CPT (erratum ``learning-alg3-sums``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Mapping, Sequence

import networkx as nx
import numpy as np

from cpnet_lab.cpnet.draw import preference_text
from cpnet_lab.errors import LearningError
from cpnet_lab.learning._docs import fill_doc
from cpnet_lab.learning.definitions import check_database
from cpnet_lab.learning.options import LearningOptions, resolve_options
from cpnet_lab.learning.preferences import PreferenceDatabase

__all__ = ["CPTRow", "CPTResult", "SUM_KEYS", "MAX_PARENTS", "learn_cpt", "literal_verdict", "vote_verdict",
           "row_preference", "topological_order", "optimal_sweep"]

#: Most parents an attribute may have in :func:`learn_cpt`: its CPT has ``2 ** parents`` rows.
MAX_PARENTS = 20

#: Keys of the literal rule's counts: Sum(Pi=0|T_g), Sum(Pi=1|T_g), Sum(Pi=0|T_b), Sum(Pi=1|T_b).
SUM_KEYS = ("sum_g0", "sum_g1", "sum_b0", "sum_b1")


@dataclass(frozen=True)
class CPTRow:
    """One row of a learned CPT with the evidence behind it.

    Attributes
    ----------
    variable : str
    condition : dict
        Parent values of the row, ``{}`` for a root.
    preferred : int or None
        The preferred value (``1`` for ``1 ≻ 0``), None when flagged.
    status : str
        ``"ok"``, ``"tie"``, ``"conflict"`` or ``"no evidence"``.
    counts : dict
        The sums the rule compared: literal rule ``sum_g0, sum_g1, sum_b0,
        sum_b1`` (:data:`SUM_KEYS`); vote rule ``wins0, wins1``.
    """

    variable: str
    condition: dict
    preferred: int | None
    status: str
    counts: dict

    @property
    def preference(self) -> str:
        """``"P7 = 1 ≻ P7 = 0"``, or the status in brackets for a flagged row."""
        return row_preference(self.variable, self.preferred, self.status)


def row_preference(variable: str, preferred: int | None, status: str = "flagged") -> str:
    """Table 2's text of a row: ``"P7 = 1 ≻ P7 = 0"``, or ``"(status)"`` when undecided.

    Examples
    --------
    >>> row_preference("P7", 1), row_preference("P7", None, "tie")
    ('P7 = 1 ≻ P7 = 0', '(tie)')
    """
    if preferred is None:
        return f"({status})"
    return preference_text(variable, (preferred, 1 - preferred))


@dataclass
class CPTResult:
    """All CPT rows learned by Alg. 3, in variable then parent-assignment order.

    Attributes
    ----------
    rows : list of CPTRow
    parents : dict
        ``{attribute: [parents]}`` for every attribute.
    options : LearningOptions
    """

    rows: list
    parents: dict
    options: LearningOptions

    def cpt(self) -> dict:
        """The CPTs in :class:`cpnet_lab.cpnet.network.CPNet` format, flagged rows left out.

        Returns
        -------
        dict
            ``{variable: [{"if": {...}, "prefer": [best, worst]}, ...]}``.
        """
        result: dict[str, list] = {}
        for row in self.rows:
            if row.preferred is not None:
                result.setdefault(row.variable, []).append(
                    {"if": dict(row.condition), "prefer": [row.preferred, 1 - row.preferred]})
        return result

    def flagged(self) -> list:
        """The rows with no preference (tie, conflict, no evidence), as CPTRow."""
        return [row for row in self.rows if row.preferred is None]

    def lookup(self, variable: str, condition: Mapping) -> CPTRow:
        """The row of ``variable`` for the parent assignment ``condition``; LearningError if absent."""
        for row in self.rows:
            if row.variable == variable and row.condition == dict(condition):
                return row
        raise LearningError(f"no CPT row of {variable!r} for condition {dict(condition)}")


def literal_verdict(counts: Mapping[str, int]) -> tuple[int | None, str]:
    """Alg. 3's two tests on the four sums: ``(preferred value or None, status)``.

    Examples
    --------
    >>> literal_verdict({"sum_g0": 18, "sum_g1": 27, "sum_b0": 18, "sum_b1": 27})
    (1, 'ok')
    """
    zero_first = counts["sum_g0"] > counts["sum_b1"]
    one_first = counts["sum_g1"] > counts["sum_b0"]
    if zero_first and one_first:
        return None, "conflict"
    if zero_first or one_first:
        return (0 if zero_first else 1), "ok"
    return None, ("no evidence" if sum(counts.values()) == 0 else "tie")


def vote_verdict(counts: Mapping[str, int]) -> tuple[int | None, str]:
    """The pairwise vote: the value that won more comparisons, ``(preferred or None, status)``."""
    if counts["wins0"] != counts["wins1"]:
        return (0 if counts["wins0"] > counts["wins1"] else 1), "ok"
    return None, ("no evidence" if counts["wins0"] == 0 else "tie")


def _assignments(p: int) -> list[tuple[int, ...]]:
    return list(itertools.product((0, 1), repeat=p))


def _check_parents(db: PreferenceDatabase, parents: Mapping) -> None:
    if not isinstance(parents, Mapping):
        raise LearningError(f"parents must be a mapping {{attribute: [parents]}}, got "
                            f"{type(parents).__name__}")
    for child, ps in parents.items():
        if isinstance(ps, (str, bytes)) or not isinstance(ps, (list, tuple)):
            raise LearningError(f"parents[{child!r}] must be a list of attribute names, got {ps!r}")
        if len(ps) > MAX_PARENTS:
            raise LearningError(f"attribute {child!r} has {len(ps)} parents; a CPT has 2 ** parents "
                                f"rows and learn_cpt allows at most MAX_PARENTS = {MAX_PARENTS}")
        for name in [child, *ps]:
            if name not in db.attributes:
                raise LearningError(f"CPT attribute {name!r} is not an attribute of the "
                                    f"database {list(db.attributes)}")
    graph = nx.DiGraph((p, child) for child, ps in parents.items() for p in ps)
    try:
        cycle = nx.find_cycle(graph)
    except nx.NetworkXNoCycle:
        return
    path = " -> ".join(u for u, _ in cycle) + f" -> {cycle[0][0]}"
    raise LearningError(f"learn_cpt: the parent sets contain the cycle {path} (parent -> child); "
                        f"a CP-net's CPTs need an acyclic dependency graph")


def _side_keys(db: PreferenceDatabase, i: int, idx: list[int]):
    """Per comparison and side: parent-assignment code (first parent = highest bit) and
    ``2 * code + own value``, so one bincount gives both value counts of every row."""
    code_g = np.zeros(len(db), dtype=np.int64)
    code_b = np.zeros(len(db), dtype=np.int64)
    for j in idx:
        code_g = (code_g << 1) | db.better[:, j]
        code_b = (code_b << 1) | db.worse[:, j]
    return code_g, code_b, (code_g << 1) | db.better[:, i], (code_b << 1) | db.worse[:, i]


def _row_counts(db: PreferenceDatabase, i: int, idx: list[int], opts: LearningOptions):
    """One counts dict per parent assignment of attribute ``i`` under the options' rule."""
    size = 1 << len(idx)
    code_g, code_b, key_g, key_b = _side_keys(db, i, idx)
    if opts.cpt_rule == "pairwise_vote":
        keep = (db.better[:, i] != db.worse[:, i]) & (code_g == code_b)
        wins = np.bincount(key_g[keep], minlength=2 * size).reshape(size, 2).tolist()
        return [{"wins0": w[0], "wins1": w[1]} for w in wins]
    if opts.cpt_condition == "both":
        same = code_g == code_b
        key_g, key_b = key_g[same], key_b[same]
    g = np.bincount(key_g, minlength=2 * size).reshape(size, 2).tolist()
    b = np.bincount(key_b, minlength=2 * size).reshape(size, 2).tolist()
    return [dict(zip(SUM_KEYS, (g[k][0], g[k][1], b[k][0], b[k][1]))) for k in range(size)]


@fill_doc
def learn_cpt(db: PreferenceDatabase, parents: Mapping[str, Sequence[str]],
              options: LearningOptions | None = None, **overrides) -> CPTResult:
    """Alg. 3: the CPT of every attribute given its parents.

    Parameters
    ----------
    %(db)s
    parents : mapping
        ``{attribute: [parents]}``; attributes missing from it are roots.
    %(options)s

    Returns
    -------
    CPTResult
        One row per attribute and parent assignment (``2**len(parents)`` rows),
        assignments in ``itertools.product`` order.

    Raises
    ------
    LearningError
        A parent or child name that is not an attribute of the database, more
        than :data:`MAX_PARENTS` parents, or parent sets that form a cycle (the
        message names it).

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> row = learn_cpt(db, {}).lookup("P1", {})
    >>> row.counts, row.preference
    ({'sum_g0': 3, 'sum_g1': 7, 'sum_b0': 5, 'sum_b1': 5}, 'P1 = 1 ≻ P1 = 0')
    """
    check_database(db)
    opts = resolve_options(options, overrides)
    _check_parents(db, parents)
    names = db.attributes
    full_parents = {a: list(parents.get(a, [])) for a in names}
    verdict = literal_verdict if opts.cpt_rule == "literal" else vote_verdict
    rows = []
    for i, name in enumerate(names):
        ps = full_parents[name]
        per_row = _row_counts(db, i, [names.index(p) for p in ps], opts)
        for assignment, counts in zip(_assignments(len(ps)), per_row):
            preferred, status = verdict(counts)
            rows.append(CPTRow(name, dict(zip(ps, assignment)), preferred, status, counts))
    return CPTResult(rows, full_parents, opts)


def topological_order(parents: Mapping[str, Sequence[str]], names: Sequence[str]) -> list[str]:
    """Parents before children, ties in the order of ``names`` (networkx).

    Examples
    --------
    >>> topological_order({"A": ["C"], "B": []}, ["A", "B", "C"])
    ['B', 'C', 'A']
    """
    index = {a: i for i, a in enumerate(names)}
    graph = nx.DiGraph()
    graph.add_nodes_from(names)
    graph.add_edges_from((p, child) for child, ps in parents.items() for p in ps)
    try:
        return list(nx.lexicographical_topological_sort(graph, key=index.__getitem__))
    except nx.NetworkXUnfeasible:
        raise LearningError(f"the parent sets contain a cycle: {nx.find_cycle(graph)}") from None


def optimal_sweep(cpt: CPTResult, names: Sequence[str]) -> dict[str, int | None]:
    """The forward sweep of an acyclic CP-net: each attribute takes its preferred value
    given its parents' values, in topological order.

    Parameters
    ----------
    cpt : CPTResult
    names : sequence of str
        All attribute names (attributes without parents are roots).

    Returns
    -------
    dict
        ``{attribute: 0, 1 or None}``; None where the row needed is flagged
        (and below it, where a parent is None).
    """
    table = {(row.variable, tuple(sorted(row.condition.items()))): row for row in cpt.rows}
    values: dict[str, int | None] = {}
    for name in topological_order(cpt.parents, names):
        ps = cpt.parents.get(name, [])
        if any(values[p] is None for p in ps):
            values[name] = None
            continue
        values[name] = table[(name, tuple(sorted((p, values[p]) for p in ps)))].preferred
    return {name: values[name] for name in names}
