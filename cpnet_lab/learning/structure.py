"""Alg. 2's result and its second loop: order the dependencies, draw them, break cycles.

Both implementations of Alg. 2 (the loop oracle of
:mod:`cpnet_lab.learning.definitions` and the counts of
:mod:`cpnet_lab.learning.counts`) end here, with the exact ``g3`` values of
the dependencies that passed the edge threshold.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Mapping, Sequence

import networkx as nx
import numpy as np

from cpnet_lab.errors import LearningError
from cpnet_lab.learning.options import LearningOptions, value_pairs

__all__ = ["Structure", "structure_label", "edge_set", "draw_edges"]


@dataclass
class Structure:
    """The result of Alg. 2 with the diagnostics a reader can inspect.

    Attributes
    ----------
    attributes : tuple of str
    alpha1, alpha2, edge_threshold : fractions.Fraction
        The thresholds as compared (exact; ``float()`` them for display).
    g3 : numpy.ndarray of float, shape (n, n)
        ``g3[m, n] = g3(Pm, Pn)`` for display; NaN where ``Pm`` is not
        comparable, has no factor in ``Pn``, or ``m == n``.
    evidence : numpy.ndarray of float, shape (n, V)
        Unconditional evidence of each value pair (V = 1 unordered, 2 ordered).
    comparable : numpy.ndarray of bool, shape (n, V)
    conditional : numpy.ndarray of float, shape (n, V, n, 2)
        ``E(Pn = b | Pm)``, NaN where undefined.
    factor : numpy.ndarray of bool, shape (n, V, n, 2)
    g1 : numpy.ndarray of float, shape (n, V, n, 2)
        Alg. 2's ``g1 = max(N, 1 - N)``, NaN where undefined.
    candidates : list of (parent, child, fractions.Fraction)
        Dependencies above the edge threshold in processing order, with g3.
    edges : list of (parent, child)
        The kept edges, in the order they were added.
    dropped : list of dict
        One entry per edge removed for a cycle: ``parent``, ``child``, ``g3``
        (a Fraction) and the ``cycle`` (list of attribute names).
    options : LearningOptions
    g3_exact : numpy.ndarray of object, shape (n, n)
        ``g3`` as :class:`fractions.Fraction`, None where undefined: what the
        thresholds and the edge order compare.
    """

    attributes: tuple
    alpha1: Fraction
    alpha2: Fraction
    edge_threshold: Fraction
    g3: np.ndarray
    evidence: np.ndarray
    comparable: np.ndarray
    conditional: np.ndarray
    factor: np.ndarray
    g1: np.ndarray
    candidates: list
    edges: list
    dropped: list
    options: LearningOptions
    g3_exact: np.ndarray

    @property
    def parents(self) -> dict[str, list[str]]:
        """``{attribute: [parents in attribute order]}`` for every attribute."""
        return parents_of(self.edges, self.attributes)

    def g3_frame(self):
        """``g3`` as a DataFrame: rows ``Pm`` (the preference varies), columns ``Pn`` (the condition).

        Returns
        -------
        pandas.DataFrame
            Shape (n_attributes, n_attributes), floats; NaN where g3 is undefined.
        """
        import pandas as pd

        frame = pd.DataFrame(self.g3, index=list(self.attributes), columns=list(self.attributes))
        frame.index.name = "Pm"
        frame.columns.name = "Pn"
        return frame

    def factors_frame(self):
        """One row per (Pm, value pair, Pn, b): evidence, factor flag and Alg. 2's g1.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        pairs = value_pairs(self.options.pair_reading)
        rows = []
        n = len(self.attributes)
        for m in range(n):
            for v, pair in enumerate(pairs):
                for c in range(n):
                    if c == m:
                        continue
                    for b in (0, 1):
                        rows.append({
                            "Pm": self.attributes[m], "pair": f"{pair[0]},{pair[1]}",
                            "comparable": bool(self.comparable[m, v]),
                            "Pn": self.attributes[c], "b": b,
                            "evidence": float(self.conditional[m, v, c, b]),
                            "factor": bool(self.factor[m, v, c, b]),
                            "g1": float(self.g1[m, v, c, b]),
                        })
        return pd.DataFrame(rows)

    def label(self) -> str:
        """A short text naming the structure, e.g. ``"P6<-P7,P8,P9; P1<-P6"``."""
        return structure_label(self.parents)


