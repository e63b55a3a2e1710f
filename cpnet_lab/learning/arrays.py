"""Binary acyclic CP-nets and pairwise comparisons as arrays.

:class:`TableNet` stores a binary acyclic CP-net as parent index tuples and one
preferred-value array per variable, fast enough to orient thousands of comparisons
per millisecond; it converts to and from the :class:`cpnet_lab.cpnet.network.CPNet`
dictionary format, so every learner's output can be scored the same way (the metrics
of the validation stage read both).  :class:`Comparisons` holds ``m`` comparisons
``better[r] > worse[r]`` of binary outcomes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from cpnet_lab.cpnet.network import CPNet
from cpnet_lab.errors import CPNetError, CyclicCPNetError, InputError
from cpnet_lab.learning.preferences import PreferenceDatabase

__all__ = ["TableNet", "Comparisons", "to_preference_database", "comparisons_from_database"]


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


def _integer(value, name: str, minimum: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise InputError(f"{name} must be >= {minimum}, got {value}")
    return int(value)


def _bits(codes: np.ndarray, n: int) -> np.ndarray:
    """Rows of the ``n`` low bits of each integer code, shape (len(codes), n), int8."""
    return ((codes[:, None] >> np.arange(n, dtype=np.int64)) & 1).astype(np.int8)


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

    Examples
    --------
    >>> from cpnet_lab.learning.arrays import TableNet, Comparisons
    >>> net = TableNet(("A", "B"), ((), (0,)), ((1,), (0, 1)))   # A: prefer 1; B copies A
    >>> sorted(net.named_edges())
    [('A', 'B')]
    >>> net.optimum()[0].tolist()
    [1, 1]
    >>> pairs = Comparisons([[1, 1]], [[0, 1]], ("A", "B"))
    >>> net.orient(pairs.better, pairs.worse).tolist()
    [1]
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
        """Canonical topological order: among the ready variables, the smallest index first.

        Returns
        -------
        tuple of int

        Raises
        ------
        CyclicCPNetError
            If the dependency graph has a cycle.
        """
        graph = nx.DiGraph()
        graph.add_nodes_from(range(self.n))
        graph.add_edges_from(self.edges())
        try:
            return tuple(nx.lexicographical_topological_sort(graph))
        except nx.NetworkXUnfeasible:
            cycle = [self.variables[p] for p, _ in nx.find_cycle(graph)]
            raise CyclicCPNetError(f"the CP-net over {self.variables} has a cycle through {cycle}") from None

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
            if variables is None or tuple(variables) == net.variables:
                return net
            spec = net.to_dict()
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
                raise CPNetError(f"domain of {name!r} must be [0, 1] for a TableNet, got {dom!r}")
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


def to_preference_database(comparisons: Comparisons):
    """Convert :class:`Comparisons` to a :class:`cpnet_lab.learning.preferences.PreferenceDatabase`.

    Parameters
    ----------
    comparisons : Comparisons

    Returns
    -------
    cpnet_lab.learning.preferences.PreferenceDatabase
    """
    if not isinstance(comparisons, Comparisons):
        raise InputError(f"to_preference_database needs Comparisons, got {type(comparisons).__name__}")
    return PreferenceDatabase(comparisons.better, comparisons.worse, attributes=comparisons.attributes)


def comparisons_from_database(database) -> Comparisons:
    """Convert a :class:`cpnet_lab.learning.preferences.PreferenceDatabase` (or Comparisons) to :class:`Comparisons`.

    Parameters
    ----------
    database : PreferenceDatabase or Comparisons

    Returns
    -------
    Comparisons
    """
    if isinstance(database, Comparisons):
        return database
    for field_name in ("better", "worse", "attributes"):
        if not hasattr(database, field_name):
            raise InputError(f"{type(database).__name__} has no {field_name!r}: not a preference database")
    return Comparisons(database.better, database.worse, tuple(database.attributes))


def _as_table(net, variables=None) -> TableNet:
    """Read any CP-net form as a :class:`TableNet`; unreadable input raises InputError."""
    try:
        return TableNet.from_spec(net, variables=variables)
    except InputError:
        raise
    except (KeyError, TypeError, AttributeError) as exc:
        raise InputError(f"cannot read a CP-net from {type(net).__name__}: {exc}") from exc
