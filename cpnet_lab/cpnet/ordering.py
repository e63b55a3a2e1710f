"""Orders over outcomes: the penalty function, a ranking of all outcomes, and the consistency check.

Use through :class:`cpnet_lab.cpnet.network.CPNet` (``penalty``, ``rank_outcomes``,
``is_consistent``).
"""

from __future__ import annotations

import itertools

import networkx as nx

from cpnet_lab.cpnet.tables import as_count
from cpnet_lab.errors import CPNetError

__all__ = ["MAX_RANKED_OUTCOMES", "MAX_EXHAUSTIVE_OUTCOMES", "penalty_weights", "penalty",
           "rank_outcomes", "is_consistent", "flip_graph"]

#: Largest number of outcomes :meth:`CPNet.rank_outcomes` will list.
MAX_RANKED_OUTCOMES = 1 << 16
#: Largest number of outcomes the exhaustive consistency check of a cyclic net visits.
MAX_EXHAUSTIVE_OUTCOMES = 1 << 16


def penalty_weights(topo, children, sizes, members=None):
    """Penalty weights ``w(X) = 1 + sum over children C of w(C) * (|D(C)| - 1)``.

    Parameters
    ----------
    topo : sequence of int
        Variable indices in topological order.
    children : sequence of sequence of int
        ``children[i]``: the children of variable ``i``.
    sizes : sequence of int
        Domain sizes.
    members : set of int, optional
        Restrict the net to these variables (children outside are ignored).

    Returns
    -------
    tuple of int
        One weight per variable (0 for a variable outside ``members``).
    """
    weight = [0] * len(sizes)
    for i in reversed(topo):
        if members is not None and i not in members:
            continue
        weight[i] = 1 + sum(weight[c] * (sizes[c] - 1) for c in children[i])
    return tuple(weight)


def penalty(net, idx):
    """The weighted penalty of an outcome (Li, Vo & Kowalczyk 2011).

    ``penalty(o) = sum_X w(X) * pos_X(o)`` where ``pos_X(o)`` is the place of
    ``o[X]`` in the CPT row selected by ``o``'s parent values (0 = best; 0 for
    a missing row) and ``w`` is :func:`penalty_weights`.  An improving flip of
    ``X`` lowers ``X``'s term by at least ``w(X)`` and raises each child's by at
    most ``w(C) * (|D(C)| - 1)``, so it lowers the penalty by at least 1: if
    ``a`` dominates ``b``, ``penalty(b) - penalty(a)`` is at least the number
    of flips, hence at least the Hamming distance of ``a`` and ``b``.

    Parameters
    ----------
    net : CPNet
        An acyclic net.
    idx : tuple of int
        The outcome as value indices in variable order.

    Returns
    -------
    int

    Examples
    --------
    >>> from cpnet_lab.cpnet import CPNet
    >>> net = CPNet({"S": [0, 1], "W": [0, 1]}, {"W": ["S"]},
    ...             {"S": [{"if": {}, "prefer": [0, 1]}],
    ...              "W": [{"if": {"S": 0}, "prefer": [0, 1]}, {"if": {"S": 1}, "prefer": [1, 0]}]})
    >>> [net.penalty(o) for o in [(0, 0), (0, 1), (1, 1), (1, 0)]]
    [0, 1, 2, 3]
    """
    total = 0
    for i in range(len(idx)):
        pos = net._pos[i].get(net._row_index(i, idx))
        if pos is not None:
            total += net._weight[i] * pos[idx[i]]
    return total


def rank_outcomes(net, limit=MAX_RANKED_OUTCOMES):
    """All outcomes best first, in a linear extension of the induced order.

    Outcomes are sorted by :func:`penalty` (ties by domain position, first
    variable slowest).  Since an improving flip strictly lowers the penalty,
    whenever ``a`` dominates ``b``, ``a`` comes first.

    Parameters
    ----------
    net : CPNet
        An acyclic net.
    limit : int, optional
        Refuse nets with more outcomes than this (default 65536).

    Returns
    -------
    list of dict

    Raises
    ------
    CPNetError
        If the net has more than ``limit`` outcomes.
    """
    limit = as_count(limit, "limit")
    total = net.n_outcomes
    if total > limit:
        raise CPNetError(f"rank_outcomes: the net has {total} outcomes, more than limit={limit}")
    ranked = sorted(itertools.product(*(range(s) for s in net._size)),
                    key=lambda idx: (penalty(net, idx), idx))
    return [net._decode(idx) for idx in ranked]


def is_consistent(net, limit=MAX_EXHAUSTIVE_OUTCOMES):
    """True iff no outcome of ``net`` is strictly preferred to itself.

    Acyclic nets are always consistent (Boutilier et al. 2004, Thm. 1).  For a
    cyclic net the graph of improving flips over all outcomes is searched for
    a cycle, which needs at most ``limit`` outcomes.

    Parameters
    ----------
    net : CPNet
    limit : int, optional
        Largest number of outcomes the exhaustive check of a cyclic net may enumerate.

    Returns
    -------
    bool

    Raises
    ------
    CPNetError
        For a cyclic net with more than ``limit`` outcomes.
    """
    limit = as_count(limit, "limit")
    if net.is_acyclic():
        return True
    total = net.n_outcomes
    if total > limit:
        raise CPNetError(f"is_consistent: the cyclic net has {total} outcomes, more than "
                         f"limit={limit}, too many for the exhaustive check")
    return nx.is_directed_acyclic_graph(flip_graph(net))


def flip_graph(net):
    """DiGraph of improving flips over all outcomes (index tuples), edges worse -> better."""
    g = nx.DiGraph()
    for idx in itertools.product(*(range(s) for s in net._size)):
        g.add_node(idx)
        for i in range(len(idx)):
            k = net._row_index(i, idx)
            order = net._rows[i].get(k)
            if order is None:
                continue
            here = net._pos[i][k][idx[i]]
            for v in order[:here]:
                g.add_edge(idx, idx[:i] + (v,) + idx[i + 1:])
    return g
