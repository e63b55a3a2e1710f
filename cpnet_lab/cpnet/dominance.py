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
   a witness, as no relevant CPT depends on it; *suffix fixing*, Boutilier et
   al. 2004).  The relevant variables split into the connected parts of the
   dependency graph they induce; parts share no CPT, so dominance holds iff
   every part can be improved to its target (each holds a differing
   variable), and the witnesses are concatenated.  The split is redone at
   every outcome of the search (an AND/OR search), also cutting at variables
   that forward pruning pins to one value, and a sub-problem that fails is
   remembered, so a net of a small core plus many independent variables is
   answered part by part, never over the product of their states.
2. **Refutation**, at every sub-problem: the *penalty* bound of Li, Vo &
   Kowalczyk (2011), in the potential-function form that the *rank* pruning
   of Laing, Thwaites & Gosling (2019) also uses, split into one potential
   per variable: ``phi_Y = sum_X paths(X -> Y) * pos_X`` falls by at least 1
   when ``Y`` flips and never rises otherwise, so ``phi_Y(worse) -
   phi_Y(better)`` bounds the flips of ``Y``.  A binary variable flips an odd
   number of times iff it differs, and a parent flips between two of its
   flips, before the first if worse's context keeps its value and after the
   last if better's context does not prefer its final value; so its flips are
   at most its parents' plus ``1 - blocked ends`` (bounds passed from parents
   to children, with parity) and its lower bound is passed to its parents.
   Then *forward pruning* (Boutilier et al. 2004, Sec. 5): in topological
   order each variable keeps only the values on an improving path from its
   value to its target under some context of its parents' kept values; a
   variable left with one value flips 0 times, which tightens the bounds
   again (iterated to a fixpoint).  As a fast path before the bounds, a
   differing variable with no differing ancestor must improve in its current
   context (the lexicographic order of a topological order is consistent
   with every improving flip).
   A *free leaf* -- a differing variable no other of the part reads, whose
   target value its context prefers now or at the end -- is flipped then
   without branching (*least variable flipping*).
3. **Search**: depth-first over improving flips of the part's variables,
   flips to a target value and flips late in topological order first,
   alternating with the same search from ``better`` over worsening flips
   (rounds of 64, 256, 1024, ... expansions; failures found stay known), so
   whichever direction is easier answers.
