"""Conditional preference networks (CP-nets): representation and exact reasoning.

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

File formats live in :mod:`cpnet_lab.cpnet.io`, drawing in
:mod:`cpnet_lab.cpnet.draw`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import networkx as nx
import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import CPNetError, CyclicCPNetError
from cpnet_lab.rng import make_rng

__all__ = ["CPNet", "random_cpnet", "ERRATA", "MAX_RANKED_OUTCOMES", "MAX_EXHAUSTIVE_OUTCOMES"]

#: Largest number of outcomes :meth:`CPNet.rank_outcomes` will list.
MAX_RANKED_OUTCOMES = 1 << 16
#: Largest number of outcomes the exhaustive consistency check of a cyclic net visits.
MAX_EXHAUSTIVE_OUTCOMES = 1 << 16
#: Largest product of reduced parent domains forward pruning enumerates per variable;
#: above it the variable keeps its whole domain (still sound, only less pruning).
_FORWARD_PRUNING_ROWS = 4096
#: After this many expanded outcomes a dominance search redoes forward pruning at every
#: outcome (costlier per node, far fewer nodes on hard queries).
_DYNAMIC_PRUNING_AFTER = 32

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
    Erratum(
        key="cpnet-dominance-strict",
        where="Sec. 3 (CP-net semantics, ref. [17])",
        kind="interpretation",
        paper="The paper uses only the forward sweep to one optimum and does not define comparison "
              "of two trajectories.",
        ours="dominates(a, b) is strict dominance of ref. [17]: a non-empty improving flipping "
             "sequence from b to a; an outcome never dominates itself; compare() reports "
             "'equal', 'better', 'worse' or 'incomparable'.",
        why="This is the standard induced preference order of a CP-net (JAIR 21, 2004, Sec. 2–4).",
    ),
    Erratum(
        key="cpnet-xml-value-types",
        where="CRISNER/GenCPnet XML format (not in the paper)",
        kind="reconstruction",
        paper="—",
        ours="XML has no types: on reading, a variable's domain becomes ints when every DOMAIN-VALUE "
             "is a canonical decimal integer, strings otherwise. write_xml refuses domains that "
             "would not read back identically (integer-looking strings, mixed ints and strings, "
             "names or values containing ':' or '='), and variables with parents but no CPT row "
             "(XML derives parents from CONDITION elements).",
        why="Keeps XML round trips lossless or fails loudly; GenCPnet writes integer values 1..d.",
    ),
)


def _check_name(var, what="variable name"):
    if not isinstance(var, str) or not var:
        raise CPNetError(f"{what} must be a non-empty string, got {var!r}")
    return var


def _check_value(var, value):
    """Return a domain value as stored: int (not bool) or str."""
    if isinstance(value, (bool, np.bool_)):
        raise CPNetError(f"domain of {var!r}: value {value!r} is a bool; use 0/1 or strings")
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, str):
        return value
    raise CPNetError(f"domain of {var!r}: value {value!r} must be an int or a string, "
                     f"not {type(value).__name__}")


def _format_condition(condition: Mapping) -> str:
    if not condition:
        return "{}"
    return "{" + ", ".join(f"{p}={v!r}" for p, v in condition.items()) + "}"


class CPNet:
    """A CP-net over finite-domain variables.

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
        Allow CPT rows to be missing (reported by :meth:`missing_rows`).  A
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
        that does not assign exactly the parents, or (unless ``incomplete``) a
        missing row.

    Notes
    -----
    Arbitrary attributes may be attached to a net (the learner sets
    ``net.diagnostics``).  ``==`` compares variables, domains, parent sets and
    CPTs (not ``name`` nor ``incomplete``).
    """

    def __init__(self, domains, parents, cpt, incomplete=False, name=None):
        self.incomplete = bool(incomplete)
        if name is not None and not isinstance(name, str):
            raise CPNetError(f"name must be a string or None, got {name!r}")
        self.name = name
        self._build_domains(domains)
        self._build_parents(parents)
        self._build_cpt(cpt)
        self._finish()

    # ------------------------------------------------------------------ construction
    def _build_domains(self, domains):
        if not isinstance(domains, Mapping):
            raise CPNetError(f"domains must be a mapping {{var: [values]}}, got {type(domains).__name__}")
        if not domains:
            raise CPNetError("domains is empty: a CP-net needs at least one variable")
        variables, doms, val_index = [], [], []
        for var, values in domains.items():
            _check_name(var)
            if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
                raise CPNetError(f"domain of {var!r} must be a list of values, got {values!r}")
            values = tuple(_check_value(var, v) for v in values)
            if not values:
                raise CPNetError(f"domain of {var!r} is empty")
            index = {}
            for k, v in enumerate(values):
                if v in index:
                    raise CPNetError(f"domain of {var!r} lists value {v!r} twice")
                index[v] = k
            variables.append(var)
            doms.append(values)
            val_index.append(index)
        self.variables = tuple(variables)
        self._index = {v: i for i, v in enumerate(variables)}
        self._dom = tuple(doms)
        self._val_index = tuple(val_index)
        self._size = tuple(len(d) for d in doms)

    def _var_index(self, var, where):
        try:
            return self._index[var]
        except (KeyError, TypeError):
            raise CPNetError(f"{where}: unknown variable {var!r}; variables are {list(self.variables)}") from None

    def _value_index(self, i, value, where):
        try:
            return self._val_index[i][value]
        except (KeyError, TypeError):
            var = self.variables[i]
            raise CPNetError(f"{where}: unknown value {value!r} for {var!r}; "
                             f"domain is {list(self._dom[i])}") from None

    def _build_parents(self, parents):
        if not isinstance(parents, Mapping):
            raise CPNetError(f"parents must be a mapping {{var: [parents]}}, got {type(parents).__name__}")
        par = [()] * len(self.variables)
        for var, plist in parents.items():
            i = self._var_index(var, "parents")
            if isinstance(plist, (str, bytes)) or not isinstance(plist, (Sequence, np.ndarray)):
                raise CPNetError(f"parents of {var!r} must be a list of variables, got {plist!r}")
            idx = []
            for p in plist:
                j = self._var_index(p, f"parents of {var!r}")
                if j == i:
                    raise CPNetError(f"parents of {var!r}: a variable cannot be its own parent")
                if j in idx:
                    raise CPNetError(f"parents of {var!r} list {p!r} twice")
                idx.append(j)
            par[i] = tuple(idx)
        self._par = tuple(par)
        # mixed-radix multipliers: row index = sum(value_index(parent_k) * mult_k), first parent slowest
        mults, nrows = [], []
        for i, ps in enumerate(self._par):
            m, acc = [], 1
            for j in reversed(ps):
                m.append(acc)
                acc *= self._size[j]
            mults.append(tuple(reversed(m)))
            nrows.append(acc)
        self._mult = tuple(mults)
        self._nrows = tuple(nrows)

    def _build_cpt(self, cpt):
        if not isinstance(cpt, Mapping):
            raise CPNetError(f"cpt must be a mapping {{var: [rows]}}, got {type(cpt).__name__}")
        for var in cpt:
            self._var_index(var, "cpt")
        rows_all = []
        for i, var in enumerate(self.variables):
            rows = [None] * self._nrows[i]
            given = cpt.get(var, ())
            if isinstance(given, (str, bytes, Mapping)) or not isinstance(given, Sequence):
                raise CPNetError(f"cpt of {var!r} must be a list of rows, got {given!r}")
            parent_names = [self.variables[j] for j in self._par[i]]
            for r, row in enumerate(given):
                where = f"cpt of {var!r}, row {r}"
                if not isinstance(row, Mapping) or set(row) != {"if", "prefer"}:
                    raise CPNetError(f"{where}: a row must be a mapping with exactly the keys "
                                     f"'if' and 'prefer', got {row!r}")
                cond, prefer = row["if"], row["prefer"]
                if not isinstance(cond, Mapping):
                    raise CPNetError(f"{where}: 'if' must be a mapping {{parent: value}}, got {cond!r}")
                for p in cond:
                    j = self._var_index(p, where)
                    if j not in self._par[i]:
                        raise CPNetError(f"{where}: condition on {p!r}, which is not a parent of {var!r} "
                                         f"(parents: {parent_names})")
                missing = [p for p in parent_names if p not in cond]
                if missing:
                    raise CPNetError(f"{where}: condition {_format_condition(cond)} does not assign "
                                     f"parent(s) {missing}")
                k = sum(self._value_index(j, cond[self.variables[j]], where) * m
                        for j, m in zip(self._par[i], self._mult[i]))
                if isinstance(prefer, (str, bytes)) or not isinstance(prefer, (Sequence, np.ndarray)):
                    raise CPNetError(f"{where}: 'prefer' must be a list of values, got {prefer!r}")
                order = tuple(self._value_index(i, v, where) for v in prefer)
                if sorted(order) != list(range(self._size[i])):
                    raise CPNetError(f"{where}: 'prefer' {list(prefer)} is not a permutation of the "
                                     f"domain {list(self._dom[i])}")
                if rows[k] is not None:
                    kind = "duplicate" if rows[k] == order else "contradictory"
                    raise CPNetError(f"{where}: {kind} row for condition {_format_condition(cond)}")
                rows[k] = order
            if not self.incomplete and None in rows:
                k = rows.index(None)
                raise CPNetError(f"cpt of {var!r}: no row for condition "
                                 f"{_format_condition(self._condition(i, k))} "
                                 f"({rows.count(None)} of {len(rows)} rows missing); "
                                 f"build with incomplete=True to allow missing rows")
            rows_all.append(tuple(rows))
        self._rows = tuple(rows_all)

    def _finish(self):
        # positions: _pos[i][k][v] = rank of value v in row k (0 = best), None for a missing row
        self._pos = tuple(
            tuple(None if order is None else tuple(order.index(v) for v in range(self._size[i]))
                  for order in self._rows[i])
            for i in range(len(self.variables)))
        n = len(self.variables)
        self._children = tuple(tuple(c for c in range(n) if i in self._par[c]) for i in range(n))
        g = nx.DiGraph()
        g.add_nodes_from(range(n))
        g.add_edges_from((j, i) for i in range(n) for j in self._par[i])
        self._igraph = g
        self._acyclic = nx.is_directed_acyclic_graph(g)
        if self._acyclic:
            self._topo = tuple(nx.lexicographical_topological_sort(g))
            anc = [0] * n
            for i in self._topo:
                mask = 1 << i
                for j in self._par[i]:
                    mask |= anc[j]
                anc[i] = mask
            self._anc_mask = tuple(anc)          # i and all its ancestors
            weight = [0] * n
            for i in reversed(self._topo):
                weight[i] = 1 + sum(weight[c] * (self._size[c] - 1) for c in self._children[i])
            self._weight = tuple(weight)
        else:
            self._topo = None

    def _condition(self, i, k):
        """Parent assignment (dict of values) of row ``k`` of variable ``i``."""
        cond = {}
        for j, m in zip(self._par[i], self._mult[i]):
            cond[self.variables[j]] = self._dom[j][(k // m) % self._size[j]]
        return cond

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
        flag = d.get("incomplete", False)
        if not isinstance(flag, bool):
            raise CPNetError(f"'incomplete' must be true or false, got {flag!r}")
        if incomplete is not None:
            flag = bool(incomplete)
        return cls(d["domains"], d["parents"], d["cpt"], incomplete=flag, name=d.get("name"))

    def to_dict(self):
        """Return the dictionary form (fresh lists; plain ints and strings).

        ``"name"`` is included when set and ``"incomplete": True`` when the net
        was built incomplete, so :meth:`from_dict` rebuilds an equal net.

        Returns
        -------
        dict
            ``domains``, ``parents``, ``cpt`` (and ``name``, ``incomplete``).
        """
        out = {}
        if self.name is not None:
            out["name"] = self.name
        if self.incomplete:
            out["incomplete"] = True
        out["domains"] = {v: list(self._dom[i]) for i, v in enumerate(self.variables)}
        out["parents"] = {v: [self.variables[j] for j in self._par[i]] for i, v in enumerate(self.variables)}
        cpt = {}
        for i, v in enumerate(self.variables):
            cpt[v] = [{"if": self._condition(i, k), "prefer": [self._dom[i][x] for x in order]}
                      for k, order in enumerate(self._rows[i]) if order is not None]
        out["cpt"] = cpt
        return out

    # ------------------------------------------------------------------ files
    @classmethod
    def read_json(cls, path, incomplete=None):
        """Read a net from a JSON file in the dictionary form.

        Parameters
        ----------
        path : str or pathlib.Path
            A UTF-8 JSON file holding the :meth:`to_dict` form.
        incomplete : bool, optional
            Allow missing CPT rows; None takes the file's ``"incomplete"`` flag.

        Returns
        -------
        CPNet

        Raises
        ------
        DataFileError
            Missing, unreadable, malformed file or invalid net; the message
            starts with the path.
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.net_from_file(cls, cpnet_io.read_json_dict(path), path, incomplete)

    def write_json(self, path, overwrite=False):
        """Write the dictionary form to ``path`` as UTF-8 JSON (ints stay ints).

        Parameters
        ----------
        path : str or pathlib.Path
        overwrite : bool, optional
            Replace an existing file; by default an existing file is an error.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.write_json_dict(self.to_dict(), path, overwrite=overwrite)

    @classmethod
    def read_xml(cls, path, incomplete=False):
        """Read a net from a CRISNER/GenCPnet XML ``PREFERENCE-SPECIFICATION``.

        Parsed with :mod:`defusedxml` (no DTDs, no entity expansion).  Parents
        are the variables named in a statement's ``CONDITION`` elements;
        ``PREFERENCE`` elements ``a:b`` (or chains ``a:b:c``) must together form a
        total order of the domain.  See :mod:`cpnet_lab.cpnet.io`.

        Parameters
        ----------
        path : str or pathlib.Path
            The XML file.
        incomplete : bool, optional
            Allow missing CPT rows (default False).

        Returns
        -------
        CPNet

        Raises
        ------
        DataFileError
            For a missing, malformed, truncated or entity-bearing file, or an
            invalid net; the message starts with the path.
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.net_from_file(cls, cpnet_io.read_xml_dict(path), path, incomplete)

    def write_xml(self, path, overwrite=False):
        """Write the net as CRISNER XML (one ``PREFERENCE`` ``a:b`` per adjacent pair).

        Parameters
        ----------
        path : str or pathlib.Path
        overwrite : bool, optional
            Replace an existing file; by default an existing file is an error.

        Returns
        -------
        pathlib.Path
            The file written.

        Raises
        ------
        CPNetError
            If the net cannot be written losslessly (see :mod:`cpnet_lab.cpnet.io`).
        """
        from cpnet_lab.cpnet import io as cpnet_io
        return cpnet_io.write_xml_dict(self.to_dict(), path, overwrite=overwrite)

    # ------------------------------------------------------------------ structure
    @property
    def domains(self):
        """dict of str to tuple: the domain of each variable, in variable order."""
        return {v: self._dom[i] for i, v in enumerate(self.variables)}

    @property
    def parents(self):
        """dict of str to tuple of str: the parents of each variable."""
        return {v: tuple(self.variables[j] for j in self._par[i]) for i, v in enumerate(self.variables)}

    @property
    def graph(self):
        """networkx.DiGraph: the dependency graph, edges parent -> child (a fresh copy)."""
        g = nx.DiGraph()
        g.add_nodes_from(self.variables)
        g.add_edges_from((self.variables[j], self.variables[i])
                         for i in range(len(self.variables)) for j in self._par[i])
        return g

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
        return tuple(self.variables[i] for i in self._topo)

    def is_acyclic(self):
        """True iff the dependency graph has no directed cycle.

        Returns
        -------
        bool
        """
        return self._acyclic

    def missing_rows(self):
        """CPT rows absent from an incomplete net.

        Returns
        -------
        list of (str, dict)
            ``(variable, {parent: value})`` in variable order, rows of one
            variable in mixed-radix order of the parent values (first parent
            slowest).  Empty for a complete net.
        """
        return [(v, self._condition(i, k)) for i, v in enumerate(self.variables)
                for k, order in enumerate(self._rows[i]) if order is None]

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
        order = self._rows[i][k]
        if order is None:
            raise CPNetError(f"{where}: the CPT has no row for {_format_condition(self._condition(i, k))}")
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
                raise CPNetError(f"{where}: missing variable(s) {missing}")
            values = [outcome[v] for v in self.variables]
        else:
            values = self._as_sequence(outcome, where)
            if len(values) != len(self.variables):
                raise CPNetError(f"{where}: expected {len(self.variables)} values in the order "
                                 f"{list(self.variables)}, got {len(values)}")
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
            order = self._rows[i][k]
            if order is None:
                if missing == "raise":
                    raise CPNetError(f"optimal_outcome: the CPT of {self.variables[i]!r} has no row for "
                                     f"{_format_condition(self._condition(i, k))}; pass missing='first' "
                                     f"to take the first domain value")
                idx[i] = 0
            else:
                idx[i] = order[0]
        return self._decode(idx)

    def penalty(self, outcome):
        """The weighted penalty of an outcome (Li, Vo & Kowalczyk 2011).

        ``penalty(o) = sum_X w(X) * pos_X(o)`` where ``pos_X(o)`` is the place of
        ``o[X]`` in the CPT row selected by ``o``'s parent values (0 = best; 0
        for a missing row) and ``w(X) = 1 + sum over children C of w(C)*(|D(C)|-1)``.
        Every improving flip lowers the penalty by at least 1, so if ``a``
        dominates ``b`` then ``penalty(b) - penalty(a)`` is at least the number
        of flips, hence at least the Hamming distance of ``a`` and ``b``.

        Parameters
        ----------
        outcome : mapping or sequence
            ``{var: value}`` or the values in variable order.

        Returns
        -------
        int
            0 for the optimum of a complete net.
        """
        self._require_acyclic("penalty")
        return self._penalty(self._encode(outcome))

    def _penalty(self, idx):
        total = 0
        for i in range(len(idx)):
            pos = self._pos[i][self._row_index(i, idx)]
            if pos is not None:
                total += self._weight[i] * pos[idx[i]]
        return total

    def rank_outcomes(self, limit=MAX_RANKED_OUTCOMES):
        """All outcomes best first, in a linear extension of the induced order.

        Outcomes are sorted by :meth:`penalty` (ties by domain position, first
        variable slowest).  Since an improving flip strictly lowers the
        penalty, whenever ``a`` dominates ``b``, ``a`` comes first.

        Parameters
        ----------
        limit : int, optional
            Refuse nets with more outcomes than this (default 65536).

        Returns
        -------
        list of dict

        Raises
        ------
        CPNetError
            If the net has more than ``limit`` outcomes.
        CyclicCPNetError
            For a cyclic net.
        """
        self._require_acyclic("rank_outcomes")
        total = self.n_outcomes
        if total > limit:
            raise CPNetError(f"rank_outcomes: the net has {total} outcomes, more than limit={limit}")
        ranked = sorted(itertools.product(*(range(s) for s in self._size)),
                        key=lambda idx: (self._penalty(idx), idx))
        return [self._decode(idx) for idx in ranked]

    # ------------------------------------------------------------------ dominance
    def dominates(self, better, worse, max_visited=None):
        """True iff ``better`` strictly dominates ``worse``.

        That is, an improving flipping sequence of at least one flip leads
        from ``worse`` to ``better`` (an outcome never dominates itself).

        Method: exact depth-first search from ``worse`` over improving flips,
        never expanding an outcome twice, with three sound prunings from the
        dominance-testing literature:

        1. *Penalty (rank) pruning* (Li, Vo & Kowalczyk 2011; Laing,
           Thwaites & Gosling 2019): each improving flip lowers
           :meth:`penalty` by at least 1 and each variable that still differs
           from the target must flip at least once, so an outcome ``c`` with
           ``penalty(c) - penalty(better) < hamming(c, better)`` cannot reach
           ``better`` and is pruned (also applied to ``worse`` itself, which
           answers most non-dominance queries at once).
        2. *Forward pruning* (Boutilier et al. 2004, Sec. 5): in topological
           order, each variable keeps only the values lying on an improving
           path from its value in ``worse`` to its value in ``better`` under
           some parent context built from the parents' kept values; values
           outside never appear in a witness, and an empty path answers False.
           Done once for ``worse``; once the search has expanded 32 outcomes it
           is redone from every outcome expanded (pruning it when the target
           is out of reach), which costs more per node but cuts hard queries
           by orders of magnitude.
        3. *Suffix fixing* (Boutilier et al. 2004, Sec. 5), applied at every
           node: a variable is never flipped if it and all its descendants
           already agree with ``better`` — deleting such flips from any witness
           leaves a witness, since no other variable's CPT depends on them.

        Flips that set a variable to its target value are tried first, leaves
        before their ancestors.  The answer is exact; only the run time is
        heuristic (dominance testing is PSPACE-complete in general).

        Parameters
        ----------
        better, worse : mapping or sequence
            Outcomes.
        max_visited : int, optional
            Stop with :class:`CPNetError` after expanding this many outcomes
            instead of answering (never a wrong answer).

        Returns
        -------
        bool

        Raises
        ------
        CyclicCPNetError
            For a cyclic net.
        """
        return self._search(worse, better, max_visited, None) is not None

    def flipping_sequence(self, worse, better, max_visited=None, stats=None):
        """A witness of dominance: improving flips from ``worse`` to ``better``.

        Parameters
        ----------
        worse, better : mapping or sequence
            Outcomes.
        max_visited : int, optional
            As for :meth:`dominates`.
        stats : dict, optional
            Filled with search counters (``expanded``, ``pruned_penalty``,
            ``pruned_forward``, ``forward_pruned_values``).

        Returns
        -------
        list of dict or None
            Outcomes from ``worse`` to ``better`` inclusive, consecutive ones
            differing in one variable flipped to a value its CPT row prefers;
            None if ``better`` does not dominate ``worse`` (also when equal).
        """
        path = self._search(worse, better, max_visited, stats)
        return None if path is None else [self._decode(p) for p in path]

    def compare(self, a, b, max_visited=None):
        """Compare two outcomes under the induced order.

        Parameters
        ----------
        a, b : mapping or sequence
            Outcomes, ``{var: value}`` or the values in variable order.
        max_visited : int, optional
            Bound on the outcomes each dominance search may visit (see
            :meth:`dominates`); None for no bound.

        Returns
        -------
        str
            ``"equal"``, ``"better"`` (a dominates b), ``"worse"`` (b dominates a)
            or ``"incomparable"``.
        """
        ia, ib = self._encode(a, "a"), self._encode(b, "b")
        self._require_acyclic("compare")
        if ia == ib:
            return "equal"
        if self._search(ib, ia, max_visited, None, encoded=True) is not None:
            return "better"
        if self._search(ia, ib, max_visited, None, encoded=True) is not None:
            return "worse"
        return "incomparable"

    def _forward_pruning(self, start, target):
        """Allowed value sets per variable (list of sets), or None if dominance is impossible."""
        allowed = [None] * len(self.variables)
        for i in self._topo:
            ps = self._par[i]
            d = self._size[i]
            combos = math.prod(len(allowed[j]) for j in ps)
            if combos > _FORWARD_PRUNING_ROWS:
                allowed[i] = set(range(d))
                continue
            succ = [set() for _ in range(d)]     # worse value -> better values
            for combo in itertools.product(*(sorted(allowed[j]) for j in ps)):
                k = sum(v * m for v, m in zip(combo, self._mult[i]))
                order = self._rows[i][k]
                if order is None:
                    continue
                for p in range(1, d):
                    succ[order[p]].update(order[:p])
            reach = {start[i]}
            frontier = [start[i]]
            while frontier:
                for w in succ[frontier.pop()]:
                    if w not in reach:
                        reach.add(w)
                        frontier.append(w)
            if target[i] not in reach:
                return None
            pred = [set() for _ in range(d)]
            for v in range(d):
                for w in succ[v]:
                    pred[w].add(v)
            coreach = {target[i]}
            frontier = [target[i]]
            while frontier:
                for w in pred[frontier.pop()]:
                    if w not in coreach:
                        coreach.add(w)
                        frontier.append(w)
            allowed[i] = reach & coreach
        return allowed

    def _search(self, worse, better, max_visited, stats, encoded=False):
        if encoded:
            start, target = worse, better
        else:
            start, target = self._encode(worse, "worse"), self._encode(better, "better")
            self._require_acyclic("dominance testing")
        counters = {"expanded": 0, "pruned_penalty": 0, "pruned_forward": 0, "forward_pruned_values": 0}
        if stats is not None:
            stats.clear()
            stats.update(counters)
        if start == target:
            return None
        pen_target = self._penalty(target)
        pen_start = self._penalty(start)
        n = len(start)
        if pen_start - pen_target < sum(1 for a, b in zip(start, target) if a != b):
            counters["pruned_penalty"] += 1
            if stats is not None:
                stats.update(counters)
            return None
        allowed = self._forward_pruning(start, target)
        if allowed is None:
            if stats is not None:
                stats.update(counters)
            return None
        counters["forward_pruned_values"] = sum(self._size) - sum(len(a) for a in allowed)
        # priority: later in topological order = closer to the leaves = tried first
        topo_pos = [0] * n
        for p, i in enumerate(self._topo):
            topo_pos[i] = p
        by_priority = sorted(range(n), key=lambda i: -topo_pos[i])
        rows, pos, weight, children = self._rows, self._pos, self._weight, self._children
        anc_mask = self._anc_mask
        row_index = self._row_index

        parent = {start: None}
        stack = [(start, None, pen_start)]
        seen = set()
        found = None
        while stack:
            state, prev, pen = stack.pop()
            if state in seen:
                continue
            seen.add(state)
            parent[state] = prev
            if state == target:
                found = state
                break
            counters["expanded"] += 1
            if max_visited is not None and counters["expanded"] > max_visited:
                raise CPNetError(f"dominance search expanded more than max_visited={max_visited} outcomes")
            free = 0
            hamming = 0
            for i in range(n):
                if state[i] != target[i]:
                    hamming += 1
                    free |= anc_mask[i]
            if pen - pen_target < hamming:
                counters["pruned_penalty"] += 1
                continue
            if counters["expanded"] > _DYNAMIC_PRUNING_AFTER:
                allowed = self._forward_pruning(state, target)
                if allowed is None:
                    counters["pruned_forward"] += 1
                    continue
            on_target, other = [], []
            for i in by_priority:
                if not (free >> i) & 1:
                    continue
                k = row_index(i, state)
                order = rows[i][k]
                if order is None:
                    continue
                here = pos[i][k][state[i]]
                if here == 0:
                    continue
                for v in order[:here]:
                    if v not in allowed[i]:
                        continue
                    child = state[:i] + (v,) + state[i + 1:]
                    if child in seen:
                        continue
                    # incremental penalty: own term and the children's terms change
                    new_pen = pen - weight[i] * (here - pos[i][k][v])
                    for c in children[i]:
                        kc_old = row_index(c, state)
                        kc_new = row_index(c, child)
                        po, pn = pos[c][kc_old], pos[c][kc_new]
                        new_pen += weight[c] * ((pn[child[c]] if pn is not None else 0)
                                                - (po[state[c]] if po is not None else 0))
                    (on_target if v == target[i] else other).append((child, state, new_pen))
            # stack: last pushed is expanded first
            stack.extend(reversed(other))
            stack.extend(reversed(on_target))
        if stats is not None:
            stats.update(counters)
        if found is None:
            return None
        path = []
        node = found
        while node is not None:
            path.append(node)
            node = parent[node]
        return path[::-1]

    # ------------------------------------------------------------------ consistency
    def is_consistent(self, limit=MAX_EXHAUSTIVE_OUTCOMES):
        """True iff no outcome is strictly preferred to itself.

        Acyclic nets are always consistent (Boutilier et al. 2004, Thm. 1).
        For a cyclic net the graph of improving flips over all outcomes is
        searched for a cycle, which needs at most ``limit`` outcomes.

        Parameters
        ----------
        limit : int, optional
            Largest number of outcomes the exhaustive check of a cyclic net
            may enumerate.

        Returns
        -------
        bool

        Raises
        ------
        CPNetError
            For a cyclic net with more than ``limit`` outcomes.
        """
        if self._acyclic:
            return True
        total = self.n_outcomes
        if total > limit:
            raise CPNetError(f"is_consistent: the cyclic net has {total} outcomes, more than "
                             f"limit={limit}, too many for the exhaustive check")
        return nx.is_directed_acyclic_graph(self._flip_graph())

    def _flip_graph(self):
        """DiGraph of improving flips over all outcomes (index tuples), edges worse -> better."""
        g = nx.DiGraph()
        for idx in itertools.product(*(range(s) for s in self._size)):
            g.add_node(idx)
            for i in range(len(idx)):
                k = self._row_index(i, idx)
                order = self._rows[i][k]
                if order is None:
                    continue
                here = self._pos[i][k][idx[i]]
                for v in order[:here]:
                    g.add_edge(idx, idx[:i] + (v,) + idx[i + 1:])
        return g

    # ------------------------------------------------------------------ presentation
    def cpt_table(self, order="topological"):
        """The CPTs in the layout of the paper's Table 2.

        Parameters
        ----------
        order : {"topological", "variables"}, optional
            Row order: topological with ties by variable order (Table 2 lists
            P7, P8, P9, P6, P1..P5) or plain variable order.

        Returns
        -------
        pandas.DataFrame
            Columns ``Variable``, ``Condition`` ("/" without parents, else
            ``"P7 = 1 ∧ P8 = 1"``) and ``Preference`` (``"P7 = 1 ≻ P7 = 0"``),
            one line per CPT row present.
        """
        from cpnet_lab.cpnet.draw import cpt_table
        return cpt_table(self, order=order)

    def draw(self, ax=None, show_cpt=True, max_rows=4):
        """Draw the dependency graph with the CPTs beside the nodes (Fig. 6 style).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Target axes; a new figure is made when None.
        show_cpt : bool, optional
            Print each variable's CPT next to its node.
        max_rows : int, optional
            At most this many CPT rows per node, then "…".

        Returns
        -------
        matplotlib.axes.Axes
        """
        from cpnet_lab.cpnet.draw import draw
        return draw(self, ax=ax, show_cpt=show_cpt, max_rows=max_rows)

    # ------------------------------------------------------------------ dunder
    def _canonical(self):
        cpt = {}
        for i, v in enumerate(self.variables):
            cpt[v] = {frozenset(self._condition(i, k).items()): tuple(self._dom[i][x] for x in order)
                      for k, order in enumerate(self._rows[i]) if order is not None}
        parents = {v: frozenset(ps) for v, ps in self.parents.items()}
        return self.variables, self._dom, parents, cpt

    def __eq__(self, other):
        if not isinstance(other, CPNet):
            return NotImplemented
        return self._canonical() == other._canonical()

    __hash__ = None

    def __repr__(self):
        edges = sum(len(p) for p in self._par)
        label = f" {self.name!r}" if self.name else ""
        extra = f", {len(self.missing_rows())} missing rows" if self.incomplete else ""
        return (f"<CPNet{label}: {len(self.variables)} variables, {edges} edges, "
                f"{'acyclic' if self._acyclic else 'cyclic'}{extra}>")


