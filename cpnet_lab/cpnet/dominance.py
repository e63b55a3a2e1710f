"""Dominance testing: is there a sequence of improving flips from one outcome to another?

Use through :meth:`CPNet.dominates`, :meth:`CPNet.flipping_sequence` and
:meth:`CPNet.compare`.  Dominance testing is PSPACE-complete in general
(Goldsmith et al. 2008), so the search is exact but bounded: it expands at
most ``max_visited`` outcomes and runs at most ``max_seconds``, and raises
:class:`~cpnet_lab.errors.DominanceUndecided` (naming the budget and how to
raise it) rather than guess.

Method, for the query "does ``better`` dominate ``worse``?":

1. **Decomposition.**  Only variables that differ, and their ancestors, can
   matter: a variable that agrees in both outcomes and is no ancestor of one
   that differs never needs to flip (deleting its flips from a witness leaves
   a witness, as no relevant CPT depends on it).  The relevant variables
   split into the connected parts of the dependency graph they induce; parts
   share no CPT, so a witness exists iff each part has one on its own
   variables (each part holds a differing variable), and the witnesses are
   concatenated.  A net of a small core plus many independent variables is
   thus answered part by part, never over the product of their states.
2. **Refutation before search**, per part: the *penalty* bound (Li, Vo &
   Kowalczyk 2011; the same potential-function argument as the *rank*
   bound of Laing, Thwaites & Gosling 2019): with penalty weights computed
   on the part alone, an improving flip lowers the penalty by at least 1 and
   each differing variable must flip, so ``penalty(worse) - penalty(better)``
   below the Hamming distance refutes dominance; and *forward pruning*
   (Boutilier et al. 2004, Sec. 5): in topological order, each variable keeps
   only the values on an improving path from its value in ``worse`` to its
   value in ``better`` under some context of its parents' kept values.
3. **Search**, per part: depth-first over improving flips, never expanding
   an outcome twice, applying at every node the penalty bound, *suffix
   fixing* (only variables that differ or have a differing descendant are
   flipped) and, after the first :data:`DYNAMIC_PRUNING_AFTER` expansions,
   forward pruning from the node.  Flips to the target value and flips of
   variables late in topological order are tried first.
"""

from __future__ import annotations

import itertools
import math
import numbers
import time

import numpy as np

from cpnet_lab.cpnet.ordering import penalty_weights
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import CPNetError, DominanceUndecided

__all__ = ["DEFAULT_MAX_VISITED", "DEFAULT_MAX_SECONDS", "DYNAMIC_PRUNING_AFTER", "search", "compare",
           "relevant_parts", "ERRATA"]

#: Default bound on the outcomes one dominance search expands.
DEFAULT_MAX_VISITED = 200_000
#: Default bound on the seconds one dominance search runs.
DEFAULT_MAX_SECONDS = 10.0
#: After this many expanded outcomes the search redoes forward pruning at every outcome
#: (costlier per node, far fewer nodes on hard queries).
DYNAMIC_PRUNING_AFTER = 32
#: Largest product of kept parent values forward pruning enumerates per variable; above it
#: the variable keeps its whole domain (still sound, only less pruning).
FORWARD_PRUNING_ROWS = 4096


class _Budget:
    """Counts expanded outcomes and watches the clock; raises DominanceUndecided when either runs out."""

    __slots__ = ("max_visited", "max_seconds", "deadline", "expanded")

    def __init__(self, max_visited, max_seconds):
        self.max_visited = _check_visited(max_visited)
        self.max_seconds = _check_seconds(max_seconds)
        self.deadline = None if self.max_seconds is None else time.perf_counter() + self.max_seconds
        self.expanded = 0

    def spend(self):
        self.expanded += 1
        if self.max_visited is not None and self.expanded > self.max_visited:
            raise DominanceUndecided(
                f"dominance query undecided: the search expanded max_visited={self.max_visited} outcomes "
                f"without an answer; pass a larger max_visited (or max_visited=None for no bound) to "
                f"dominates, flipping_sequence or compare")
        if self.deadline is not None and not self.expanded & 15 and time.perf_counter() > self.deadline:
            raise DominanceUndecided(
                f"dominance query undecided: the search ran past max_seconds={self.max_seconds} "
                f"({self.expanded} outcomes expanded); pass a larger max_seconds (or max_seconds=None "
                f"for no bound) to dominates, flipping_sequence or compare")


def _check_visited(value):
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise CPNetError(f"max_visited must be None or an int >= 1, got {value!r} ({type(value).__name__})")
    if value < 1:
        raise CPNetError(f"max_visited must be at least 1, got {value!r}")
    return int(value)


def _check_seconds(value):
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise CPNetError(f"max_seconds must be None or a positive number, got {value!r} "
                         f"({type(value).__name__})")
    if not math.isfinite(value) or value <= 0:
        raise CPNetError(f"max_seconds must be a positive finite number, got {value!r}")
    return float(value)


