"""Alg. 2 on counts computed once per database: the fast learner and the alpha1 x alpha2 phase map.

:class:`EvidenceCounts` holds the alpha-independent counts of Definitions 1-4;
every ratio the thresholds compare is ranked on one exact
:class:`~cpnet_lab.learning.exact.RatioScale`, so each (alpha1, alpha2) costs
two binary searches and a few integer array operations, and gives exactly
what the loop oracle :func:`~cpnet_lab.learning.definitions.learn_structure_loop`
gives.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from cpnet_lab.errors import LearningError
from cpnet_lab.learning._docs import fill_doc
from cpnet_lab.learning.definitions import check_database
from cpnet_lab.learning.exact import RatioScale, exact_threshold, to_floats
from cpnet_lab.learning.options import _READINGS, LearningOptions, resolve_options, value_pairs
from cpnet_lab.learning.preferences import PreferenceDatabase
from cpnet_lab.learning.structure import Structure, draw_edges, structure_label, parents_of

__all__ = ["EvidenceCounts", "learn_structure", "learned_edges", "counts_for", "options_and_counts",
           "alpha_phase_map", "alpha_phase_map_loop"]


def _bitsets(mask: np.ndarray) -> np.ndarray:
    """Columns of a (comparisons, attributes) bool array as bit sets: (attributes, words) uint64."""
    bits = np.packbits(np.ascontiguousarray(mask.T), axis=1)          # (attributes, bytes)
    pad = (-bits.shape[1]) % 8
    if pad:
        bits = np.concatenate([bits, np.zeros((bits.shape[0], pad), dtype=np.uint8)], axis=1)
    return np.ascontiguousarray(bits).view(np.uint64)


def _popcount_products(rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """``counts[m, n] = |rows[m] ∩ columns[n]|`` of two bit-set arrays, shape (m, n) int64.

    The integer equivalent of ``A.T @ B`` for 0/1 matrices, by AND + popcount
    (exact; no floating-point BLAS).  Chunked over ``m`` to bound memory.
    """
    n_rows, _ = rows.shape
    out = np.empty((n_rows, columns.shape[0]), dtype=np.int64)
    step = max(1, (1 << 21) // max(1, columns.size))          # ~16 MB of words per chunk
    for start in range(0, n_rows, step):
        block = rows[start:start + step, None, :] & columns[None, :, :]
        out[start:start + step] = np.bitwise_count(block).sum(axis=2, dtype=np.int64)
    return out


class EvidenceCounts:
    """The alpha-independent counts of Definitions 1-4 for one database, computed once.

    Parameters
    ----------
    db : PreferenceDatabase
        At least two comparisons.
    pair_reading : {"unordered", "ordered"}
        Definition 1 reading (the counts depend on it).

    Attributes
    ----------
    db : PreferenceDatabase
    n_pairs : int
    in_pair : numpy.ndarray of int, shape (n, V)
        ``|O_{Pm, pair v}|``.
    subset : numpy.ndarray of int, shape (n, V, n, 2)
        ``|E_{Pn=b|Pm, pair v}|``.
    first_wins : numpy.ndarray of int, shape (n, V, n, 2)
        How many of those comparisons the outcome with the pair's first value wins.
    scale : RatioScale
        Exact ranks ``"evidence"`` (n, V), ``"conditional"`` and ``"g1"``
        (n, V, n, 2) of the ratios the thresholds compare.
    evidence, conditional, g1 : numpy.ndarray of float
        The same ratios as floats (NaN where undefined), for display only.

    Notes
    -----
    Each indicator column over the comparisons (``Pm`` in the value pair,
    first value won, ``Pn = b`` on both sides) is packed into a bit set of
    64 comparisons per word; every count is the popcount of an AND of two
    bit sets, for all ``(Pm, Pn)`` at once.  No Python loop over comparisons
    and no floating-point matrix product, so 100,000 comparisons of 32
    attributes take a few tens of milliseconds.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> counts = EvidenceCounts(db)
    >>> counts.n_pairs, counts.in_pair[:, 0].tolist()
    (10, [6, 6, 6])
    """

    def __init__(self, db: PreferenceDatabase, pair_reading: str = "unordered"):
        check_database(db)
        if pair_reading not in _READINGS:
            raise LearningError(f"pair_reading={pair_reading!r} is not one of {_READINGS}")
        self.db = db
        self.pair_reading = pair_reading
        better, worse = db.better, db.worse
        self.n_pairs = len(db)
        n = db.n_attributes
        pairs = value_pairs(pair_reading)
        V = len(pairs)
        agree = [_bitsets((better == b) & (worse == b)) for b in (0, 1)]
        subset = np.empty((n, V, n, 2), dtype=np.int64)
        first_wins = np.empty((n, V, n, 2), dtype=np.int64)
        in_pair = np.empty((n, V), dtype=np.int64)
        for v, (first, second) in enumerate(pairs):
            member = ((better == first) & (worse == second) if pair_reading == "ordered"
                      else better != worse)
            in_pair[:, v] = np.count_nonzero(member, axis=0)
            member_bits = _bitsets(member)
            first_bits = _bitsets(member & (better == first))
            for b in (0, 1):
                subset[:, v, :, b] = _popcount_products(member_bits, agree[b])
                first_wins[:, v, :, b] = _popcount_products(first_bits, agree[b])
        diagonal = np.arange(n)
        subset[diagonal, :, diagonal, :] = 0
        first_wins[diagonal, :, diagonal, :] = 0
        self.in_pair, self.subset, self.first_wins = in_pair, subset, first_wins
        union = np.broadcast_to(subset.sum(axis=3, keepdims=True), subset.shape)
        best = np.maximum(first_wins, subset - first_wins)
        self.scale = RatioScale(evidence=(in_pair, np.full_like(in_pair, self.n_pairs)),
                                conditional=(subset, union), g1=(best, subset))
        with np.errstate(invalid="ignore", divide="ignore"):
            self.evidence = in_pair / self.n_pairs
            self.conditional = np.where(union > 0, subset / np.where(union > 0, union, 1), np.nan)
            self.g1 = np.where(subset > 0, best / np.where(subset > 0, subset, 1), np.nan)

    @property
    def attributes(self) -> tuple:
        """Attribute names of the counted database, in order."""
        return self.db.attributes


def options_and_counts(source, options: LearningOptions | None, overrides: dict):
    """The resolved options and the counts of ``source`` for them (see :func:`counts_for`)."""
    opts = resolve_options(options, overrides)
    return opts, counts_for(source, opts)


def counts_for(source, opts: LearningOptions) -> EvidenceCounts:
    """``source`` as EvidenceCounts for ``opts.pair_reading`` (computed from a database)."""
    if isinstance(source, EvidenceCounts):
        if source.pair_reading != opts.pair_reading:
            raise LearningError(f"counts were computed with pair_reading={source.pair_reading!r}"
                                f" but the options ask for {opts.pair_reading!r}")
        return source
    if isinstance(source, PreferenceDatabase):
        return EvidenceCounts(source, opts.pair_reading)
    raise LearningError(f"expected a PreferenceDatabase or EvidenceCounts, got "
                        f"{type(source).__name__}")


def _g2_ranks(counts: EvidenceCounts, level2) -> np.ndarray:
    """Rank of g2 (-1: none) for factor levels ``level2`` of any shape S: shape S + (n, V, n)."""
    ranks = counts.scale.ranks
    level2 = np.asarray(level2)[..., None, None, None, None]
    factor = (ranks["conditional"] >= 0) & (ranks["conditional"] >= level2) & (ranks["g1"] >= 0)
    return np.where(factor, ranks["g1"], -1).max(axis=-1)


def _g3_ranks(g2: np.ndarray, comparable: np.ndarray) -> np.ndarray:
    """Rank of g3 (-1: undefined) from g2 ranks (..., n, V, n) and comparable (n, V)."""
    g3 = np.where(comparable[:, :, None], g2, -1).max(axis=-2)
    n = g3.shape[-1]
    g3[..., np.arange(n), np.arange(n)] = -1
    return g3


def _edge_level(counts: EvidenceCounts, opts: LearningOptions, alpha2):
    edge = alpha2 if opts.edge_threshold is None else opts.edge_threshold_exact
    return edge, counts.scale.level(edge, opts.strict)


@fill_doc
def learn_structure(source, alpha1, alpha2, options: LearningOptions | None = None,
                    **overrides) -> Structure:
    """Alg. 2 on precomputed counts (the same result as the loop oracle).

    Parameters
    ----------
    %(learn_source)s

    Returns
    -------
    structure : Structure
        The candidate and drawn edges, the g-scores and the dropped cycles.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> structure = learn_structure(db, 0.5, 0.6)
    >>> structure.edges
    [('P3', 'P1'), ('P2', 'P3')]
    >>> structure.dropped[0]["cycle"]          # P1 -> P3 ties P3 -> P1 at g3 = 1 and comes later
    ['P3', 'P1', 'P3']
    """
    opts, counts = options_and_counts(source, options, overrides)
    alpha1 = exact_threshold("alpha1", alpha1)
    alpha2 = exact_threshold("alpha2", alpha2)
    scale, strict = counts.scale, opts.strict
    comparable = scale.passes("evidence", alpha1, strict)
    factor = scale.passes("conditional", alpha2, strict)
    g3 = _g3_ranks(_g2_ranks(counts, scale.level(alpha2, strict)), comparable)
    edge, edge_level = _edge_level(counts, opts, alpha2)
    g3_exact = np.array([scale.value(r) for r in g3.ravel()], dtype=object).reshape(g3.shape)
    passed = {(int(m), int(c)): g3_exact[m, c] for m, c in zip(*np.nonzero(g3 >= max(edge_level, 0)))}
    candidates, edges, dropped = draw_edges(passed, opts, counts.attributes)
    return Structure(counts.attributes, alpha1, alpha2, edge, to_floats(g3_exact), counts.evidence,
                     comparable, counts.conditional, factor, counts.g1, candidates, edges,
                     dropped, opts, g3_exact)


def learned_edges(counts: EvidenceCounts, alpha1, alpha2, options: LearningOptions | None = None,
                  memo: dict | None = None) -> list:
    """The edges :func:`learn_structure` draws at (alpha1, alpha2), computing only those.

    Parameters
    ----------
    counts : EvidenceCounts
    alpha1, alpha2 : number or fractions.Fraction
        Thresholds, read as by :func:`learn_structure`.
    options : LearningOptions, optional
    memo : dict, optional
        Edges already drawn for these ``counts`` and ``options``, keyed by the
        dependencies that passed the edge threshold (and their g3 ranks); filled
        here, so a scan over many thresholds draws each distinct candidate set once.

    Returns
    -------
    list of (parent, child)
        ``learn_structure(counts, alpha1, alpha2, options).edges``.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> memo = {}
    >>> learned_edges(EvidenceCounts(db), 0.5, 0.6, memo=memo)
    [('P3', 'P1'), ('P2', 'P3')]
    >>> learned_edges(EvidenceCounts(db), 0.5, 0.6, memo=memo) == learn_structure(db, 0.5, 0.6).edges
    True
    """
    opts, counts = options_and_counts(counts, options, {})
    alpha1 = exact_threshold("alpha1", alpha1)
    alpha2 = exact_threshold("alpha2", alpha2)
    scale, strict = counts.scale, opts.strict
    g3 = _g3_ranks(_g2_ranks(counts, scale.level(alpha2, strict)), scale.passes("evidence", alpha1, strict))
    _, edge_level = _edge_level(counts, opts, alpha2)
    m, c = np.nonzero(g3 >= max(edge_level, 0))
    key = tuple(zip(m.tolist(), c.tolist(), g3[m, c].tolist()))
    if memo is not None and key in memo:
        return list(memo[key])
    passed = {(mi, ci): scale.value(r) for mi, ci, r in key}
    edges = draw_edges(passed, opts, counts.attributes)[1]
    if memo is not None:
        memo[key] = list(edges)
    return edges


def _grid(source, alpha1_grid, alpha2_grid, options, overrides):
    """Options, counts, exact grids and an empty code array of a phase map."""
    opts, counts = options_and_counts(source, options, overrides)
    a1 = [exact_threshold("alpha1", a) for a in alpha1_grid]
    a2 = [exact_threshold("alpha2", a) for a in alpha2_grid]
    return opts, counts, a1, a2, np.zeros((len(a1), len(a2)), dtype=np.int64)


@fill_doc
def alpha_phase_map(source, alpha1_grid: Sequence, alpha2_grid: Sequence,
                    options: LearningOptions | None = None, **overrides):
    """Which structure Alg. 2 learns at each (alpha1, alpha2) of a grid.

    Parameters
    ----------
    %(grid_args)s

    Returns
    -------
    codes : numpy.ndarray of int, shape (len(alpha1_grid), len(alpha2_grid))
        Index into ``labels`` of the structure learned at each grid point.
    labels : list of str
        :func:`structure_label` of each distinct structure, in order of first
        appearance (row-major scan of the grid).

    Notes
    -----
    The same result as :func:`learn_structure` at every grid point
    (:func:`alpha_phase_map_loop`), but the g3 ranks of the whole grid are
    integer arrays, and the edge drawing of Alg. 2 runs once per distinct set
    of candidate dependencies, in order of first appearance.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> codes, labels = alpha_phase_map(db, [0.5, 0.7], [0.6, 0.9])
    >>> codes.tolist(), labels
    ([[0, 1], [1, 1]], ['P1<-P3; P3<-P2', '(no edge)'])
    """
    opts, counts, a1, a2, codes = _grid(source, alpha1_grid, alpha2_grid, options, overrides)
    if not a1 or not a2:
        return codes, []
    scale, strict, n = counts.scale, opts.strict, len(counts.attributes)
    g2 = _g2_ranks(counts, [scale.level(a, strict) for a in a2])            # (A2, n, V, n)
    edge_levels = np.array([max(_edge_level(counts, opts, a)[1], 0) for a in a2])
    levels1 = np.array([scale.level(a, strict) for a in a1])
    comparable = scale.ranks["evidence"][None] >= levels1[:, None, None]   # (A1, n, V)
    sets, set_of_row = np.unique(comparable.reshape(len(a1), -1), axis=0, return_inverse=True)
    keys = np.empty((len(a1), len(a2), n * n), dtype=np.int64)
    for k, flat in enumerate(sets):
        g3 = _g3_ranks(g2, flat.reshape(n, -1))                             # (A2, n, n)
        keys[set_of_row.ravel() == k] = np.where(g3 >= edge_levels[:, None, None], g3,
                                                 -1).reshape(len(a2), -1)
    unique, first, inverse = np.unique(keys.reshape(-1, n * n), axis=0, return_index=True,
                                       return_inverse=True)
    labels: list[str] = []
    code_of_key = np.empty(len(unique), dtype=np.int64)
    for u in np.argsort(first, kind="stable"):
        ranks = unique[u].reshape(n, n)
        passed = {(int(m), int(c)): scale.value(ranks[m, c]) for m, c in zip(*np.nonzero(ranks >= 0))}
        _, edges, _ = draw_edges(passed, opts, counts.attributes)
        label = structure_label(parents_of(edges, counts.attributes))
        if label not in labels:
            labels.append(label)
        code_of_key[u] = labels.index(label)
    codes[...] = code_of_key[inverse.ravel()].reshape(len(a1), len(a2))
    return codes, labels


def alpha_phase_map_loop(source, alpha1_grid: Sequence, alpha2_grid: Sequence,
                         options: LearningOptions | None = None, **overrides):
    """:func:`alpha_phase_map` by one :func:`learn_structure` call per grid point (the oracle).

    Takes the same parameters and returns the same ``(codes, labels)`` as
    :func:`alpha_phase_map`; the tests check the two against each other.
    """
    opts, counts, a1, a2, codes = _grid(source, alpha1_grid, alpha2_grid, options, overrides)
    labels: list[str] = []
    for i, x in enumerate(a1):
        for j, y in enumerate(a2):
            label = learn_structure(counts, x, y, opts).label()
            if label not in labels:
                labels.append(label)
            codes[i, j] = labels.index(label)
    return codes, labels