def random_cpnet(n_variables, max_parents=3, domain_size=2, seed=None, prefix="X"):
    """A random complete acyclic CP-net (for tests and benchmarks).

    Variable ``k`` (named ``f"{prefix}{k+1}"``) draws a parent count uniformly
    from ``0..min(k, max_parents)`` and that many parents among the earlier
    variables; every CPT row is a uniformly random order of the domain.

    Parameters
    ----------
    n_variables : int
        At least 1.
    max_parents : int, optional
        Largest in-degree (default 3).
    domain_size : int, optional
        Values per variable, ``0..domain_size-1`` (default 2, binary).
    seed : int or numpy.random.Generator, optional
        Passed to :func:`cpnet_lab.rng.make_rng`.

    Returns
    -------
    CPNet
    """
    if int(n_variables) < 1 or int(max_parents) < 0 or int(domain_size) < 1:
        raise CPNetError(f"random_cpnet needs n_variables >= 1, max_parents >= 0, domain_size >= 1; got "
                         f"{n_variables}, {max_parents}, {domain_size}")
    rng = make_rng(seed)
    names = [f"{prefix}{k + 1}" for k in range(int(n_variables))]
    values = list(range(int(domain_size)))
    domains = {v: list(values) for v in names}
    parents, cpt = {}, {}
    for k, var in enumerate(names):
        count = int(rng.integers(0, min(k, int(max_parents)) + 1))
        chosen = sorted(rng.choice(k, size=count, replace=False).tolist()) if count else []
        parents[var] = [names[j] for j in chosen]
        rows = []
        for combo in itertools.product(values, repeat=count):
            rows.append({"if": dict(zip(parents[var], combo)),
                         "prefer": [int(x) for x in rng.permutation(values)]})
        cpt[var] = rows
    return CPNet(domains, parents, cpt)