def relevant_parts(net, start, target):
    """The independent parts of a query: lists of variable indices, each in topological order.

    Parameters
    ----------
    net : CPNet
        An acyclic net.
    start, target : tuple of int
        Outcomes as value indices.

    Returns
    -------
    list of list of int
        The connected parts of the subgraph induced by the differing variables
        and their ancestors; every part holds at least one differing variable.
    """
    relevant = {i for i, (a, b) in enumerate(zip(start, target)) if a != b}
    stack = list(relevant)
    while stack:
        for j in net._par[stack.pop()]:
            if j not in relevant:
                relevant.add(j)
                stack.append(j)
    root = {i: i for i in relevant}

    def find(i):
        while root[i] != i:
            root[i] = root[root[i]]
            i = root[i]
        return i

    for i in relevant:
        for j in net._par[i]:
            a, b = find(i), find(j)
            if a != b:
                root[a] = b
    parts = {}
    for i in sorted(relevant, key=net._topo_rank.__getitem__):
        parts.setdefault(find(i), []).append(i)
    return list(parts.values())


class _Part:
    """One independent part of a query, with local indices 0..m-1 in topological order."""

    def __init__(self, net, members, start, target):
        self.members = members
        local = {g: k for k, g in enumerate(members)}
        self.par = tuple(tuple(local[j] for j in net._par[g]) for g in members)
        self.mult = tuple(net._mult[g] for g in members)
        self.rows = tuple(net._rows[g] for g in members)
        self.pos = tuple(net._pos[g] for g in members)
        self.size = tuple(net._size[g] for g in members)
        m = len(members)
        children = [[] for _ in range(m)]
        for i, ps in enumerate(self.par):
            for j in ps:
                children[j].append(i)
        self.children = tuple(tuple(c) for c in children)
        self.weight = penalty_weights(range(m), self.children, self.size)
        anc = [0] * m
        for i in range(m):
            mask = 1 << i
            for j in self.par[i]:
                mask |= anc[j]
            anc[i] = mask
        self.anc = tuple(anc)
        self.start = tuple(start[g] for g in members)
        self.target = tuple(target[g] for g in members)

    def __len__(self):
        return len(self.members)

    def row(self, i, state):
        k = 0
        for j, mm in zip(self.par[i], self.mult[i]):
            k += state[j] * mm
        return k

    def penalty(self, state):
        total = 0
        for i in range(len(state)):
            pos = self.pos[i].get(self.row(i, state))
            if pos is not None:
                total += self.weight[i] * pos[state[i]]
        return total

    def forward(self, state):
        """Kept value sets per variable from ``state`` (list of sets), or None if the target is unreachable."""
        allowed = [None] * len(state)
        for i in range(len(state)):
            ps = self.par[i]
            if math.prod(len(allowed[j]) for j in ps) > FORWARD_PRUNING_ROWS:
                allowed[i] = set(range(self.size[i]))
                continue
            keys = []
            for combo in itertools.product(*(allowed[j] for j in ps)):
                k = sum(v * mm for v, mm in zip(combo, self.mult[i]))
                if k in self.rows[i]:
                    keys.append(k)
            rows, pos = self.rows[i], self.pos[i]
            reach = _closure({state[i]}, keys, rows, pos, better=True)
            if self.target[i] not in reach:
                return None
            allowed[i] = reach & _closure({self.target[i]}, keys, rows, pos, better=False)
        return allowed

    def search(self, budget, counters):
        """Local witness path (list of local states) from start to target, or None."""
        start, target = self.start, self.target
        pen_target = self.penalty(target)
        pen_start = self.penalty(start)
        if pen_start - pen_target < sum(a != b for a, b in zip(start, target)):
            counters["pruned_penalty"] += 1
            return None
        allowed = self.forward(start)
        if allowed is None:
            counters["pruned_forward"] += 1
            return None
        counters["forward_pruned_values"] += sum(self.size) - sum(len(a) for a in allowed)
        m = len(start)
        by_priority = range(m - 1, -1, -1)
        rows, pos, weight, children, anc, row = self.rows, self.pos, self.weight, self.children, self.anc, self.row
        parent = {}
        stack = [(start, None, pen_start)]
        seen = set()
        expanded = 0
        while stack:
            state, prev, pen = stack.pop()
            if state in seen:
                continue
            seen.add(state)
            parent[state] = prev
            if state == target:
                path = []
                while state is not None:
                    path.append(state)
                    state = parent[state]
                return path[::-1]
            budget.spend()
            expanded += 1
            free = 0
            hamming = 0
            for i in range(m):
                if state[i] != target[i]:
                    hamming += 1
                    free |= anc[i]
            if pen - pen_target < hamming:
                counters["pruned_penalty"] += 1
                continue
            if expanded > DYNAMIC_PRUNING_AFTER:
                allowed = self.forward(state)
                if allowed is None:
                    counters["pruned_forward"] += 1
                    continue
            on_target, other = [], []
            for i in by_priority:
                if not (free >> i) & 1:
                    continue
                k = row(i, state)
                order = rows[i].get(k)
                if order is None:
                    continue
                here = pos[i][k][state[i]]
                for v in order[:here]:
                    if v not in allowed[i]:
                        continue
                    child = state[:i] + (v,) + state[i + 1:]
                    if child in seen:
                        continue
                    # incremental penalty: own term and the children's terms change
                    new_pen = pen - weight[i] * (here - pos[i][k][v])
                    for c in children[i]:
                        po, pn = pos[c].get(row(c, state)), pos[c].get(row(c, child))
                        new_pen += weight[c] * ((pn[child[c]] if pn is not None else 0)
                                                - (po[state[c]] if po is not None else 0))
                    (on_target if v == target[i] else other).append((child, state, new_pen))
            stack.extend(reversed(other))
            stack.extend(reversed(on_target))
        return None


