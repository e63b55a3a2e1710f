"""Binary acyclic CP-nets as arrays, and a second, consistency-based learner.

This module supports :mod:`cpnet_lab.validation.experiments`, the entry module of the
validation stage; import from there.  It holds

* :class:`TableNet`, a binary acyclic CP-net stored as parent index tuples and
  one preferred-value array per variable, fast enough to orient thousands of
  comparisons per millisecond.  It converts to and from the
  :class:`cpnet_lab.cpnet.network.CPNet` dictionary format, so every metric accepts the
  output of any learner;
* :func:`learn_consistent_cpnet`, a learner in the line of Dimopoulos, Michael
  and Athienitou (IJCAI 2009, "Ceteris paribus preference elicitation with
  predictive guarantees"): it builds an acyclic CP-net of in-degree at most
  ``max_parents`` layer by layer, placing at each step a variable whose
  examples can be explained by the smallest parent set drawn from the
  variables already placed.

Footing of the learner
----------------------
Lemma (proved in the docstring of :func:`learn_consistent_cpnet`): if an
acyclic CP-net entails ``o > o'`` and ``X`` is a variable on which the two
outcomes differ while they agree on every ancestor of ``X``, then the CPT of
``X`` prefers ``o[X]`` to ``o'[X]`` in the parent context of ``o``.  For a swap
comparison (one differing variable) the condition is also sufficient, so on
swap data the learner returns a net that *entails* every comparison whenever a
net of in-degree ``<= max_parents`` does; on general comparisons it returns a
net whose ordering query (see :meth:`TableNet.orient`) reproduces every
comparison whenever one exists.  The greedy layering never gets stuck when a
consistent net exists (Dimopoulos et al.'s argument), but the parent sets it
picks are smallest per layer, not globally smallest: that problem is NP-hard
(same paper).  With noisy data ``tolerance`` admits a fraction of violated
examples per variable.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import CPNetError, CyclicCPNetError, InputError, LearningError

__all__ = [
    "TableNet",
    "Comparisons",
    "learn_consistent_cpnet",
    "ERRATA",
]

ERRATA = (
    Erratum(
        key="validation-consistency-learner-nonswap",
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
        key="validation-consistency-learner-defaults",
        where="beyond the paper (second learner)",
        kind="interpretation",
        paper="a consistent net must orient every example; contexts never seen are unconstrained",
        ours=("a CPT row with no example copies the variable's majority preference over all its "
              "examples, 1 > 0 on a tie; with tolerance > 0 each context takes its majority value"),
        why="keeps the learned CPT complete so the optimum and every comparison are defined",
    ),
)


def _names(attributes, what="attributes") -> tuple[str, ...]:
    names = tuple(attributes)
    if not names:
        raise InputError(f"{what} must name at least one variable")
    if any(not isinstance(a, str) or not a for a in names):
        raise InputError(f"{what} must be non-empty strings, got {names!r}")
    if len(set(names)) != len(names):
        raise InputError(f"{what} has duplicate names: {names!r}")
    return names


def _binary_matrix(values, n_columns: int, field_name: str) -> np.ndarray:
    array = np.asarray(values)
    if array.ndim == 1 and n_columns and array.size == 0:
        array = array.reshape(0, n_columns)
    if array.ndim != 2 or array.shape[1] != n_columns:
        raise InputError(f"{field_name} must have shape (m, {n_columns}), got {array.shape}")
    if array.size and not np.isin(array, (0, 1)).all():
        bad = array[~np.isin(array, (0, 1))].ravel()[0]
        raise InputError(f"{field_name} must hold only 0 and 1, found {bad!r}")
    return array.astype(np.int8)


@dataclass(frozen=True, eq=False)
class Comparisons:
    """A set of pairwise comparisons of binary outcomes, ``better[r] > worse[r]``.

    Attributes
    ----------
    better, worse : numpy.ndarray of int8, shape (m, n)
        Row ``r`` says outcome ``better[r]`` is preferred to ``worse[r]``.
    attributes : tuple of str
        The ``n`` variable names, in column order.

    The arrays are copied and made read-only on construction, so nothing a
    caller passes in is ever modified.
    """

    better: np.ndarray
    worse: np.ndarray
    attributes: tuple

    def __post_init__(self):
        names = _names(self.attributes)
        better = _binary_matrix(self.better, len(names), "better").copy()
        worse = _binary_matrix(self.worse, len(names), "worse").copy()
        if better.shape != worse.shape:
            raise InputError(f"better has {better.shape[0]} rows but worse has {worse.shape[0]}")
        equal = np.flatnonzero((better == worse).all(axis=1))
        if equal.size:
            raise InputError(f"comparison {int(equal[0])} compares an outcome with itself")
        better.flags.writeable = False
        worse.flags.writeable = False
        object.__setattr__(self, "attributes", names)
        object.__setattr__(self, "better", better)
        object.__setattr__(self, "worse", worse)

    def __len__(self) -> int:
        return int(self.better.shape[0])

    @property
    def n_variables(self) -> int:
        """Number of attributes ``n``."""
        return len(self.attributes)

    def subset(self, rows) -> "Comparisons":
        """Return the comparisons at integer or boolean index ``rows`` (a new object).

        Parameters
        ----------
        rows : array_like of int or bool

        Returns
        -------
        Comparisons
        """
        rows = np.asarray(rows)
        return Comparisons(self.better[rows], self.worse[rows], self.attributes)

    def concat(self, other: "Comparisons") -> "Comparisons":
        """Return ``self`` followed by ``other`` (same attributes required).

        Parameters
        ----------
        other : Comparisons

        Returns
        -------
        Comparisons
        """
        if other.attributes != self.attributes:
            raise InputError(f"cannot join comparisons over {self.attributes} and {other.attributes}")
        return Comparisons(np.vstack([self.better, other.better]),
                           np.vstack([self.worse, other.worse]), self.attributes)

    def is_swap(self) -> np.ndarray:
        """Boolean array, shape (m,): True where the two outcomes differ in exactly one variable.

        Returns
        -------
        numpy.ndarray of bool, shape (m,)
        """
        return (self.better != self.worse).sum(axis=1) == 1


def _context_codes(outcomes: np.ndarray, parent_indices) -> np.ndarray:
    """Integer code ``sum_j outcomes[:, p_j] << j`` of each row's parent context."""
    if len(parent_indices) == 0:
        return np.zeros(outcomes.shape[0], dtype=np.int64)
    weights = np.left_shift(1, np.arange(len(parent_indices), dtype=np.int64))
    return outcomes[:, list(parent_indices)].astype(np.int64) @ weights


