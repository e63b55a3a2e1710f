"""Conditional preference networks (CP-nets): variables, CPTs, outcomes and the forward sweep.

A CP-net (Boutilier, Brafman, Domshlak, Hoos & Poole, JAIR 21, 2004 — ref. [17]
of the paper) has variables with finite domains, a parent set per variable and,
per variable, a conditional preference table (CPT) giving for every assignment
of the parents a total order of the variable's domain, best first.  Read
*ceteris paribus*, each row says: with the parents so, and everything else
equal, the earlier value is preferred.  One outcome dominates another iff a
sequence of *improving flips* (change one variable to a value its CPT row
prefers, all else fixed) leads from the worse to the better.

The dictionary form (used by :meth:`CPNet.from_dict`, :meth:`CPNet.to_dict`
and the JSON files)::

    {"domains": {"S": ["f", "v"], "W": ["w", "r"]},
     "parents": {"S": [], "W": ["S"]},
     "cpt": {"S": [{"if": {}, "prefer": ["f", "v"]}],
             "W": [{"if": {"S": "f"}, "prefer": ["w", "r"]},
                   {"if": {"S": "v"}, "prefer": ["r", "w"]}]}}

Domain values are ints (the paper's binary 0/1) or strings.  Outcomes are
dicts ``{var: value}``; every method taking an outcome also accepts a sequence
(tuple, list, 1-D NumPy array) in :attr:`CPNet.variables` order.  Values are
matched with Python equality, so NumPy integers (and ``True``/``1.0``) match
the int value ``1``; returned outcomes always carry the domain's own values.

Dominance testing lives in :mod:`cpnet_lab.cpnet.dominance`, the orders and
the consistency check in :mod:`cpnet_lab.cpnet.ordering`, file formats in
:mod:`cpnet_lab.cpnet.io`, drawing in :mod:`cpnet_lab.cpnet.draw`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import networkx as nx
import numpy as np

from cpnet_lab.cpnet import dominance, display, ordering, tables
from cpnet_lab.cpnet.tables import MAX_CPT_ROWS, format_condition
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import CPNetError, CyclicCPNetError

__all__ = ["CPNet", "ERRATA"]


class CPNet:
    """A CP-net over finite-domain variables.

    Construction, validation and every query run in time linear in the size
    of the net (a CPT stores only the rows it has).

    Parameters
    ----------
    domains : mapping of str to sequence
        ``{var: [value, ...]}`` in variable order; values are ints or strings,
        at least one per variable, no duplicates.
    parents : mapping of str to sequence of str
        ``{var: [parent, ...]}``; a variable left out has no parents.  Cycles are
        allowed (the net is then only representable, see :meth:`is_acyclic`).
    cpt : mapping of str to sequence of mapping
        ``{var: [{"if": {parent: value}, "prefer": [best, ..., worst]}, ...]}``.
        Each ``"if"`` assigns exactly the variable's parents; each ``"prefer"``
        is a permutation of the domain.
    incomplete : bool, optional
        Allow CPT rows to be missing (counted by :meth:`n_missing_rows`).  A
        missing row states no preference: it allows no improving flip.
    name : str, optional
        A label, kept by :meth:`to_dict` and the JSON files.

    Attributes
    ----------
    variables : tuple of str
        The variables, in order.
    incomplete : bool
        Whether missing CPT rows are allowed.
    name : str or None

    Raises
    ------
    CPNetError
        For an empty domain, unknown variables or values, a self-parent, a
        non-permutation preference, duplicate or contradictory rows, a condition
        that does not assign exactly the parents, a complete CPT of more than
        :data:`~cpnet_lab.cpnet.tables.MAX_CPT_ROWS` rows, or (unless
        ``incomplete``) a missing row.

    Notes
    -----
    Arbitrary attributes may be attached to a net (the learner sets
    ``net.diagnostics``).  ``==`` compares variables, domains, parent sets and
    CPTs (not ``name`` nor ``incomplete``).

    Examples
    --------
    >>> net = CPNet({"S": ["f", "v"], "W": ["w", "r"]}, {"W": ["S"]},
    ...             {"S": [{"if": {}, "prefer": ["f", "v"]}],
    ...              "W": [{"if": {"S": "f"}, "prefer": ["w", "r"]},
    ...                    {"if": {"S": "v"}, "prefer": ["r", "w"]}]})
    >>> net
    <CPNet: 2 variables, 1 edge, acyclic>
    >>> net.optimal_outcome()
    {'S': 'f', 'W': 'w'}
    >>> net.preference("W", {"S": "v"})
    ('r', 'w')
    """

    def __init__(self, domains, parents, cpt, incomplete=False, name=None):
        self.incomplete = tables.check_flag(incomplete, "incomplete")
        if name is not None and not isinstance(name, str):
            raise CPNetError(f"name must be a string or None, got {name!r}")
        self.name = name
        self.variables, self._dom, self._val_index = tables.build_domains(domains)
        self._index = {v: i for i, v in enumerate(self.variables)}
        self._size = tuple(len(d) for d in self._dom)
        self._par, self._mult, self._nrows = tables.build_parents(parents, self._index, self._size,
                                                                  self.incomplete)
        self._rows = tables.build_rows(cpt, self, self.incomplete)
        self._finish()

    def _finish(self):
        n = len(self.variables)
        # _pos[i][k][v] = rank of value v in row k (0 = best); rows absent from _rows are absent here
        cache = {}
        self._pos = tuple({k: tables.positions(order, cache) for k, order in rows.items()}
                          for rows in self._rows)
        children = [[] for _ in range(n)]
        for i, ps in enumerate(self._par):
            for j in ps:
                children[j].append(i)
        self._children = tuple(tuple(c) for c in children)
        self._igraph = nx.DiGraph()
        self._igraph.add_nodes_from(range(n))
        self._igraph.add_edges_from(self._edge_pairs())
        try:      # any topological order serves the sweep and the searches
            self._topo = tuple(nx.topological_sort(self._igraph))
        except nx.NetworkXUnfeasible:
            self._topo = None
        self._lex_topo = None
        self._acyclic = self._topo is not None
        if self._acyclic:
            rank = [0] * n
            for r, i in enumerate(self._topo):
                rank[i] = r
            self._topo_rank = tuple(rank)
            self._weight = ordering.penalty_weights(self._topo, self._children, self._size)

    def _edge_pairs(self):
        """Edges parent -> child as index pairs."""
        return ((j, i) for i, ps in enumerate(self._par) for j in ps)

    def _condition(self, i, k):
        """Parent assignment (dict of values) of row ``k`` of variable ``i``."""
        cond = {}
        for j, m in zip(self._par[i], self._mult[i]):
            cond[self.variables[j]] = self._dom[j][(k // m) % self._size[j]]
        return cond

    def _var_index(self, var, where):
        return tables.var_index(self._index, var, where)

    def _value_index(self, i, value, where):
        return tables.value_index(self.variables[i], self._val_index[i], value, where)

    # ------------------------------------------------------------------ dictionary form
    @classmethod
    def from_dict(cls, d, incomplete=None):
        """Build a net from the dictionary form.

        Parameters
        ----------
        d : mapping
            Keys ``"domains"``, ``"parents"``, ``"cpt"`` and optionally
            ``"name"`` (str) and ``"incomplete"`` (bool).
        incomplete : bool, optional
            Overrides ``d["incomplete"]`` (default False).

        Returns
        -------
        CPNet

        Examples
        --------
        >>> net = CPNet.from_dict({"domains": {"A": [0, 1]}, "parents": {},
        ...                        "cpt": {"A": [{"if": {}, "prefer": [1, 0]}]}})
        >>> net.to_dict()["cpt"]
        {'A': [{'if': {}, 'prefer': [1, 0]}]}
        """
        if not isinstance(d, Mapping):
            raise CPNetError(f"a CP-net dictionary must be a mapping, got {type(d).__name__}")
        required = {"domains", "parents", "cpt"}
        missing = required - set(d)
        if missing:
            raise CPNetError(f"CP-net dictionary lacks key(s) {sorted(missing)}")
        unknown = set(d) - required - {"name", "incomplete"}
        if unknown:
            raise CPNetError(f"CP-net dictionary has unknown key(s) {sorted(map(str, unknown))}")
        flag = tables.check_flag(d.get("incomplete", False), "'incomplete'")
        if incomplete is not None:
            flag = tables.check_flag(incomplete, "incomplete")
        return cls(d["domains"], d["parents"], d["cpt"], incomplete=flag, name=d.get("name"))

    def to_dict(self):
        """Return the dictionary form (fresh lists; plain ints and strings).

        ``"name"`` is included when set and ``"incomplete": True`` when the net
        was built incomplete, so :meth:`from_dict` rebuilds an equal net.

        Returns
        -------
        dict
            ``domains``, ``parents``, ``cpt`` (and ``name``, ``incomplete``);
            rows of a variable in mixed-radix order of the parents' values.
        """
        out = {}
        if self.name is not None:
            out["name"] = self.name
        if self.incomplete:
            out["incomplete"] = True
        out["domains"] = {v: list(self._dom[i]) for i, v in enumerate(self.variables)}
        out["parents"] = {v: [self.variables[j] for j in self._par[i]] for i, v in enumerate(self.variables)}
        out["cpt"] = {v: [{"if": self._condition(i, k), "prefer": [self._dom[i][x] for x in self._rows[i][k]]}
                          for k in sorted(self._rows[i])]
                      for i, v in enumerate(self.variables)}
        return out

    # ------------------------------------------------------------------ files
    @classmethod
    def read_json(cls, path, incomplete=None):
        """Read a net from a JSON file in the dictionary form.

        The file is read by :func:`cpnet_lab.cpnet.io.read_json_dict` and the
        net built by :func:`cpnet_lab.cpnet.io.net_from_file` (their docs list
        the :class:`~cpnet_lab.errors.DataFileError` cases).  ``incomplete``
        allows missing CPT rows; None (default) takes the file's
        ``"incomplete"`` flag.
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.net_from_file(cls, cpnet_io.read_json_dict(path), path, incomplete)

    def write_json(self, path, overwrite=False):
        """Write the dictionary form to ``path`` as UTF-8 JSON; return the path.

        ``overwrite`` and the errors as :func:`cpnet_lab.cpnet.io.write_json_dict`.
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.write_json_dict(self.to_dict(), path, overwrite=overwrite)

    @classmethod
    def read_xml(cls, path, incomplete=False):
        """Read a net from a CRISNER/GenCPnet XML ``PREFERENCE-SPECIFICATION`` file.

        The file is read by :func:`cpnet_lab.cpnet.io.read_xml_dict` and the
        net built by :func:`cpnet_lab.cpnet.io.net_from_file` (their docs list
        the :class:`~cpnet_lab.errors.DataFileError` cases).  ``incomplete``
        allows missing CPT rows (default False).
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.net_from_file(cls, cpnet_io.read_xml_dict(path), path, incomplete)

    def write_xml(self, path, overwrite=False):
        """Write the net as CRISNER XML; return the path.

        ``overwrite`` and the errors as :func:`cpnet_lab.cpnet.io.write_xml_dict`.
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.write_xml_dict(self.to_dict(), path, overwrite=overwrite)

    # ------------------------------------------------------------------ structure
    @property
    def domains(self):
        """dict of str to tuple: the domain of each variable, in variable order."""
        return dict(zip(self.variables, self._dom))

    @property
    def parents(self):
        """dict of str to tuple of str: the parents of each variable."""
        names = self.variables
        return {v: tuple(names[j] for j in self._par[i]) for i, v in enumerate(names)}

    @property
    def graph(self):
        """networkx.DiGraph: the dependency graph, edges parent -> child (a fresh copy)."""
        return nx.relabel_nodes(self._igraph, dict(enumerate(self.variables)), copy=True)

    @property
    def n_outcomes(self):
        """int: the number of outcomes, the product of the domain sizes."""
        return math.prod(self._size)

    def topological_order(self):
        """Variables in topological order, ties broken by variable order.

        Returns
        -------
        tuple of str

        Raises
        ------
        CyclicCPNetError
            If the dependency graph has a cycle.
        """
        self._require_acyclic("topological_order")
        if self._lex_topo is None:
            self._lex_topo = tuple(self.variables[i] for i in nx.lexicographical_topological_sort(self._igraph))
        return self._lex_topo

    def is_acyclic(self):
        """True iff the dependency graph has no directed cycle."""
        return self._acyclic

    def n_missing_rows(self):
        """int: the number of CPT rows an incomplete net lacks (0 for a complete net)."""
        return sum(n - len(rows) for n, rows in zip(self._nrows, self._rows))

    def missing_rows(self, limit=MAX_CPT_ROWS):
        """CPT rows absent from an incomplete net.

        Parameters
        ----------
        limit : int, optional
            Refuse to list more than this many rows (see :meth:`n_missing_rows`).

        Returns
        -------
        list of (str, dict)
            ``(variable, {parent: value})`` in variable order, rows of one
            variable in mixed-radix order of the parent values (first parent
            slowest).  Empty for a complete net.

        Raises
        ------
        CPNetError
            If more than ``limit`` rows are missing.
        """
        limit = tables.as_count(limit, "limit")
        count = self.n_missing_rows()
        if count > limit:
            raise CPNetError(f"missing_rows: {count} rows are missing, more than limit={limit}; "
                             f"n_missing_rows() gives the count")
        return [(v, self._condition(i, k)) for i, v in enumerate(self.variables)
                for k in range(self._nrows[i]) if k not in self._rows[i]]

    def preference(self, var, parent_assignment=None):
        """The CPT row of ``var`` for an assignment of its parents.

        Parameters
        ----------
        var : str
        parent_assignment : mapping or sequence, optional
            ``{parent: value}`` covering every parent (other variables of the
            net are ignored, so a whole outcome works), or the parents' values
            in ``net.parents[var]`` order.  None or ``{}`` for no parents.

        Returns
        -------
        tuple
            The domain of ``var``, best first.

        Raises
        ------
        CPNetError
            Unknown variable or value, a parent not assigned, or no such row in
            an incomplete net.
        """
        i = self._var_index(var, "preference")
        ps = self._par[i]
        where = f"preference({var!r})"
        if parent_assignment is None:
            parent_assignment = {}
        if isinstance(parent_assignment, Mapping):
            for p in parent_assignment:
                self._var_index(p, where)
            missing = [self.variables[j] for j in ps if self.variables[j] not in parent_assignment]
            if missing:
                raise CPNetError(f"{where}: parent(s) {missing} not assigned")
            values = [parent_assignment[self.variables[j]] for j in ps]
        else:
            values = self._as_sequence(parent_assignment, where)
            if len(values) != len(ps):
                raise CPNetError(f"{where}: expected {len(ps)} parent value(s) for "
                                 f"{[self.variables[j] for j in ps]}, got {len(values)}")
        k = sum(self._value_index(j, v, where) * m for j, v, m in zip(ps, values, self._mult[i]))
        order = self._rows[i].get(k)
        if order is None:
            raise CPNetError(f"{where}: the CPT has no row for {format_condition(self._condition(i, k))}")
        return tuple(self._dom[i][x] for x in order)

    # ------------------------------------------------------------------ outcomes
    @staticmethod
    def _as_sequence(obj, where):
        if isinstance(obj, np.ndarray):
            if obj.ndim != 1:
                raise CPNetError(f"{where}: an outcome array must be 1-D, got shape {obj.shape}")
            return list(obj.tolist())
        if isinstance(obj, (str, bytes)) or not isinstance(obj, Sequence):
            raise CPNetError(f"{where}: expected a dict or a sequence of values, got {type(obj).__name__}")
        return list(obj)

    def _encode(self, outcome, where="outcome"):
        """Return the outcome as a tuple of value indices, validating it."""
        if isinstance(outcome, Mapping):
            for var in outcome:
                self._var_index(var, where)
            missing = [v for v in self.variables if v not in outcome]
            if missing:
                raise CPNetError(f"{where}: missing variable(s) {missing[:20]}"
                                 f"{' …' if len(missing) > 20 else ''}")
            values = [outcome[v] for v in self.variables]
        else:
            values = self._as_sequence(outcome, where)
            if len(values) != len(self.variables):
                raise CPNetError(f"{where}: expected {len(self.variables)} values in the order of "
                                 f"net.variables, got {len(values)}")
        return tuple(self._value_index(i, v, where) for i, v in enumerate(values))

    def _decode(self, idx):
        return {v: self._dom[i][idx[i]] for i, v in enumerate(self.variables)}

    def _row_index(self, i, idx):
        k = 0
        for j, m in zip(self._par[i], self._mult[i]):
            k += idx[j] * m
        return k

    def _require_acyclic(self, what):
        if not self._acyclic:
            cycle = nx.find_cycle(self._igraph)
            names = " -> ".join(self.variables[a] for a, _ in cycle) + f" -> {self.variables[cycle[0][0]]}"
            raise CyclicCPNetError(f"{what} needs an acyclic CP-net; the dependency graph has the "
                                   f"cycle {names}")

    # ------------------------------------------------------------------ optimisation
    def optimal_outcome(self, given=None, missing="raise"):
        """The best outcome, or the best completion of a partial assignment (forward sweep).

        Variables are visited in topological order; each takes its given value
        or the best value of its CPT row under the values already chosen for
        its parents.  For an acyclic net the result is the unique undominated
        outcome extending ``given`` (Boutilier et al. 2004, Sec. 3.1 and 5).

        Parameters
        ----------
        given : mapping, optional
            A partial assignment ``{var: value}`` to respect.
        missing : {"raise", "first"}, optional
            What to do when the sweep needs a CPT row an incomplete net lacks:
            raise :class:`CPNetError` (default) or take the first domain value.

        Returns
        -------
        dict
            ``{var: value}`` in variable order.
        """
        self._require_acyclic("optimal_outcome")
        if missing not in ("raise", "first"):
            raise CPNetError(f"missing must be 'raise' or 'first', got {missing!r}")
        fixed = {}
        if given is not None:
            if not isinstance(given, Mapping):
                raise CPNetError(f"given must be a partial assignment {{var: value}}, got {type(given).__name__}")
            for var, value in given.items():
                i = self._var_index(var, "given")
                fixed[i] = self._value_index(i, value, "given")
        idx = [0] * len(self.variables)
        for i in self._topo:
            if i in fixed:
                idx[i] = fixed[i]
                continue
            k = self._row_index(i, idx)
            order = self._rows[i].get(k)
            if order is None:
                if missing == "raise":
                    raise CPNetError(f"optimal_outcome: the CPT of {self.variables[i]!r} has no row for "
                                     f"{format_condition(self._condition(i, k))}; pass missing='first' "
                                     f"to take the first domain value")
                idx[i] = 0
            else:
                idx[i] = order[0]
        return self._decode(idx)

    def penalty(self, outcome):
        """The weighted penalty of an outcome (Li, Vo & Kowalczyk 2011); see :func:`cpnet_lab.cpnet.ordering.penalty`.

        Parameters
        ----------
        outcome : mapping or sequence

        Returns
        -------
        int
            0 for the optimum of a complete net; an improving flip lowers it by at least 1.
        """
        self._require_acyclic("penalty")
        return ordering.penalty(self, self._encode(outcome))

    def rank_outcomes(self, limit=ordering.MAX_RANKED_OUTCOMES):
        """All outcomes best first, in a linear extension of the induced order (see :func:`cpnet_lab.cpnet.ordering.rank_outcomes`)."""
        self._require_acyclic("rank_outcomes")
        return ordering.rank_outcomes(self, limit)

    def is_consistent(self, limit=ordering.MAX_EXHAUSTIVE_OUTCOMES):
        """True iff no outcome is strictly preferred to itself (see :func:`cpnet_lab.cpnet.ordering.is_consistent`)."""
        return ordering.is_consistent(self, limit)

    # ------------------------------------------------------------------ dominance
    def dominates(self, better, worse, max_visited=dominance.DEFAULT_MAX_VISITED,
                  max_seconds=dominance.DEFAULT_MAX_SECONDS):
        """True iff ``better`` strictly dominates ``worse``.

        That is, a sequence of at least one improving flip leads from ``worse``
        to ``better`` (an outcome never dominates itself).  The answer is
        exact; the search is bounded and raises rather than guess (method:
        :mod:`cpnet_lab.cpnet.dominance`).

        Parameters
        ----------
        better, worse : mapping or sequence
            Outcomes.
        max_visited : int or None, optional
            Most outcomes the search may expand (default
            :data:`~cpnet_lab.cpnet.dominance.DEFAULT_MAX_VISITED`); None for no bound.
        max_seconds : float or None, optional
            Most seconds the search may run (default
            :data:`~cpnet_lab.cpnet.dominance.DEFAULT_MAX_SECONDS`); None for no bound.

        Returns
        -------
        bool

        Raises
        ------
        DominanceUndecided
            When a budget runs out; the message names it and how to raise it.
        CyclicCPNetError
            For a cyclic net.

        Examples
        --------
        >>> wine = [{"if": {"S": s}, "prefer": order} for s, order in (("f", ["w", "r"]), ("v", ["r", "w"]))]
        >>> net = CPNet({"S": ["f", "v"], "W": ["w", "r"]}, {"W": ["S"]},
        ...             {"S": [{"if": {}, "prefer": ["f", "v"]}], "W": wine})
        >>> net.dominates({"S": "f", "W": "r"}, {"S": "v", "W": "w"})
        True
        >>> net.dominates(("v", "w"), ("f", "r"))
        False
        """
        path = self._search(worse, better, max_visited, max_seconds, None)
        return path is not None

    def flipping_sequence(self, worse, better, max_visited=dominance.DEFAULT_MAX_VISITED,
                          max_seconds=dominance.DEFAULT_MAX_SECONDS, stats=None):
        """A witness of dominance: improving flips from ``worse`` to ``better``.

        Parameters
        ----------
        worse, better : mapping or sequence
            Outcomes.
        max_visited, max_seconds : int or None, float or None, optional
            Budgets, as for :meth:`dominates`.
        stats : dict, optional
            Filled with search counters (``expanded``, ``parts``, ``relevant``,
            ``pruned_penalty``, ``pruned_forward``, ``pruned_order``).

        Returns
        -------
        list of dict or None
            Outcomes from ``worse`` to ``better`` inclusive, consecutive ones
            differing in one variable flipped to a value its CPT row prefers;
            None if ``better`` does not dominate ``worse`` (also when equal).
        """
        path = self._search(worse, better, max_visited, max_seconds, stats)
        return None if path is None else [self._decode(p) for p in path]

    def compare(self, a, b, max_visited=dominance.DEFAULT_MAX_VISITED,
                max_seconds=dominance.DEFAULT_MAX_SECONDS):
        """Compare two outcomes under the induced order.

        Parameters
        ----------
        a, b : mapping or sequence
            Outcomes, ``{var: value}`` or the values in variable order.
        max_visited, max_seconds : int or None, float or None, optional
            Budgets of each of the (at most two) dominance searches, as for
            :meth:`dominates`.

        Returns
        -------
        str
            ``"equal"``, ``"better"`` (a dominates b), ``"worse"`` (b dominates a),
            ``"incomparable"``, or ``"undecided"`` when a budget ran out before
            either direction was settled.

        Examples
        --------
        >>> net = CPNet({"A": [0, 1], "B": [0, 1]}, {},
        ...             {"A": [{"if": {}, "prefer": [1, 0]}], "B": [{"if": {}, "prefer": [1, 0]}]})
        >>> net.compare((1, 1), (0, 0)), net.compare((1, 0), (0, 1)), net.compare((0, 1), (0, 1))
        ('better', 'incomparable', 'equal')
        """
        ia, ib = self._encode(a, "a"), self._encode(b, "b")
        self._require_acyclic("compare")
        return dominance.compare(self, ia, ib, max_visited, max_seconds)

    def _search(self, worse, better, max_visited, max_seconds, stats):
        start, target = self._encode(worse, "worse"), self._encode(better, "better")
        self._require_acyclic("dominance testing")
        return dominance.search(self, start, target, max_visited, max_seconds, stats)

    # ------------------------------------------------------------------ presentation
    def cpt_table(self, order="topological"):
        """The CPTs in the layout of the paper's Table 2 (see :func:`cpnet_lab.cpnet.draw.cpt_table`).

        Returns
        -------
        pandas.DataFrame
            Columns ``Variable``, ``Condition``, ``Preference``, ``printed``.
        """
        from cpnet_lab.cpnet.draw import cpt_table
        return cpt_table(self, order=order)

    def draw(self, ax=None, show_cpt=True, max_rows=4):
        """Draw the dependency graph with the CPTs beside the nodes (see :func:`cpnet_lab.cpnet.draw.draw`).

        Returns
        -------
        matplotlib.axes.Axes
        """
        from cpnet_lab.cpnet.draw import draw
        return draw(self, ax=ax, show_cpt=show_cpt, max_rows=max_rows)

    def _canonical(self):
        cpt = {}
        for i, v in enumerate(self.variables):
            cpt[v] = {frozenset(self._condition(i, k).items()): tuple(self._dom[i][x] for x in order)
                      for k, order in self._rows[i].items()}
        parents = {v: frozenset(ps) for v, ps in self.parents.items()}
        return self.variables, self._dom, parents, cpt

    def __eq__(self, other):
        if not isinstance(other, CPNet):
            return NotImplemented
        return self._canonical() == other._canonical()

    __hash__ = None

    def __repr__(self):
        return display.summary_line(self)

    def _repr_pretty_(self, printer, cycle):
        printer.text(display.summary_text(self))

    def _repr_html_(self):
        return display.summary_html(self)


ERRATA = (
    Erratum(
        key="cpnet-table2-incomplete-cpt",
        where="Sec. 4, Table 2",
        kind="interpretation",
        paper="Table 2 lists one CPT row for P6 (P7 = 1 ∧ P8 = 1 ∧ P9 = 1) and one row for each of "
              "P1..P5 (P6 = 1); the other parent assignments have no row.",
        ours="CPNet(..., incomplete=True) represents such partial CPTs; missing_rows() lists the "
             "absent rows. A missing row states no preference, so it allows no improving flip of "
             "that variable in that context (dominance stays exact under this reading); "
             "optimal_outcome raises if the forward sweep needs a missing row "
             "(missing='first' takes the first domain value instead).",
        why="A CP-net in the sense of ref. [17] needs a total order for every parent assignment; "
            "the paper's learner only outputs rows supported by data. Reading absent rows as "
            "'no preference' is the partial-CP-net reading and never invents a preference.",
    ),
)