def _closure(seed, keys, rows, pos, better):
    """Values reachable from ``seed`` by improving (``better``) or worsening steps under the rows ``keys``."""
    found = set(seed)
    grew = True
    while grew:
        grew = False
        for k in keys:
            order, rank = rows[k], pos[k]
            if better:
                cut = max(rank[v] for v in found)
                new = order[:cut]
            else:
                cut = min(rank[v] for v in found)
                new = order[cut + 1:]
            before = len(found)
            found.update(new)
            grew |= len(found) != before
    return found


def search(net, start, target, max_visited=DEFAULT_MAX_VISITED, max_seconds=DEFAULT_MAX_SECONDS, stats=None):
    """A witness path from ``start`` to ``target`` (index tuples), or None if there is none.

    Parameters
    ----------
    net : CPNet
        An acyclic net.
    start, target : tuple of int
        Outcomes as value indices in variable order.
    max_visited : int or None, optional
        Most outcomes expanded over all parts; None for no bound.
    max_seconds : float or None, optional
        Most seconds; None for no bound.
    stats : dict, optional
        Filled with counters: ``expanded``, ``parts``, ``relevant``,
        ``pruned_penalty``, ``pruned_forward``, ``forward_pruned_values``.

    Returns
    -------
    list of tuple of int or None
        Outcomes from ``start`` to ``target`` inclusive, one improving flip apart.

    Raises
    ------
    DominanceUndecided
        When a budget runs out.
    CPNetError
        For a budget that is not a positive int / number or None.
    """
    budget = _Budget(max_visited, max_seconds)
    counters = {"expanded": 0, "parts": 0, "relevant": 0, "pruned_penalty": 0, "pruned_forward": 0,
                "forward_pruned_values": 0}
    try:
        if start == target:
            return None
        parts = [_Part(net, members, start, target) for members in relevant_parts(net, start, target)]
        counters["parts"] = len(parts)
        counters["relevant"] = sum(len(p) for p in parts)
        paths = []
        for part in sorted(parts, key=len):
            local = part.search(budget, counters)
            if local is None:
                return None
            paths.append((part, local))
        return _join(start, paths)
    finally:
        counters["expanded"] = budget.expanded
        if stats is not None:
            stats.clear()
            stats.update(counters)


def _join(start, paths):
    full = list(start)
    out = [tuple(full)]
    for part, local in paths:
        for state in local[1:]:
            for k, g in enumerate(part.members):
                full[g] = state[k]
            out.append(tuple(full))
    return out


def compare(net, a, b, max_visited=DEFAULT_MAX_VISITED, max_seconds=DEFAULT_MAX_SECONDS):
    """``"equal"``, ``"better"``, ``"worse"``, ``"incomparable"`` or ``"undecided"`` for outcomes ``a``, ``b``.

    Parameters
    ----------
    net : CPNet
        An acyclic net.
    a, b : tuple of int
        Outcomes as value indices.
    max_visited, max_seconds : optional
        Budgets of each direction's search (see :func:`search`).

    Returns
    -------
    str
        ``"undecided"`` when a budget ran out and the other direction did not
        prove dominance (asymmetry settles the pair when it does).
    """
    _check_visited(max_visited)
    _check_seconds(max_seconds)
    if a == b:
        return "equal"
    try:
        if search(net, b, a, max_visited, max_seconds) is not None:
            return "better"
        decided = True
    except DominanceUndecided:
        decided = False
    try:
        if search(net, a, b, max_visited, max_seconds) is not None:
            return "worse"
    except DominanceUndecided:
        return "undecided"
    return "incomparable" if decided else "undecided"


ERRATA = (
    Erratum(
        key="cpnet-dominance-strict",
        where="Sec. 3 (CP-net semantics, ref. [17])",
        kind="interpretation",
        paper="The paper uses only the forward sweep to one optimum and does not define comparison "
              "of two trajectories.",
        ours="dominates(a, b) is strict dominance of ref. [17]: a non-empty improving flipping "
             "sequence from b to a; an outcome never dominates itself; compare() reports "
             "'equal', 'better', 'worse', 'incomparable', or 'undecided' when the bounded search "
             "runs out of budget.",
        why="This is the standard induced preference order of a CP-net (JAIR 21, 2004, Sec. 2–4); "
            "dominance testing is PSPACE-complete in general, so a bounded search says when it "
            "cannot decide rather than guess.",
    ),
)