@dataclass(frozen=True, eq=False)
class TableNet:
    """A binary CP-net stored as arrays.

    Attributes
    ----------
    variables : tuple of str
        Variable names; outcomes are 0/1 vectors in this order.
    parents : tuple of tuple of int
        ``parents[i]`` are the indices of the parents of variable ``i``.
    tables : tuple of numpy.ndarray of int8
        ``tables[i][c]`` is the preferred value (0 or 1) of variable ``i`` in
        the parent context with code ``c = sum_j o[parents[i][j]] << j``, or
        ``-1`` where the CPT says nothing (incomplete nets).
    """

    variables: tuple
    parents: tuple
    tables: tuple = field(repr=False)

    def __post_init__(self):
        names = _names(self.variables, "variables")
        n = len(names)
        if len(self.parents) != n or len(self.tables) != n:
            raise CPNetError(f"need one parent tuple and one table per variable ({n}), got "
                             f"{len(self.parents)} and {len(self.tables)}")
        parents, tables = [], []
        for i, (pa, table) in enumerate(zip(self.parents, self.tables)):
            pa = tuple(int(p) for p in pa)
            if any(p < 0 or p >= n or p == i for p in pa) or len(set(pa)) != len(pa):
                raise CPNetError(f"parents of {names[i]!r} must be distinct indices of other variables, got {pa}")
            table = np.asarray(table, dtype=np.int8).copy()
            if table.shape != (2 ** len(pa),) or not np.isin(table, (-1, 0, 1)).all():
                raise CPNetError(f"table of {names[i]!r} must be 2**{len(pa)} entries in {{-1, 0, 1}}")
            table.flags.writeable = False
            parents.append(pa)
            tables.append(table)
        object.__setattr__(self, "variables", names)
        object.__setattr__(self, "parents", tuple(parents))
        object.__setattr__(self, "tables", tuple(tables))

    # ------------------------------------------------------------------ structure
    @property
    def n(self) -> int:
        """Number of variables."""
        return len(self.variables)

    def edges(self) -> set[tuple[int, int]]:
        """Directed edges ``(parent_index, child_index)``.

        Returns
        -------
        set of (int, int)
        """
        return {(p, i) for i, pa in enumerate(self.parents) for p in pa}

    def named_edges(self) -> set[tuple[str, str]]:
        """Directed edges as ``(parent_name, child_name)``.

        Returns
        -------
        set of (str, str)
        """
        return {(self.variables[p], self.variables[c]) for p, c in self.edges()}

    def order(self) -> tuple[int, ...]:
        """Canonical topological order (Kahn's algorithm, smallest index first).

        Returns
        -------
        tuple of int

        Raises
        ------
        CyclicCPNetError
            If the dependency graph has a cycle.
        """
        indegree = [len(pa) for pa in self.parents]
        children = [[] for _ in range(self.n)]
        for p, c in sorted(self.edges()):
            children[p].append(c)
        ready = sorted(i for i in range(self.n) if indegree[i] == 0)
        order = []
        while ready:
            node = ready.pop(0)
            order.append(node)
            for c in children[node]:
                indegree[c] -= 1
                if indegree[c] == 0:
                    ready.append(c)
            ready.sort()
        if len(order) != self.n:
            stuck = [self.variables[i] for i in range(self.n) if i not in order]
            raise CyclicCPNetError(f"the CP-net over {self.variables} has a cycle through {stuck}")
        return tuple(order)

    # ------------------------------------------------------------------ queries
    def preferred(self, outcomes, variable: int) -> np.ndarray:
        """Preferred value of one variable in the parent context of each outcome.

        Parameters
        ----------
        outcomes : array_like of 0/1, shape (m, n)
        variable : int
            Variable index.

        Returns
        -------
        numpy.ndarray of int8, shape (m,)
            0 or 1, or -1 where the CPT row is missing.
        """
        outcomes = np.asarray(outcomes)
        return self.tables[variable][_context_codes(outcomes, self.parents[variable])]

    def orient(self, first, second, order=None) -> np.ndarray:
        """Ordering query: which of two outcomes the net ranks higher.

        At the first variable, in :meth:`order`, on which the outcomes differ,
        they agree on all the variable's ancestors, so the CPT decides.  The
        answer agrees with dominance whenever one outcome dominates the other
        (and is exactly dominance for swaps); for incomparable pairs it is the
        verdict of one linear extension.

        Parameters
        ----------
        first, second : array_like of 0/1, shape (m, n)
        order : sequence of int or str, optional
            A topological order to scan instead of the canonical one (e.g.
            the placement order of :func:`learn_consistent_cpnet`).

        Returns
        -------
        numpy.ndarray of int8, shape (m,)
            ``+1`` if ``first`` is ranked higher, ``-1`` if ``second`` is, ``0``
            if the outcomes are equal or the deciding CPT row is missing.
        """
        first = np.asarray(first)
        second = np.asarray(second)
        verdict = np.zeros(first.shape[0], dtype=np.int8)
        open_rows = np.ones(first.shape[0], dtype=bool)
        for var in self._checked_order(order):
            differs = open_rows & (first[:, var] != second[:, var])
            if not differs.any():
                continue
            rows = np.flatnonzero(differs)
            best = self.preferred(first[rows], var)
            verdict[rows] = np.where(best < 0, 0, np.where(best == first[rows, var], 1, -1))
            open_rows[rows] = False
            if not open_rows.any():
                break
        return verdict

    def _checked_order(self, order) -> tuple[int, ...]:
        if order is None:
            return self.order()
        index = {name: i for i, name in enumerate(self.variables)}
        try:
            order = tuple(index[v] if isinstance(v, str) else int(v) for v in order)
        except KeyError as exc:
            raise CPNetError(f"order names unknown variable {exc.args[0]!r}") from None
        if sorted(order) != list(range(self.n)):
            raise CPNetError(f"order must list each of the {self.n} variables once, got {order}")
        position = {v: i for i, v in enumerate(order)}
        for parent, child in self.edges():
            if position[parent] > position[child]:
                raise CPNetError(f"order puts {self.variables[child]!r} before its parent "
                                 f"{self.variables[parent]!r}: not topological")
        return order

    def optimum(self) -> tuple[np.ndarray, int]:
        """The most preferred outcome, by a forward sweep in topological order.

        Returns
        -------
        outcome : numpy.ndarray of int8, shape (n,)
        undetermined : int
            Number of variables whose CPT row was missing on the sweep (their
            value is set to 0 to continue).
        """
        outcome = np.zeros(self.n, dtype=np.int8)
        undetermined = 0
        for var in self.order():
            best = int(self.preferred(outcome[None, :], var)[0])
            if best < 0:
                undetermined += 1
                best = 0
            outcome[var] = best
        return outcome, undetermined

    def utility_weights(self, rng) -> np.ndarray:
        """Random weights ``w`` with ``w[X] > sum of w over X's children``.

        With them ``u(o) = sum_X w[X] * [o[X] is preferred given o[Pa(X)]]``
        increases on every improving flip (the flip gains ``w[X]`` and loses at
        most the children's weights), so sorting by ``u`` gives a linear
        extension of the order the net induces.

        Parameters
        ----------
        rng : numpy.random.Generator
            From :func:`cpnet_lab.rng.make_rng`.

        Returns
        -------
        numpy.ndarray of float, shape (n,)
        """
        children = [[] for _ in range(self.n)]
        for p, c in self.edges():
            children[p].append(c)
        weights = np.zeros(self.n)
        for var in reversed(self.order()):
            weights[var] = sum(weights[c] for c in children[var]) + rng.uniform(0.5, 1.5)
        return weights

    def utility(self, outcomes, weights) -> np.ndarray:
        """``u(o)`` of :meth:`utility_weights` for each row of ``outcomes``, shape (m,).

        Parameters
        ----------
        outcomes : numpy.ndarray of int, shape (m, n)
            Binary outcomes, one per row.
        weights : numpy.ndarray, shape (n,)
            From :meth:`utility_weights`.

        Returns
        -------
        numpy.ndarray of float, shape (m,)
        """
        outcomes = np.asarray(outcomes)
        total = np.zeros(outcomes.shape[0])
        for var in range(self.n):
            total += weights[var] * (self.preferred(outcomes, var) == outcomes[:, var])
        return total

    # ------------------------------------------------------------------ conversion
    def to_dict(self) -> dict:
        """The :class:`cpnet_lab.cpnet.network.CPNet` dictionary (domains, parents, cpt).

        Returns
        -------
        dict
        """
        domains = {name: [0, 1] for name in self.variables}
        parents = {name: [self.variables[p] for p in pa] for name, pa in zip(self.variables, self.parents)}
        cpt = {}
        for name, pa, table in zip(self.variables, self.parents, self.tables):
            rows = []
            for code, best in enumerate(table):
                if best < 0:
                    continue
                condition = {self.variables[p]: (code >> j) & 1 for j, p in enumerate(pa)}
                rows.append({"if": condition, "prefer": [int(best), 1 - int(best)]})
            cpt[name] = rows
        return {"domains": domains, "parents": parents, "cpt": cpt}

    def is_complete(self) -> bool:
        """True if every CPT row is defined.

        Returns
        -------
        bool
        """
        return all((table >= 0).all() for table in self.tables)

    def to_cpnet(self):
        """Build a :class:`cpnet_lab.cpnet.network.CPNet` (``incomplete=True`` if rows are missing).

        Returns
        -------
        cpnet_lab.cpnet.network.CPNet
        """
        from cpnet_lab.cpnet.network import CPNet

        spec = self.to_dict()
        return CPNet(spec["domains"], spec["parents"], spec["cpt"], incomplete=not self.is_complete())

    @classmethod
    def from_spec(cls, net, variables=None) -> "TableNet":
        """Read a CP-net given as a :class:`TableNet`, a ``CPNet`` or its dictionary.

        Parameters
        ----------
        net : TableNet, CPNet or dict
            A dict needs ``parents`` and ``cpt`` (and ``domains``, each ``[0, 1]``).
            A CPT row ``{"if": {...}, "prefer": [best, worst]}`` may condition on
            a subset of the parents; it then fills every matching context.
        variables : sequence of str, optional
            Variable order to use; default the net's own order.  Must be the
            same set of names.

        Returns
        -------
        TableNet

        Raises
        ------
        CPNetError
            For non-binary domains, unknown names or contradictory rows.
        """
        if isinstance(net, TableNet):
            spec = net.to_dict() if variables is not None else None
            if spec is None:
                return net
        elif isinstance(net, dict):
            spec = net
        elif hasattr(net, "to_dict"):
            spec = net.to_dict()
        else:
            raise CPNetError(f"cannot read a CP-net from a {type(net).__name__}")
        if "parents" not in spec or "cpt" not in spec:
            raise CPNetError("a CP-net dict needs 'parents' and 'cpt' fields")
        own = list(spec.get("domains") or spec["parents"])
        for name in spec["cpt"]:
            if name not in own:
                own.append(name)
        names = tuple(variables) if variables is not None else tuple(own)
        if set(names) != set(own):
            raise CPNetError(f"variables {sorted(names)} do not match the net's {sorted(own)}")
        index = {name: i for i, name in enumerate(names)}
        for name, dom in (spec.get("domains") or {}).items():
            if sorted(dom) != [0, 1]:
                raise CPNetError(f"domain of {name!r} must be [0, 1] for validation, got {dom!r}")
        parents, tables = [], []
        for name in names:
            pa_names = list(spec["parents"].get(name, []))
            unknown = [p for p in pa_names if p not in index]
            if unknown:
                raise CPNetError(f"parents {unknown} of {name!r} are not variables of the net")
            pa = tuple(index[p] for p in pa_names)
            table = np.full(2 ** len(pa), -1, dtype=np.int8)
            for row_number, row in enumerate(spec["cpt"].get(name, [])):
                condition = dict(row.get("if") or {})
                stray = [c for c in condition if c not in pa_names]
                if stray:
                    raise CPNetError(f"cpt[{name!r}][{row_number}] conditions on {stray}, not parents of {name!r}")
                prefer = list(row.get("prefer", []))
                if not prefer or prefer[0] not in (0, 1):
                    raise CPNetError(f"cpt[{name!r}][{row_number}]['prefer'] must start with 0 or 1, got {prefer!r}")
                for code in range(table.size):
                    if all(((code >> j) & 1) == condition[p] for j, p in enumerate(pa_names) if p in condition):
                        if table[code] >= 0 and table[code] != prefer[0]:
                            raise CPNetError(f"cpt[{name!r}] has contradictory rows for context code {code}")
                        table[code] = prefer[0]
            parents.append(pa)
            tables.append(table)
        return cls(names, tuple(parents), tuple(tables))


# ---------------------------------------------------------------------- learner
def _violations(labels: np.ndarray, codes: np.ndarray, n_codes: int):
    """Minority counts per context and the majority table (ties -> -1)."""
    counts = np.bincount(codes * 2 + labels, minlength=2 * n_codes).reshape(n_codes, 2)
    violations = int(counts.min(axis=1).sum())
    table = np.where(counts[:, 1] > counts[:, 0], 1, np.where(counts[:, 0] > counts[:, 1], 0, -1))
    return violations, table.astype(np.int8)


def learn_consistent_cpnet(comparisons: Comparisons, max_parents: int = 2, tolerance: float = 0.0,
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
    comparisons : Comparisons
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
        For a bad ``max_parents`` or ``tolerance``, or data that is not
        :class:`Comparisons`.
    """
    if not isinstance(comparisons, Comparisons):
        raise LearningError(f"learn_consistent_cpnet needs Comparisons, got {type(comparisons).__name__}")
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
                for subset in itertools.combinations(placed, size):
                    codes = _context_codes(better[rows], subset)
                    bad, table = _violations(labels, codes, 2 ** size)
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
