"""Definitions 1-5 and Alg. 2's scores as literal loops: the learner's reference (oracle).

For binary attributes, with ``P`` the database of comparisons ``(o, o')``
(``o`` preferred), the paper's Definitions 1-5 (from de Amo et al., ref. [31])
read:

1. ``O_{Pm}`` -- the comparisons in which ``Pm`` takes the two different
   values, one on each side;
2. ``E(Pm) = |O_{Pm}| / |P|``; ``Pm`` is *comparable* if ``E(Pm) > alpha1``;
3. ``E_{Pn=b|Pm}`` -- the comparisons of ``O_{Pm}`` with ``Pn = b`` on both sides;
4. ``E(Pn=b|Pm) = |E_{Pn=b|Pm}| / |E_{Pn=0|Pm} ∪ E_{Pn=1|Pm}|``;
5. ``b`` is a *factor* of ``Pm`` if ``E(Pn=b|Pm) > alpha2``;

and Alg. 2 scores ``g1 = max(N, 1 - N)`` (``N`` the share of ``E_{Pn=b|Pm}``
won by the outcome with ``Pm = 0``), ``g2`` = the largest ``g1`` over the
factors, ``g3(Pm, Pn)`` = the largest ``g2`` over the comparable value pairs.
Every ratio is a :class:`fractions.Fraction` (None where undefined), so the
threshold tests are exact.  Points the text leaves open are options of
:class:`~cpnet_lab.learning.options.LearningOptions` (erratum keys
``learning-def*`` and ``learning-alg2-*``).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from cpnet_lab.errors import LearningError
from cpnet_lab.learning._docs import fill_doc
from cpnet_lab.learning.exact import exact_threshold, exceeds, ratio, to_floats
from cpnet_lab.learning.options import _READINGS, LearningOptions, resolve_options, value_pairs
from cpnet_lab.learning.preferences import PreferenceDatabase
from cpnet_lab.learning.structure import Structure, draw_edges

__all__ = ["value_pair_subset", "unconditional_evidence", "conditional_subset",
           "conditional_evidence", "g1", "g2", "g3", "learn_structure_loop", "check_database"]

def check_database(db) -> PreferenceDatabase:
    """``db`` if it is a PreferenceDatabase with at least two comparisons, else LearningError."""
    if not isinstance(db, PreferenceDatabase):
        raise LearningError(f"expected a PreferenceDatabase, got {type(db).__name__}")
    if len(db) < 2:
        raise LearningError(f"learning needs at least two comparisons, the database has {len(db)}")
    return db


def _in_pair(b: int, w: int, pair, reading: str) -> bool:
    first, second = pair
    if reading == "ordered":
        return b == first and w == second
    return (b == first and w == second) or (b == second and w == first)


@fill_doc
def value_pair_subset(db: PreferenceDatabase, attribute: str, pair=(0, 1),
                      reading: str = "unordered") -> list[int]:
    """Definition 1: indices of the comparisons in ``O_{(Pm, P'm)}``.

    Parameters
    ----------
    %(pair_args)s

    Returns
    -------
    rows : list of int
        Row indices into ``db``.
    """
    m = db.index_of(attribute)
    return [k for k in range(len(db))
            if _in_pair(int(db.better[k, m]), int(db.worse[k, m]), pair, reading)]


@fill_doc
def unconditional_evidence(db: PreferenceDatabase, attribute: str, pair=(0, 1),
                           reading: str = "unordered") -> Fraction:
    """Definition 2: ``E((Pm, P'm), P) = |O_{Pm,P'm}| / |P|``, exactly.

    Parameters
    ----------
    %(pair_args)s

    Returns
    -------
    evidence : fractions.Fraction
        In [0, 1].
    """
    return Fraction(len(value_pair_subset(db, attribute, pair, reading)), len(db))


@fill_doc
def conditional_subset(db: PreferenceDatabase, attribute: str, pair, condition: str,
                       value: int, reading: str = "unordered") -> list[int]:
    """Definition 3: comparisons of ``O_{Pm,P'm}`` with ``condition = value`` on both sides.

    Parameters
    ----------
    %(subset)s

    Returns
    -------
    rows : list of int
        Indices into ``db``, the rows of :func:`value_pair_subset` whose two
        sides both have ``condition = value``.
    """
    n = db.index_of(condition)
    return [k for k in value_pair_subset(db, attribute, pair, reading)
            if db.better[k, n] == value and db.worse[k, n] == value]


@fill_doc
def conditional_evidence(db: PreferenceDatabase, attribute: str, pair, condition: str,
                         value: int, reading: str = "unordered") -> Fraction | None:
    """Definition 4: ``|E_{Pn=b|Pm}| / |∪_b' E_{Pn=b'|Pm}|``, exactly.

    Parameters
    ----------
    %(subset)s

    Returns
    -------
    evidence : fractions.Fraction or None
        In [0, 1]; None when the union is empty.
    """
    union = sum(len(conditional_subset(db, attribute, pair, condition, v, reading))
                for v in (0, 1))
    return ratio(len(conditional_subset(db, attribute, pair, condition, value, reading)), union)


@fill_doc
def g1(db: PreferenceDatabase, attribute: str, pair, condition: str, value: int,
       reading: str = "unordered") -> Fraction | None:
    """Alg. 2's ``g1 = max(N, 1 - N)`` on ``E_{condition=value|attribute}``, exactly.

    ``N`` is the share of those comparisons whose preferred outcome has
    ``attribute`` equal to the first value of ``pair``.

    Parameters
    ----------
    %(subset)s

    Returns
    -------
    g1 : fractions.Fraction or None
        In [1/2, 1]; None when the subset is empty.
    """
    subset = conditional_subset(db, attribute, pair, condition, value, reading)
    if not subset:
        return None
    m = db.index_of(attribute)
    wins = sum(1 for k in subset if db.better[k, m] == pair[0])
    return Fraction(max(wins, len(subset) - wins), len(subset))


@fill_doc
def g2(db: PreferenceDatabase, attribute: str, pair, condition: str,
       alpha2, reading: str = "unordered", strict: bool = True) -> Fraction | None:
    """Alg. 2's ``g2``: the largest ``g1`` over the factors (Definition 5).

    Parameters
    ----------
    %(db)s
    %(attribute)s
    %(pair)s
    %(condition)s
    alpha2 : threshold
        Factor threshold in [0, 1], read as in :func:`cpnet_lab.learning.learn`.
    %(reading)s
    %(strict)s

    Returns
    -------
    g2 : fractions.Fraction or None
        None when no value of ``condition`` is a factor with a comparison.
    """
    alpha2 = exact_threshold("alpha2", alpha2)
    scores = [g1(db, attribute, pair, condition, value, reading) for value in (0, 1)
              if exceeds(conditional_evidence(db, attribute, pair, condition, value, reading),
                         alpha2, strict)]
    scores = [s for s in scores if s is not None]   # a factor with no comparison (alpha2 = 0, >=)
    return max(scores, default=None)


@fill_doc
def g3(db: PreferenceDatabase, attribute: str, condition: str, alpha1, alpha2,
       reading: str = "unordered", strict: bool = True) -> Fraction | None:
    """Alg. 2's ``g3((Pm, Pn), P)``: the largest ``g2`` over the comparable value pairs.

    Parameters
    ----------
    %(db)s
    %(attribute)s
    %(condition)s
    %(alphas)s
    %(reading)s
    %(strict)s

    Returns
    -------
    g3 : fractions.Fraction or None
        None when no value pair is comparable with a factor.

    Examples
    --------
    >>> db = PreferenceDatabase.from_pairs([("001", "101"), ("010", "111"), ("100", "000"),
    ...                                     ("111", "100")], attributes=("A", "B", "C"))
    >>> g3(db, "A", "B", 0, 0.3), g3(db, "A", "B", 0, 0.5)
    (Fraction(1, 1), Fraction(1, 2))
    """
    alpha1 = exact_threshold("alpha1", alpha1)
    scores = [g2(db, attribute, pair, condition, alpha2, reading, strict)
              for pair in value_pairs(reading)
              if exceeds(unconditional_evidence(db, attribute, pair, reading), alpha1, strict)]
    return max((s for s in scores if s is not None), default=None)


@fill_doc
def learn_structure_loop(db: PreferenceDatabase, alpha1, alpha2,
                         options: LearningOptions | None = None, **overrides) -> Structure:
    """Alg. 2 as straightforward loops over Definitions 1-5 (the reference implementation).

    Parameters
    ----------
    %(learn_db)s

    Returns
    -------
    structure : Structure
        The same as :func:`cpnet_lab.learning.learn_structure`, which the
        tests check against this function.
    """
    check_database(db)
    alpha1 = exact_threshold("alpha1", alpha1)
    alpha2 = exact_threshold("alpha2", alpha2)
    opts = resolve_options(options, overrides)
    edge = alpha2 if opts.edge_threshold is None else opts.edge_threshold_exact
    names, reading, strict = db.attributes, opts.pair_reading, opts.strict
    n = len(names)
    pairs = value_pairs(reading)
    evidence = np.empty((n, len(pairs)), dtype=object)
    conditional = np.full((n, len(pairs), n, 2), None, dtype=object)
    g1s = np.full((n, len(pairs), n, 2), None, dtype=object)
    g3s = np.full((n, n), None, dtype=object)
    for m, pm in enumerate(names):
        for v, pair in enumerate(pairs):
            evidence[m, v] = unconditional_evidence(db, pm, pair, reading)
            for c, pn in enumerate(names):
                for b in (0, 1):
                    if c != m:
                        conditional[m, v, c, b] = conditional_evidence(db, pm, pair, pn, b, reading)
                        g1s[m, v, c, b] = g1(db, pm, pair, pn, b, reading)
        for c, pn in enumerate(names):
            if c != m:
                g3s[m, c] = g3(db, pm, pn, alpha1, alpha2, reading, strict)
    comparable = np.vectorize(lambda e: exceeds(e, alpha1, strict), otypes=[bool])(evidence)
    factor = np.vectorize(lambda e: exceeds(e, alpha2, strict), otypes=[bool])(conditional)
    passed = {(m, c): g3s[m, c] for m in range(n) for c in range(n)
              if exceeds(g3s[m, c], edge, strict)}
    candidates, edges, dropped = draw_edges(passed, opts, names)
    return Structure(names, alpha1, alpha2, edge, to_floats(g3s), to_floats(evidence), comparable,
                     to_floats(conditional), factor, to_floats(g1s), candidates, edges, dropped,
                     opts, g3s)