"""

from __future__ import annotations

import functools
import itertools
import math
import sys

import numpy as np

from cpnet_lab.cpnet import ordering
from cpnet_lab.cpnet.pruning_helpers import binary_kept, closure, find, path_weights
from cpnet_lab.cpnet.search_budget import Budget, RoundOver, check_seconds, check_visited
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import DominanceUndecided

__all__ = ["DEFAULT_MAX_VISITED", "DEFAULT_MAX_SECONDS", "search", "compare",
           "relevant_parts", "ERRATA"]

#: Default bound on the outcomes one dominance search expands.
DEFAULT_MAX_VISITED = 200_000
#: Default bound on the seconds one dominance search runs.
DEFAULT_MAX_SECONDS = 10.0
#: Largest product of kept parent values forward pruning enumerates per variable; above it
#: the variable keeps its whole domain (still sound, only less pruning).
FORWARD_PRUNING_ROWS = 4096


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
    """The relevant variables of a query, with local indices 0..m-1 in topological order.

    :meth:`solve` is an AND/OR search: at every outcome the variables still
    relevant (those differing from the target and their ancestors) split into
    independent parts, each solved on its own and remembered when it fails,
    so independent sub-problems are never searched as a product.
    """

    def __init__(self, net, members, start, target, budget, counters, improving=True):
        self.members = members
        self.improving = improving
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
        self.start = tuple(start[g] for g in members)
        self.target = tuple(target[g] for g in members)
        self.paths, self.exact = path_weights(self.children, self.size)
        self.lookup = self._position_table()
        self.binary = np.array([d == 2 for d in self.size], dtype=np.int64)
        anc = [0] * m
        for i in range(m):
            mask = 1 << i
            for j in self.par[i]:
                mask |= anc[j]
            anc[i] = mask
        self.anc = tuple(anc)          # bit j of anc[i]: j is i or an ancestor of i
        self.target_phi = self.potentials(self.target)
        self.budget, self.counters = budget, counters
        self.failed = set()
        self.solved = {}          # sub-problem key -> its flips (an AND node may ask again)

    def row(self, i, state):
        k = 0
        for j, mm in zip(self.par[i], self.mult[i]):
            k += state[j] * mm
        return k

    def components(self, state, within):
        """Independent parts (tuples of local indices, topological order) still differing in ``within``.

        Only variables of ``within`` may flip; parents outside it are constants.
        """
        target, par = self.target, self.par
        inside = set(within)
        relevant = {i for i in within if state[i] != target[i]}
        stack = list(relevant)
        while stack:
            for j in par[stack.pop()]:
                if j in inside and j not in relevant:
                    relevant.add(j)
                    stack.append(j)
        root = {i: i for i in relevant}
        for i in relevant:
            for j in par[i]:
                if j not in relevant:
                    continue
                a, b = find(root, i), find(root, j)
                if a != b:
                    root[a] = b
        groups = {}
        for i in sorted(relevant):
            groups.setdefault(find(root, i), []).append(i)
        return sorted((tuple(g) for g in groups.values()), key=len)

    def _position_table(self):
        """Flat lookup ``table[offset[i] + row * |D(i)| + value]`` of positions (0 for a missing row),
        with parent indices and multipliers padded for NumPy; None when the tables are too large."""
        m = len(self.size)
        spans = [math.prod(self.size[j] for j in ps) * d for ps, d in zip(self.par, self.size)]
        if sum(spans) > 1 << 22:
            return None
        table = np.zeros(sum(spans), dtype=np.int64)
        offset = np.cumsum([0] + spans[:-1]).astype(np.int64)
        for i in range(m):
            for k, p in self.pos[i].items():
                table[offset[i] + k * self.size[i]: offset[i] + (k + 1) * self.size[i]] = p
        width = max((len(ps) for ps in self.par), default=0)
        parents = np.zeros((m, max(width, 1)), dtype=np.intp)
        mults = np.zeros((m, max(width, 1)), dtype=np.int64)
        for i, ps in enumerate(self.par):
            parents[i, :len(ps)] = ps
            mults[i, :len(ps)] = self.mult[i]
        return table, offset, parents, mults, np.asarray(self.size, dtype=np.int64)

    def potentials(self, state):
        """Per-variable potentials ``phi[Y] = sum_X paths[X, Y] * pos_X(state)`` (int64 vector)."""
        if self.lookup is not None:
            table, offset, parents, mults, sizes = self.lookup
            values = np.asarray(state, dtype=np.int64)
            rows = (values[parents] * mults).sum(axis=1)
            return table[offset + rows * sizes + values] @ self.paths
        pos, row = self.pos, self.row
        here = np.zeros(len(state), dtype=np.int64)
        for i, v in enumerate(state):
            p = pos[i].get(row(i, state))
            if p is not None:
                here[i] = p[v]
        return here @ self.paths

    def lex_possible(self, state, comp):
        """False if a consistent lexicographic order puts the start of ``comp`` above its target.

        For a topological order, "compare at the first differing variable, in
        its (shared) parent context" is a total order that every improving flip
        climbs (Boutilier et al. 2004, Sec. 5).  A differing variable with no
        differing ancestor comes first in some topological order, so its target
        value must beat its start value in the current context (a missing CPT
        row refutes too: no flip of it is possible while its ancestors agree).
        A fast path: the flip bounds imply it where the potentials are exact,
        but it needs no NumPy work.
        """
        target, anc = self.target, self.anc
        differ = 0
        for i in comp:
            if state[i] != target[i]:
                differ |= 1 << i
        for i in comp:
            bit = 1 << i
            if not differ & bit or anc[i] & differ & ~bit:
                continue
            p = self.pos[i].get(self.row(i, state))
            if p is None or (p[target[i]] >= p[state[i]] if self.improving else p[target[i]] <= p[state[i]]):
                return False
        return True

    def flip_bounds(self, state, comp, pinned=frozenset()):
        """Upper bounds on the flips of each variable of ``comp`` (dict), or None if the target is
        provably out of reach.

        Upper bounds: ``phi_Y(worse) - phi_Y(better)`` bounds the number of
        flips of ``Y`` (each flip of ``Y`` lowers ``phi_Y`` by at least 1, other
        flips never raise it).  Lower bounds: a differing variable flips at
        least once; a binary variable flips an odd number of times iff it
        differs; between two flips of a binary variable a parent flips, and one
        more before its first flip if the worse outcome's context does not let
        it move.  Lower bounds are passed from children to parents, and any
        variable whose lower bound passes its upper bound refutes the query.
        """
        sub = list(state)                 # the end of this sub-problem: comp at its target
        for i in comp:
            sub[i] = self.target[i]
        room = self.potentials(state) - self.potentials(sub)
        if self.improving:
            worse, better = state, sub
        else:
            worse, better = sub, state
            room = -room
        size, exact, pos, row, par = self.size, self.exact, self.pos, self.row, self.par
        idx = np.fromiter(comp, dtype=np.intp, count=len(comp))
        differs = np.fromiter((worse[i] != better[i] for i in comp), dtype=np.int64, count=len(comp))
        u = np.where(exact[idx], room[idx], 1 << 62)
        u -= self.binary[idx] & ((u - differs) % 2)        # a binary variable's parity is fixed
        if np.any(u < differs):
            return None
        upper = dict(zip(comp, u.tolist()))
        for i in pinned:                  # forward pruning keeps one value: no flip
            upper[i] = 0
        lower = dict(zip(comp, differs.tolist()))
        blocked = {}
        for c in comp:
            if size[c] != 2 or not par[c]:
                continue
            p, q = pos[c].get(row(c, worse)), pos[c].get(row(c, better))
            # a parent flips before the first flip if worse's context keeps c, after the last if better's does
            blocked[c] = (p is None or p[worse[c]] == 0) + (q is None or q[better[c]] != 0)
            cap = sum(upper.get(j, 0) for j in par[c]) + 1 - blocked[c]
            if cap < upper[c]:
                d = lower[c]
                upper[c] = max(cap - (cap - d) % 2, 0)
                if upper[c] < d:
                    return None
        for c in reversed(comp):
            low = lower[c]
            if low > upper[c]:
                return None
            if c not in blocked or low == 0:
                continue
            need = low - 1 + blocked[c]
            if need <= 0:
                continue
            total = sum(upper.get(j, 0) for j in par[c])     # parents outside comp stay put
            if need > total:
                return None
            for j in par[c]:
                if j not in upper:
                    continue
                want = need - (total - upper[j])
                if want > lower[j]:
                    if size[j] == 2 and (want - (worse[j] != better[j])) % 2:
                        want += 1
                    lower[j] = want
        return upper

    def forward(self, state, comp, upper):
        """Kept value sets of the variables of ``comp`` (dict), or None if the target is out of reach.

        A variable whose flip bound ``upper`` is 0 keeps only its value.
        """
        allowed = {}
        for i in comp:
            if upper[i] == 0:
                allowed[i] = (state[i],)
                continue
            ps = self.par[i]
            kept = [allowed[j] if j in allowed else (state[j],) for j in ps]   # outside comp: constant
            if math.prod(len(a) for a in kept) > FORWARD_PRUNING_ROWS:
                allowed[i] = set(range(self.size[i]))
                continue
            rows, pos = self.rows[i], self.pos[i]
            keys = []
            for combo in itertools.product(*kept):
                k = sum(v * mm for v, mm in zip(combo, self.mult[i]))
                if k in rows:
                    keys.append(k)
            if self.size[i] == 2:
                allowed[i] = binary_kept(state[i], self.target[i], {rows[k][0] for k in keys}, self.improving)
                if allowed[i] is None:
                    return None
                continue
            reach = closure({state[i]}, keys, rows, pos, better=self.improving)
            if self.target[i] not in reach:
                return None
            allowed[i] = reach & closure({self.target[i]}, keys, rows, pos, better=not self.improving)
        return allowed

    def bounds_fixpoint(self, state, comp, upper):
        """Forward pruning and flip bounds in turn until no more variables are pinned; kept value
        sets (dict) or None if the target is out of reach."""
        while True:
            allowed = self.forward(state, comp, upper)
            if allowed is None:
                return None
            pinned = frozenset(i for i in comp if len(allowed[i]) == 1 and upper[i])
            if not pinned:
                return allowed
            upper = self.flip_bounds(state, comp, pinned.union(i for i in comp if not upper[i]))
            if upper is None:
                return None

    def free_leaf(self, state, comp):
        """``(i, now)`` for a differing variable ``i`` of ``comp`` with no child in ``comp`` that can
        move straight to its target now (``now`` True) or as the last flip, in the final context; or None.

        No variable of ``comp`` reads such an ``i``, so any witness stays a
        witness with ``i``'s flips replaced by that one flip: ``i`` is settled
        without branching (*least variable flipping*, Boutilier et al. 2004).
        """
        inside = set(comp)
        target, pos, row = self.target, self.pos, self.row
        sub = None
        for i in reversed(comp):
            if state[i] == target[i] or inside.intersection(self.children[i]):
                continue
            if sub is None:
                sub = list(state)
                for j in comp:
                    sub[j] = target[j]
            for now, context in ((True, state), (False, sub)):
                p = pos[i].get(row(i, context))
                if p is not None and (p[target[i]] < p[state[i]]) == self.improving:
                    return i, now
        return None

    def solve_leaf(self, state, comp, i, now):
        """Flips solving ``comp`` with the free leaf ``i`` (see :meth:`free_leaf`) flipped first or last."""
        flip = (i, self.target[i])
        if now:
            state = list(state)
            state[i] = self.target[i]
            flips, rest = [flip], self.components(state, comp)
        else:
            flips, rest = [], self.components(state, tuple(j for j in comp if j != i))
        for sub in rest:
            found = self.solve(state, sub)
            if found is None:
                return None
            flips += found
        return flips if now else flips + [flip]

    def solve(self, state, comp):
        """Improving flips ``[(local var, value), ...]`` taking ``comp`` of ``state`` to the target, or None."""
        outside = sorted({j for i in comp for j in self.par[i]}.difference(comp))
        key = (comp, tuple(state[i] for i in comp), tuple(state[j] for j in outside))
        if key in self.failed:
            return None
        if key in self.solved:
            return self.solved[key]
        self.budget.spend()
        counters = self.counters
        leaf = self.free_leaf(state, comp)
        if leaf is not None:
            flips = self.solve_leaf(state, comp, *leaf)
            (self.failed.add(key) if flips is None else self.solved.__setitem__(key, flips))
            return flips
        if not self.lex_possible(state, comp):
            counters["pruned_order"] += 1
            self.failed.add(key)
            return None
        upper = self.flip_bounds(state, comp)
        if upper is None:
            counters["pruned_penalty"] += 1
            self.failed.add(key)
            return None
        allowed = self.bounds_fixpoint(state, comp, upper)
        if allowed is None:
            counters["pruned_forward"] += 1
            self.failed.add(key)
            return None
        moving = tuple(i for i in comp if len(allowed[i]) > 1)
        if len(moving) < len(comp):
            # variables forward pruning pins to one value never flip: they cut the part apart
            groups = self.components(state, moving)
            if len(groups) > 1:
                flips = []
                for group in groups:
                    found = self.solve(state, group)
                    if found is None:
                        self.failed.add(key)
                        return None
                    flips += found
                self.solved[key] = flips
                return flips
            if not groups:
                return []
            comp = groups[0]
        target, rows, pos, row = self.target, self.rows, self.pos, self.row
        on_target, other = [], []
        for i in reversed(comp):
            k = row(i, state)
            order = rows[i].get(k)
            if order is None:
                continue
            here = pos[i][k][state[i]]
            for v in (order[:here] if self.improving else order[here + 1:]):
                if v in allowed[i]:
                    (on_target if v == target[i] else other).append((i, v))
        anc = self.anc
        for i, v in on_target + other:
            child = list(state)
            child[i] = v
            flips = [(i, v)]
            # the relevant set can only shrink when i reaches its target and no differing variable needs it
            if v != target[i] or any(child[j] != target[j] and anc[j] >> i & 1 for j in comp):
                subs = [comp]
            else:
                subs = self.components(child, comp)
            for sub in subs:
                found = self.solve(child, sub)
                if found is None:
                    break
                flips += found
            else:
                self.solved[key] = flips
                return flips
        self.failed.add(key)
        return None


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
        Filled with counters: ``expanded`` (sub-problems expanded), ``parts``
        (independent parts at the start), ``relevant`` (variables that can
        matter), ``pruned_penalty``, ``pruned_forward`` and ``pruned_order`` (sub-problems refuted by
        the flip bounds, forward pruning, or the lexicographic-order test).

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
    budget = Budget(max_visited, max_seconds)
    counters = {"expanded": 0, "parts": 0, "relevant": 0, "pruned_penalty": 0, "pruned_forward": 0,
                "pruned_order": 0}
    try:
        if start == target:
            return None
        # the penalty bound of Li et al. on the whole net refutes most queries at once
        if ordering.penalty(net, start) - ordering.penalty(net, target) < sum(
                a != b for a, b in zip(start, target)):
            counters["pruned_penalty"] += 1
            return None
        members = sorted((i for p in relevant_parts(net, start, target) for i in p),
                         key=net._topo_rank.__getitem__)
        part = _Part(net, members, start, target, budget, counters)
        back = functools.partial(_Part, net, members, target, start, budget, counters, improving=False)
        comps = part.components(part.start, range(len(members)))
        counters["parts"] = len(comps)
        counters["relevant"] = len(members)
        for comp in comps:      # cheap refutation of every part before any search
            if part.flip_bounds(part.start, comp) is None:
                counters["pruned_penalty"] += 1
                return None
        state = list(part.start)
        local = [tuple(state)]
        for comp in comps:
            found = _alternate(part, back, comp, budget)
            if found is None:
                return None
            for i, v in found:
                state[i] = v
                local.append(tuple(state))
        out, full = [], list(start)
        for state in local:
            for k, g in enumerate(members):
                full[g] = state[k]
            out.append(tuple(full))
        return out
    finally:
        counters["expanded"] = budget.expanded
        if stats is not None:
            stats.clear()
            stats.update(counters)


def _alternate(forward, backward, comp, budget):
    """Improving flips solving ``comp``, searching from the worse outcome (improving flips) and from the
    better one (worsening flips) in turn, each round four times longer; failures found are kept."""
    share = 64
    while True:
        for part in (forward, backward):
            if not isinstance(part, _Part):       # the backward search is built on first use
                part = backward = part()
            budget.cap = budget.expanded + share
            try:
                found = _solve(part, comp)
            except RoundOver:
                continue
            finally:
                budget.cap = None
            if found is None or part is forward:
                return found
            states = [list(part.start)]
            for i, v in found:
                states.append(states[-1][:])
                states[-1][i] = v
            return [(i, states[j][i]) for j, (i, _) in reversed(list(enumerate(found)))]
        share *= 4


def _solve(part, comp):
    """``part.solve`` from the start, with room for as many nested calls as the flips can take."""
    depth = sys.getrecursionlimit()
    try:
        sys.setrecursionlimit(max(depth, 20_000))
        return part.solve(part.start, comp)
    except RecursionError:
        raise DominanceUndecided("dominance query undecided: the search nested deeper than Python's "
                                 "recursion limit allows; raise it with sys.setrecursionlimit") from None
    finally:
        sys.setrecursionlimit(depth)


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
    check_visited(max_visited)
    check_seconds(max_seconds)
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