def parents_of(edges, attributes: Sequence[str]) -> dict[str, list[str]]:
    """``{attribute: [parents in attribute order]}`` from ``(parent, child)`` edges."""
    index = {a: i for i, a in enumerate(attributes)}
    result: dict[str, list[str]] = {a: [] for a in attributes}
    for parent, child in edges:
        result[child].append(parent)
    for child in result:
        result[child].sort(key=index.__getitem__)
    return result


def structure_label(parents: Mapping[str, Sequence[str]]) -> str:
    """Name a structure by its parent sets.

    Parameters
    ----------
    parents : mapping
        ``{attribute: [parents]}``.

    Returns
    -------
    str
        ``"P6<-P7,P8,P9; P1<-P6"``; ``"(no edge)"`` if there is no edge.

    Examples
    --------
    >>> structure_label({"P6": ["P7", "P8"], "P7": []})
    'P6<-P7,P8'
    """
    parts = [f"{child}<-{','.join(ps)}" for child, ps in parents.items() if ps]
    return "; ".join(parts) if parts else "(no edge)"


def edge_set(parents: Mapping[str, Sequence[str]]) -> set:
    """The ``(parent, child)`` edges of parent sets ``{child: [parents]}``.

    Examples
    --------
    >>> sorted(edge_set({"A": ["B", "C"], "B": []}))
    [('B', 'A'), ('C', 'A')]
    """
    return {(p, c) for c, ps in parents.items() for p in ps}


def _orient(m: int, n: int, direction: str) -> tuple[int, int]:
    """(parent, child) of the dependency g3(Pm, Pn)."""
    return (n, m) if direction == "condition_is_parent" else (m, n)


def draw_edges(candidates: Mapping[tuple[int, int], Fraction], options: LearningOptions,
               attributes: Sequence[str]):
    """Alg. 2's second loop on the dependencies that passed the edge threshold.

    Parameters
    ----------
    candidates : mapping
        ``{(m, n): g3(Pm, Pn)}`` (exact) of the dependencies above the threshold.
    options : LearningOptions
        ``direction``, ``tie_break`` and ``cycles`` matter.
    attributes : sequence of str

    Returns
    -------
    processed : list of (parent, child, Fraction)
        Every candidate in processing order: decreasing g3, equal g3 by
        (child, parent) in attribute order (or reversed).
    edges : list of (parent, child)
        The kept edges in the order they were added.
    dropped : list of dict
        The edges removed because they closed a cycle.  Edges come in
        decreasing g3, so the new edge always has the lowest g3 of the cycle
        it closes (the most recent one on ties): it is the one removed.

    Raises
    ------
    LearningError
        ``cycles="error"`` and an edge closes a cycle (the message names it).
    """
    sign = 1 if options.tie_break == "attribute_order" else -1
    order = sorted(candidates, key=lambda mc: (-candidates[mc], sign * mc[0], sign * mc[1]))
    graph = nx.DiGraph()
    graph.add_nodes_from(range(len(attributes)))
    processed, edges, dropped = [], [], []
    for m, c in order:
        parent, child = _orient(m, c, options.direction)
        value = candidates[(m, c)]
        processed.append((attributes[parent], attributes[child], value))
        if nx.has_path(graph, child, parent):
            path = nx.shortest_path(graph, child, parent)
            cycle = [attributes[i] for i in path + [child]]
            if options.cycles == "error":
                raise LearningError(f"edge {attributes[parent]} -> {attributes[child]} "
                                    f"(g3 = {float(value):.4g}) closes the cycle "
                                    f"{' -> '.join(cycle)}")
            dropped.append({"parent": attributes[parent], "child": attributes[child],
                            "g3": value, "cycle": cycle})
            continue
        graph.add_edge(parent, child)
        edges.append((attributes[parent], attributes[child]))
    return processed, edges, dropped
