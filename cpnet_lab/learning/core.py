"""CP-net learning from a preference database: §3, Definitions 1-5, Alg. 2 and Alg. 3.

The paper transcribes its Definitions 1-5 and the scores g1, g2, g3 of Alg. 2
from de Amo et al. (ref. [31] and the CPrefMiner papers of the same group).
For binary attributes they read, with ``P`` the database of comparisons
``(o, o')`` (``o`` preferred):

1. ``O_{Pm}`` -- the comparisons in which ``Pm`` takes the two different values
   (one on each side);
2. unconditional evidence ``E(Pm) = |O_{Pm}| / |P|``; ``Pm`` is *comparable*
   if ``E(Pm) > alpha1``;
3. ``E_{Pn=b|Pm}`` -- the comparisons of ``O_{Pm}`` in which ``Pn = b`` on both
   sides;
4. conditional evidence ``E(Pn=b|Pm) = |E_{Pn=b|Pm}| / |E_{Pn=0|Pm} ∪ E_{Pn=1|Pm}|``;
5. ``b`` is a *factor* of ``Pm`` if ``E(Pn=b|Pm) > alpha2``;

and Alg. 2 scores ``g1 = max(N, 1 - N)`` with ``N`` the share of the
comparisons of ``E_{Pn=b|Pm}`` won by the outcome with ``Pm = 0``,
``g2 = max`` of ``g1`` over the factors, ``g3(Pm, Pn) = max`` of ``g2`` over
the comparable value pairs, then draws the dependencies with
``g3 > alpha2`` in decreasing ``g3`` order, removing the lower-``g3`` edge of
any cycle.  Alg. 3 fills the CPTs.

Every point the text leaves open is an option of :class:`LearningOptions`
with the paper-faithful default, and recorded in :data:`ERRATA`.

Two implementations of Alg. 2 live here: the literal loops over the
definitions (:func:`learn_structure_loop`, the oracle the tests check
against) and :class:`EvidenceCounts` + :func:`learn_structure`, which compute
the alpha-independent counts once per database so that each (alpha1, alpha2)
costs a few array operations (the alpha explorer, the phase map).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field, replace
from typing import Sequence

import networkx as nx
import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import LearningError, PreferenceError
from cpnet_lab.learning.preferences import PreferenceDatabase, outcome_string

__all__ = [
    "LearningOptions",
    "EvidenceCounts",
    "Structure",
    "CPTRow",
    "CPTResult",
    "Learned",
    "value_pairs",
    "value_pair_subset",
    "unconditional_evidence",
    "conditional_subset",
    "conditional_evidence",
    "g1",
    "g2",
    "g3",
    "learn_structure_loop",
    "learn_structure",
    "learn_cpt",
    "optimal_sweep",
    "learn",
    "learn_cpnet",
    "build_cpnet",
    "table2",
    "alpha_phase_map",
    "alpha_phase_map_loop",
    "structure_label",
    "ERRATA",
]

ERRATA = (
    Erratum(
        key="learning-def1-unordered-pair",
        where="§3 Definition 1",
        kind="interpretation",
        paper="O_{Pm,P'm} is 'the subset of pairs (Pm, P'm) ∈ P'.",
        ours="Default pair_reading='unordered': O_{Pm} holds every comparison in which Pm takes "
             "the two values, one on each side, whichever side wins (de Amo et al.'s S_{a,a'}). "
             "Option 'ordered': only the comparisons whose preferred outcome has the first value.",
        why="With the ordered reading every comparison in O has the same winner value, so N of "
            "Alg. 2 is 0 or 1 and g1 = 1 always: the score would carry no information. The "
            "unordered reading is the one of ref. [31]/CPrefMiner, where N measures how often the "
            "first value wins.",
    ),
    Erratum(
        key="learning-def3-both-sides",
        where="§3 Definition 3",
        kind="interpretation",
        paper="'For each Pn ∈ dom(Pn), E_{Pn|(Pm,P'm)} is described as the subset of O_{Pm,P'm}' "
              "(which subset is not said).",
        ours="E_{Pn=b|Pm} is the subset of O_{Pm} in which attribute Pn takes the value b in both "
             "outcomes of the comparison (Pn is a ceteris-paribus context).",
        why="This is ref. [31]'s definition (t[B] = t'[B] = b); the union over b in Definition 4's "
            "denominator is then the comparisons of O_{Pm} where Pn agrees.",
    ),
    Erratum(
        key="learning-def5-factor-symbol",
        where="§3 Definition 5",
        kind="erratum",
        paper="'v is a factor for (Pm, P'm) being comparable if E(Pn|(Pm,P'm)) > α2' (v is not "
              "defined).",
        ours="The value b of Pn is a factor of Pm when E(Pn=b|Pm) > α2 (Definition 4).",
        why="v stands for the value of Pn named in the evidence (ref. [31] calls it a 'cause').",
    ),
    Erratum(
        key="learning-alg2-N-value",
        where="Alg. 2, N",
        kind="interpretation",
        paper="N counts o > o' with o[Pm] = P'm (the second value).",
        ours="N counts the comparisons won by the outcome with Pm = 0 (the first value of the "
             "unordered pair (0, 1)).",
        why="g1 = max(N, 1 - N) is the same whichever value N counts, so the choice does not "
            "change any result; we count the first value as ref. [31] does.",
    ),
    Erratum(
        key="learning-alg2-edge-direction",
        where="Alg. 2, 'Draw the dependencies'",
        kind="interpretation",
        paper="The dependency of g3(Pm, Pn) is drawn without saying which attribute is the parent.",
        ours="Default direction='condition_is_parent': g3(Pm, Pn) > threshold draws Pn -> Pm (Pn "
             "is the context whose value conditions the preference over Pm). Option "
             "'varying_is_parent' draws Pm -> Pn.",
        why="In g3(Pm, Pn) the preference over Pm is measured with Pn fixed, which is what a "
            "parent is in a CP-net (the CPT of Pm is indexed by Pn).",
    ),
    Erratum(
        key="learning-alg2-strict",
        where="§3 Definitions 2 and 5, Alg. 2",
        kind="interpretation",
        paper="All three tests are strict: E > α1, E > α2, g3 > α2.",
        ours="Default strict=True; strict=False uses >= for all three.",
        why="Literal reading; the option shows which published structures sit on a threshold.",
    ),
    Erratum(
        key="learning-alg2-alpha2-double-role",
        where="Alg. 2, 'If g3(Pm, Pn) > α2'",
        kind="interpretation",
        paper="α2 is both the factor threshold of Definition 5 and the edge threshold of Alg. 2.",
        ours="Option edge_threshold, default None = α2 (the paper's double role).",
        why="Keeps the literal algorithm as default and lets a reader separate the two roles.",
    ),
    Erratum(
        key="learning-alg2-ties",
        where="Alg. 2, 'Order the g3(Pm, Pn) in decreasing order'",
        kind="reconstruction",
        paper="The order of equal g3 values is not given.",
        ours="Equal g3 values are processed in attribute order of (child, parent) "
             "(tie_break='attribute_order'); 'reverse_attribute_order' is the option.",
        why="The order decides which edge of a cycle of equal-g3 edges survives; it must be "
            "deterministic.",
    ),
    Erratum(
        key="learning-alg2-cycles",
        where="Alg. 2, 'Remove the edge with lower g3 in the cycle'",
        kind="interpretation",
        paper="If an edge creates a cycle, remove the edge with lower g3 in the cycle.",
        ours="Edges are added in decreasing g3 order; when one closes a cycle, the edge of the "
             "cycle with the lowest g3 is removed, the most recently added on ties (so, with the "
             "decreasing order, always the new edge). cycles='error' raises instead.",
        why="Literal; the removed edges are reported in the diagnostics.",
    ),
    Erratum(
        key="learning-alg3-sums",
        where="Alg. 3, Sum(Pi = 0 | T_gi) > Sum(Pi = 1 | T_bi)",
        kind="interpretation",
        paper="For j from 1 to |O_g|: if Sum(Pi=0|T_g) > Sum(Pi=1|T_b) then 0 > 1; if "
              "Sum(Pi=1|T_g) > Sum(Pi=0|T_b) then 1 > 0.",
        ours="cpt_rule='literal' (default): the sums run over all comparisons j; Sum(Pi=v|T_g) "
             "counts preferred outcomes with Pi = v, Sum(Pi=v|T_b) less-preferred ones. If both "
             "tests hold the row is flagged 'conflict', if neither it is 'tie' (or 'no evidence' "
             "when no comparison matches): flagged rows are left out of the CPT, never filled. "
             "cpt_rule='pairwise_vote' is the option: the majority of the winners' values over "
             "the comparisons where Pi differs and the parents agree with the row.",
        why="The literal sums also count comparisons in which Pi does not change; without "
            "parents, Sum(0|T_g) > Sum(1|T_b) holds exactly when more comparisons have Pi = 0 on "
            "both sides than Pi = 1 on both sides. The option is the usual ceteris-paribus vote.",
    ),
    Erratum(
        key="learning-alg3-parent-condition",
        where="Alg. 3, Sum(Pi = 0 | T_gi && APa(Pi))",
        kind="interpretation",
        paper="The sums are restricted by '&& APa(Pi)', the parents' values of the row.",
        ours="cpt_condition='own' (default): each sum counts the outcomes (T_g resp. T_b) whose "
             "own parent values equal the row's. Option 'both': only comparisons whose two "
             "outcomes both match the row.",
        why="'Sum(Pi=0 | T_gi && APa)' conditions the counted outcome T_gi itself.",
    ),
    Erratum(
        key="learning-table2-printed-rows",
        where="Alg. 3 ('when Pa(Pi) chooses better values as conditions') and Table 2",
        kind="interpretation",
        paper="Table 2 prints one row per attribute: the roots and, for each child, the row whose "
              "parents take their better values (P7 = P8 = P9 = 1 for P6, P6 = 1 for P1..P5).",
        ours="Alg. 3 is run for every parent assignment; table2() marks as printed the row whose "
             "parent values are those of the optimal (forward-sweep) outcome, and shows the "
             "others (with their flags) unprinted.",
        why="The better value of a parent is its preferred value given its own parents' better "
            "values, i.e. its value in the optimal outcome.",
    ),
)

_DIRECTIONS = ("condition_is_parent", "varying_is_parent")
_READINGS = ("unordered", "ordered")
_TIE_BREAKS = ("attribute_order", "reverse_attribute_order")
_CYCLES = ("drop_lowest", "error")
_CPT_RULES = ("literal", "pairwise_vote")
_CPT_CONDITIONS = ("own", "both")


@dataclass(frozen=True)
class LearningOptions:
    """The readings of §3 that the text leaves open (defaults: paper-faithful).

    Attributes
    ----------
    direction : {"condition_is_parent", "varying_is_parent"}
        Which attribute of ``g3(Pm, Pn)`` becomes the parent: ``Pn`` (default)
        or ``Pm``.
    strict : bool
        ``>`` (default) or ``>=`` in the alpha1, factor and edge tests.
    edge_threshold : float or None
        Threshold of ``g3`` for drawing an edge; None (default) means alpha2.
    pair_reading : {"unordered", "ordered"}
        Definition 1, see :data:`ERRATA`.
    tie_break : {"attribute_order", "reverse_attribute_order"}
        Processing order of equal ``g3`` values.
    cycles : {"drop_lowest", "error"}
        Remove the lowest-``g3`` edge of a cycle (default) or raise.
    cpt_rule : {"literal", "pairwise_vote"}
        Alg. 3 as printed (default) or the ceteris-paribus vote.
    cpt_condition : {"own", "both"}
        How the literal rule restricts to a parent assignment.
    """

    direction: str = "condition_is_parent"
    strict: bool = True
    edge_threshold: float | None = None
    pair_reading: str = "unordered"
    tie_break: str = "attribute_order"
    cycles: str = "drop_lowest"
    cpt_rule: str = "literal"
    cpt_condition: str = "own"

    def __post_init__(self):
        for name, allowed in (("direction", _DIRECTIONS), ("pair_reading", _READINGS),
                              ("tie_break", _TIE_BREAKS), ("cycles", _CYCLES),
                              ("cpt_rule", _CPT_RULES), ("cpt_condition", _CPT_CONDITIONS)):
            value = getattr(self, name)
            if value not in allowed:
                raise LearningError(f"option {name}={value!r} is not one of {allowed}")
        if not isinstance(self.strict, (bool, np.bool_)):
            raise LearningError(f"option strict must be True or False, got {self.strict!r}")
        if self.edge_threshold is not None:
            _check_alpha("edge_threshold", self.edge_threshold)


def _options(options: LearningOptions | None, overrides: dict) -> LearningOptions:
    base = options if options is not None else LearningOptions()
    if not isinstance(base, LearningOptions):
        raise LearningError(f"options must be a LearningOptions, got {type(base).__name__}")
    unknown = set(overrides) - set(LearningOptions.__dataclass_fields__)
    if unknown:
        raise LearningError(f"unknown learning option(s) {sorted(unknown)}; choose from "
                            f"{sorted(LearningOptions.__dataclass_fields__)}")
    return replace(base, **overrides) if overrides else base


def _check_alpha(name: str, value) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise LearningError(f"{name} must be a number in [0, 1], got {value!r}") from None
    if isinstance(value, bool) or not np.isfinite(number) or not 0.0 <= number <= 1.0:
        raise LearningError(f"{name} must be a number in [0, 1], got {value!r}")
    return number


def _check_db(db) -> PreferenceDatabase:
    if not isinstance(db, PreferenceDatabase):
        raise LearningError(f"expected a PreferenceDatabase, got {type(db).__name__}")
    if len(db) < 2:
        raise LearningError(f"learning needs at least two comparisons, the database has {len(db)}")
    return db


def _greater(a, b, strict: bool):
    return a > b if strict else a >= b


# --------------------------------------------------------------------------- definitions 1-5
def value_pairs(reading: str = "unordered") -> list[tuple[int, int]]:
    """The value pairs ``(Pm, P'm)`` of a binary attribute under a Definition-1 reading.

    ``"unordered"``: ``[(0, 1)]`` (one pair, either side may win);
    ``"ordered"``: ``[(0, 1), (1, 0)]``.

    Parameters
    ----------
    reading : {"unordered", "ordered"}
        Definition 1 reading (see :class:`LearningOptions`).

    Returns
    -------
    list of (int, int)
    """
    if reading not in _READINGS:
        raise LearningError(f"pair_reading={reading!r} is not one of {_READINGS}")
    return [(0, 1)] if reading == "unordered" else [(0, 1), (1, 0)]


def _in_pair(b: int, w: int, pair, reading: str) -> bool:
    first, second = pair
    if reading == "ordered":
        return b == first and w == second
    return (b == first and w == second) or (b == second and w == first)


def value_pair_subset(db: PreferenceDatabase, attribute: str, pair=(0, 1),
                      reading: str = "unordered") -> list[int]:
    """Definition 1: indices of the comparisons in ``O_{(Pm, P'm)}``.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``, e.g. ``"P6"``.
    pair : (int, int)
        The two values ``(Pm, P'm)``.
    reading : {"unordered", "ordered"}
        See :class:`LearningOptions`.

    Returns
    -------
    list of int
        Row indices into ``db``.
    """
    m = db.index_of(attribute)
    return [k for k in range(len(db))
            if _in_pair(int(db.better[k, m]), int(db.worse[k, m]), pair, reading)]


def unconditional_evidence(db: PreferenceDatabase, attribute: str, pair=(0, 1),
                           reading: str = "unordered") -> float:
    """Definition 2: ``E((Pm, P'm), P) = |O_{Pm,P'm}| / |P|`` (dimensionless, in [0, 1]).

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``, e.g. ``"P6"``.
    pair : (int, int)
        The two values ``(Pm, P'm)``.
    reading : {"unordered", "ordered"}
        Definition 1 reading (see :class:`LearningOptions`).

    Returns
    -------
    float
    """
    return len(value_pair_subset(db, attribute, pair, reading)) / len(db)


def conditional_subset(db: PreferenceDatabase, attribute: str, pair, condition: str,
                       value: int, reading: str = "unordered") -> list[int]:
    """Definition 3: comparisons of ``O_{Pm,P'm}`` with ``condition = value`` on both sides.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``, e.g. ``"P6"``.
    pair : (int, int)
        The two values ``(Pm, P'm)``.
    condition : str
        ``Pn``, the context attribute.
    value : int
        ``b``, the value of ``Pn`` (0 or 1).
    reading : {"unordered", "ordered"}
        Definition 1 reading (see :class:`LearningOptions`).

    Returns
    -------
    list of int
        Row indices into ``db``.
    """
    n = db.index_of(condition)
    return [k for k in value_pair_subset(db, attribute, pair, reading)
            if db.better[k, n] == value and db.worse[k, n] == value]


def conditional_evidence(db: PreferenceDatabase, attribute: str, pair, condition: str,
                         value: int, reading: str = "unordered") -> float:
    """Definition 4: ``|E_{Pn=b|Pm}| / |∪_b' E_{Pn=b'|Pm}|``; NaN when the union is empty.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``, e.g. ``"P6"``.
    pair : (int, int)
        The two values ``(Pm, P'm)``.
    condition : str
        ``Pn``, the context attribute.
    value : int
        ``b``, the value of ``Pn`` (0 or 1).
    reading : {"unordered", "ordered"}
        Definition 1 reading (see :class:`LearningOptions`).

    Returns
    -------
    float
        In [0, 1], or NaN.
    """
    union = sum(len(conditional_subset(db, attribute, pair, condition, v, reading))
                for v in (0, 1))
    if union == 0:
        return float("nan")
    return len(conditional_subset(db, attribute, pair, condition, value, reading)) / union


def g1(db: PreferenceDatabase, attribute: str, pair, condition: str, value: int,
       reading: str = "unordered") -> float:
    """Alg. 2's ``g1 = max(N, 1 - N)`` on ``E_{condition=value|attribute}``; NaN if empty.

    ``N`` is the share of those comparisons whose preferred outcome has
    ``attribute`` equal to the first value of ``pair``.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``, e.g. ``"P6"``.
    pair : (int, int)
        The two values ``(Pm, P'm)``.
    condition : str
        ``Pn``, the context attribute.
    value : int
        ``b``, the value of ``Pn`` (0 or 1).
    reading : {"unordered", "ordered"}
        Definition 1 reading (see :class:`LearningOptions`).

    Returns
    -------
    float
        In [0.5, 1], or NaN.
    """
    subset = conditional_subset(db, attribute, pair, condition, value, reading)
    if not subset:
        return float("nan")
    m = db.index_of(attribute)
    wins = sum(1 for k in subset if db.better[k, m] == pair[0])
    share = wins / len(subset)
    return max(share, 1.0 - share)


def g2(db: PreferenceDatabase, attribute: str, pair, condition: str, alpha2: float,
       reading: str = "unordered", strict: bool = True) -> float:
    """Alg. 2's ``g2``: the largest ``g1`` over the factors (Definition 5); NaN if none.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``, e.g. ``"P6"``.
    pair : (int, int)
        The two values ``(Pm, P'm)``.
    condition : str
        ``Pn``, the context attribute.
    alpha2 : float
        Factor threshold in [0, 1].
    reading : {"unordered", "ordered"}
        Definition 1 reading (see :class:`LearningOptions`).
    strict : bool
        Strict (``>``) or non-strict (``>=``) threshold test.

    Returns
    -------
    float
        In [0.5, 1], or NaN.
    """
    best = float("nan")
    for value in (0, 1):
        evidence = conditional_evidence(db, attribute, pair, condition, value, reading)
        if np.isnan(evidence) or not _greater(evidence, alpha2, strict):
            continue
        score = g1(db, attribute, pair, condition, value, reading)
        if np.isnan(score):          # a factor with no comparison (alpha2 = 0, non-strict)
            continue
        if np.isnan(best) or score > best:
            best = score
    return best


def g3(db: PreferenceDatabase, attribute: str, condition: str, alpha1: float, alpha2: float,
       reading: str = "unordered", strict: bool = True) -> float:
    """Alg. 2's ``g3((Pm, Pn), P)``: the largest ``g2`` over comparable value pairs; NaN if none.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``.
    condition : str
        ``Pn``.
    alpha1, alpha2 : float
        Comparability and factor thresholds in [0, 1].
    reading : {"unordered", "ordered"}
        Definition 1 reading (see :class:`LearningOptions`).
    strict : bool
        Strict (``>``) or non-strict (``>=``) threshold tests.

    Returns
    -------
    float
        In [0.5, 1], or NaN.
    """
    best = float("nan")
    for pair in value_pairs(reading):
        if not _greater(unconditional_evidence(db, attribute, pair, reading), alpha1, strict):
            continue
        score = g2(db, attribute, pair, condition, alpha2, reading, strict)
        if not np.isnan(score) and (np.isnan(best) or score > best):
            best = score
    return best


# --------------------------------------------------------------------------- structure result
@dataclass
class Structure:
    """The result of Alg. 2 with the diagnostics a reader can inspect.

    Attributes
    ----------
    attributes : tuple of str
    alpha1, alpha2, edge_threshold : float
    g3 : numpy.ndarray, shape (n, n)
        ``g3[m, n] = g3(Pm, Pn)``; NaN where ``Pm`` is not comparable, has no
        factor in ``Pn``, or ``m == n``.
    evidence : numpy.ndarray, shape (n, V)
        Unconditional evidence of each value pair (V = 1 unordered, 2 ordered).
    comparable : numpy.ndarray of bool, shape (n, V)
    conditional : numpy.ndarray, shape (n, V, n, 2)
        ``E(Pn = b | Pm)``, NaN where undefined.
    factor : numpy.ndarray of bool, shape (n, V, n, 2)
    g1 : numpy.ndarray, shape (n, V, n, 2)
    candidates : list of (parent, child, g3)
        Dependencies above the edge threshold in processing order.
    edges : list of (parent, child)
        The kept edges, in the order they were added.
    dropped : list of dict
        One entry per edge removed for a cycle: ``parent``, ``child``, ``g3``
        and the ``cycle`` (list of attribute names).
    options : LearningOptions
    """

    attributes: tuple
    alpha1: float
    alpha2: float
    edge_threshold: float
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

    @property
    def parents(self) -> dict[str, list[str]]:
        """``{attribute: [parents in attribute order]}`` for every attribute."""
        index = {a: i for i, a in enumerate(self.attributes)}
        result = {a: [] for a in self.attributes}
        for parent, child in self.edges:
            result[child].append(parent)
        for child in result:
            result[child].sort(key=index.__getitem__)
        return result

    def g3_frame(self):
        """``g3`` as a DataFrame: rows ``Pm`` (the attribute whose preference varies),
        columns ``Pn`` (the condition).

        Returns
        -------
        pandas.DataFrame
            Shape (n_attributes, n_attributes); NaN where g3 is undefined.
        """
        import pandas as pd

        frame = pd.DataFrame(self.g3, index=list(self.attributes), columns=list(self.attributes))
        frame.index.name = "Pm"
        frame.columns.name = "Pn"
        return frame

    def factors_frame(self):
        """One row per (Pm, value pair, Pn, b): evidence, factor flag and g1.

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
        """A short text naming the structure, e.g. ``"P7,P8,P9->P6; P6->P1,P2"``.

        Returns
        -------
        str
        """
        return structure_label(self.parents)


def structure_label(parents: dict[str, Sequence[str]]) -> str:
    """Name a structure by its parent sets: ``"P6<-P7,P8,P9; P1<-P6"``; ``"(no edge)"`` if empty.

    Parameters
    ----------
    parents : dict
        ``{attribute: [parents]}``.

    Returns
    -------
    str
    """
    parts = [f"{child}<-{','.join(ps)}" for child, ps in parents.items() if ps]
    return "; ".join(parts) if parts else "(no edge)"


def _orient(m: int, n: int, direction: str) -> tuple[int, int]:
    """(parent, child) of the dependency g3(Pm, Pn)."""
    return (n, m) if direction == "condition_is_parent" else (m, n)


def _reaches(adjacency: dict[int, set], start: int, goal: int) -> list[int] | None:
    """A path start -> ... -> goal in the directed graph, or None."""
    stack = [(start, [start])]
    seen = {start}
    while stack:
        node, path = stack.pop()
        if node == goal:
            return path
        for nxt in sorted(adjacency[node], reverse=True):
            if nxt not in seen:
                seen.add(nxt)
                stack.append((nxt, path + [nxt]))
    return None


def _draw_edges(g3: np.ndarray, threshold: float, options: LearningOptions, attributes):
    """Alg. 2's second loop: order, threshold, add, break cycles."""
    n = g3.shape[0]
    ms, ns = np.nonzero(_greater(np.nan_to_num(g3, nan=-1.0), threshold, options.strict))
    keys = [(m, c) for m, c in zip(ms.tolist(), ns.tolist()) if m != c]
    sign = 1 if options.tie_break == "attribute_order" else -1
    keys.sort(key=lambda mc: (-g3[mc], sign * mc[0], sign * mc[1]))
    adjacency: dict[int, set] = {i: set() for i in range(n)}
    added: list[tuple[int, int]] = []
    score: dict[tuple[int, int], float] = {}
    position: dict[tuple[int, int], int] = {}
    candidates, dropped = [], []
    for step, (m, c) in enumerate(keys):
        parent, child = _orient(m, c, options.direction)
        value = float(g3[m, c])
        candidates.append((attributes[parent], attributes[child], value))
        if (parent, child) in score:        # the same edge from both readings cannot happen
            continue
        adjacency[parent].add(child)
        added.append((parent, child))
        score[(parent, child)] = value
        position[(parent, child)] = step
        while True:
            path = _reaches(adjacency, child, parent)
            if path is None:
                break
            cycle_edges = list(zip(path, path[1:])) + [(parent, child)]
            if options.cycles == "error":
                names = " -> ".join(attributes[i] for i in path + [child])
                raise LearningError(f"edge {attributes[parent]} -> {attributes[child]} "
                                    f"(g3 = {value:.4g}) closes the cycle {names}")
            victim = min(cycle_edges, key=lambda e: (score[e], -position[e]))
            adjacency[victim[0]].discard(victim[1])
            added.remove(victim)
            dropped.append({"parent": attributes[victim[0]], "child": attributes[victim[1]],
                            "g3": score.pop(victim),
                            "cycle": [attributes[i] for i in path + [child]]})
            position.pop(victim)
            if victim == (parent, child):
                break
    edges = [(attributes[p], attributes[c]) for p, c in added]
    return candidates, edges, dropped


def learn_structure_loop(db: PreferenceDatabase, alpha1: float, alpha2: float,
                         options: LearningOptions | None = None, **overrides) -> Structure:
    """Alg. 2 as straightforward loops over Definitions 1-5 (the reference implementation).

    Parameters
    ----------
    db : PreferenceDatabase
        At least two comparisons.
    alpha1, alpha2 : float
        Thresholds in [0, 1] of Definitions 2 and 5.
    options : LearningOptions, optional
    **overrides
        Fields of :class:`LearningOptions`.

    Returns
    -------
    Structure
    """
    _check_db(db)
    alpha1 = _check_alpha("alpha1", alpha1)
    alpha2 = _check_alpha("alpha2", alpha2)
    opts = _options(options, overrides)
    threshold = alpha2 if opts.edge_threshold is None else float(opts.edge_threshold)
    names = db.attributes
    n = len(names)
    pairs = value_pairs(opts.pair_reading)
    V = len(pairs)
    evidence = np.zeros((n, V))
    comparable = np.zeros((n, V), dtype=bool)
    conditional = np.full((n, V, n, 2), np.nan)
    factor = np.zeros((n, V, n, 2), dtype=bool)
    g1s = np.full((n, V, n, 2), np.nan)
    g3s = np.full((n, n), np.nan)
    for m, pm in enumerate(names):
        for v, pair in enumerate(pairs):
            evidence[m, v] = unconditional_evidence(db, pm, pair, opts.pair_reading)
            comparable[m, v] = _greater(evidence[m, v], alpha1, opts.strict)
            for c, pn in enumerate(names):
                if c == m:
                    continue
                for b in (0, 1):
                    e = conditional_evidence(db, pm, pair, pn, b, opts.pair_reading)
                    conditional[m, v, c, b] = e
                    factor[m, v, c, b] = (not np.isnan(e)) and _greater(e, alpha2, opts.strict)
                    g1s[m, v, c, b] = g1(db, pm, pair, pn, b, opts.pair_reading)
        for c, pn in enumerate(names):
            if c != m:
                g3s[m, c] = g3(db, pm, pn, alpha1, alpha2, opts.pair_reading, opts.strict)
    candidates, edges, dropped = _draw_edges(g3s, threshold, opts, names)
    return Structure(names, alpha1, alpha2, threshold, g3s, evidence, comparable, conditional,
                     factor, g1s, candidates, edges, dropped, opts)


# --------------------------------------------------------------------------- fast counts
def _bitsets(mask: np.ndarray) -> np.ndarray:
    """Columns of a (comparisons, attributes) bool array as bit sets: (attributes, words) uint64."""
    bits = np.packbits(np.ascontiguousarray(mask.T), axis=1)          # (attributes, bytes)
    pad = (-bits.shape[1]) % 8
    if pad:
        bits = np.concatenate([bits, np.zeros((bits.shape[0], pad), dtype=np.uint8)], axis=1)
    return np.ascontiguousarray(bits).view(np.uint64)


def _popcount_products(rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """``counts[m, n] = |rows[m] ∩ columns[n]|`` of two bit-set arrays, shape (n, n) int64.

    The integer equivalent of ``A.T @ B`` for 0/1 matrices, by AND + popcount
    (exact; no floating-point BLAS).  Chunked over ``m`` to bound memory.
    """
    n_rows, words = rows.shape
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
    in_pair : numpy.ndarray, shape (n, V)
        ``|O_{Pm, pair v}|``.
    subset : numpy.ndarray, shape (n, V, n, 2)
        ``|E_{Pn=b|Pm, pair v}|``.
    first_wins : numpy.ndarray, shape (n, V, n, 2)
        How many of those comparisons the outcome with the pair's first value wins.

    Notes
    -----
    Each indicator column over the comparisons (``Pm`` in the value pair,
    first value won, ``Pn = b`` on both sides) is packed into a bit set of
    64 comparisons per word; every count is the popcount of an AND of two
    bit sets, for all ``(Pm, Pn)`` at once (:func:`_popcount_products`).  No
    Python loop over comparisons and no floating-point matrix product (the
    BLAS of the reference machine is slow), so 100,000 comparisons of 32
    attributes take a few tens of milliseconds.
    """

    def __init__(self, db: PreferenceDatabase, pair_reading: str = "unordered"):
        _check_db(db)
        if pair_reading not in _READINGS:
            raise LearningError(f"pair_reading={pair_reading!r} is not one of {_READINGS}")
        self.db = db
        self.pair_reading = pair_reading
        better = db.better
        worse = db.worse
        self.n_pairs = len(db)
        n = db.n_attributes
        pairs = value_pairs(pair_reading)
        V = len(pairs)
        # one bit per comparison, 64 comparisons per word: (n, words) uint64 bit sets
        agree = [_bitsets((better == b) & (worse == b)) for b in (0, 1)]
        differ = better != worse
        subset = np.empty((n, V, n, 2), dtype=np.int64)
        first_wins = np.empty((n, V, n, 2), dtype=np.int64)
        in_pair = np.empty((n, V), dtype=np.int64)
        for v, (first, second) in enumerate(pairs):
            if pair_reading == "ordered":
                member = (better == first) & (worse == second)
            else:
                member = differ
            first_won = member & (better == first)
            in_pair[:, v] = np.count_nonzero(member, axis=0)
            member_bits = _bitsets(member)
            first_bits = _bitsets(first_won)
            for b in (0, 1):
                # |O_{Pm} ∩ {Pn = b on both sides}| for every (Pm, Pn) at once
                subset[:, v, :, b] = _popcount_products(member_bits, agree[b])
                first_wins[:, v, :, b] = _popcount_products(first_bits, agree[b])
        self.in_pair = in_pair
        diagonal = np.arange(n)
        subset[diagonal, :, diagonal, :] = 0
        first_wins[diagonal, :, diagonal, :] = 0
        self.subset = subset
        self.first_wins = first_wins
        with np.errstate(invalid="ignore", divide="ignore"):
            union = subset.sum(axis=3, keepdims=True)
            self.conditional = np.where(union > 0, subset / np.where(union > 0, union, 1), np.nan)
            share = np.where(subset > 0, first_wins / np.where(subset > 0, subset, 1), np.nan)
            self.g1 = np.maximum(share, 1.0 - share)
        self.evidence = self.in_pair / self.n_pairs

    @property
    def attributes(self) -> tuple:
        """Attribute names of the counted database, in order."""
        return self.db.attributes


def learn_structure(source, alpha1: float, alpha2: float, options: LearningOptions | None = None,
                    **overrides) -> Structure:
    """Alg. 2 on precomputed counts (same result as :func:`learn_structure_loop`).

    Parameters
    ----------
    source : EvidenceCounts or PreferenceDatabase
        Counts are computed when a database is given.
    alpha1, alpha2 : float
        Thresholds in [0, 1].
    options, **overrides
        See :class:`LearningOptions`.

    Returns
    -------
    Structure
    """
    opts = _options(options, overrides)
    counts = _counts(source, opts)
    alpha1 = _check_alpha("alpha1", alpha1)
    alpha2 = _check_alpha("alpha2", alpha2)
    threshold = alpha2 if opts.edge_threshold is None else float(opts.edge_threshold)
    comparable = _greater(counts.evidence, alpha1, opts.strict)
    conditional = counts.conditional
    with np.errstate(invalid="ignore"):
        factor = _greater(conditional, alpha2, opts.strict) & ~np.isnan(conditional)
    g2 = np.where(factor & ~np.isnan(counts.g1), counts.g1, -np.inf).max(axis=3)             # (n, V, n)
    g2 = np.where(comparable[:, :, None], g2, -np.inf)
    g3s = g2.max(axis=1)
    g3s = np.where(np.isfinite(g3s), g3s, np.nan)
    np.fill_diagonal(g3s, np.nan)
    candidates, edges, dropped = _draw_edges(g3s, threshold, opts, counts.attributes)
    return Structure(counts.attributes, alpha1, alpha2, threshold, g3s, counts.evidence,
                     comparable, conditional, factor, counts.g1, candidates, edges, dropped, opts)


def _counts(source, opts: LearningOptions) -> EvidenceCounts:
    if isinstance(source, EvidenceCounts):
        if source.pair_reading != opts.pair_reading:
            raise LearningError(f"counts were computed with pair_reading={source.pair_reading!r}"
                                f" but the options ask for {opts.pair_reading!r}")
        return source
    if isinstance(source, PreferenceDatabase):
        return EvidenceCounts(source, opts.pair_reading)
    raise LearningError(f"expected a PreferenceDatabase or EvidenceCounts, got "
                        f"{type(source).__name__}")


# --------------------------------------------------------------------------- Alg. 3
@dataclass(frozen=True)
class CPTRow:
    """One row of a learned CPT with the evidence behind it.

    Attributes
    ----------
    variable : str
    condition : dict
        Parent values of the row, ``{}`` for a root.
    preferred : int or None
        The preferred value (``1`` for ``1 > 0``), None when flagged.
    status : str
        ``"ok"``, ``"tie"``, ``"conflict"`` or ``"no evidence"``.
    counts : dict
        The sums the rule compared: literal rule ``g0, g1, b0, b1``
        (Sum(Pi=v|T_g), Sum(Pi=v|T_b)); vote rule ``wins0, wins1``.
    """

    variable: str
    condition: dict
    preferred: int | None
    status: str
    counts: dict


@dataclass
class CPTResult:
    """All CPT rows learned by Alg. 3, in variable then parent-assignment order."""

    rows: list
    parents: dict
    options: LearningOptions

    def cpt(self) -> dict:
        """The CPTs in :class:`cpnet_lab.cpnet.network.CPNet` format, flagged rows left out.

        Returns
        -------
        dict
            ``{variable: [{"if": {...}, "prefer": [best, worst]}, ...]}``.
        """
        result: dict[str, list] = {}
        for row in self.rows:
            if row.preferred is None:
                continue
            result.setdefault(row.variable, []).append(
                {"if": dict(row.condition), "prefer": [row.preferred, 1 - row.preferred]})
        return result

    def flagged(self) -> list:
        """The rows with no preference (tie, conflict, no evidence).

        Returns
        -------
        list of CPTRow
        """
        return [row for row in self.rows if row.preferred is None]

    def lookup(self, variable: str, condition: dict) -> CPTRow:
        """The row of ``variable`` for the parent assignment ``condition``; LearningError if absent.

        Parameters
        ----------
        variable : str
        condition : dict
            ``{parent: value}`` for every parent of ``variable``.

        Returns
        -------
        CPTRow
        """
        for row in self.rows:
            if row.variable == variable and row.condition == condition:
                return row
        raise LearningError(f"no CPT row of {variable!r} for condition {condition}")


def _assignments(p: int) -> list[tuple[int, ...]]:
    return list(itertools.product((0, 1), repeat=p))


def learn_cpt(db: PreferenceDatabase, parents: dict[str, Sequence[str]],
              options: LearningOptions | None = None, **overrides) -> CPTResult:
    """Alg. 3: the CPT of every attribute given its parents.

    Parameters
    ----------
    db : PreferenceDatabase
    parents : dict
        ``{attribute: [parents]}``; attributes missing from it are roots.
    options, **overrides
        ``cpt_rule`` and ``cpt_condition`` of :class:`LearningOptions`.

    Returns
    -------
    CPTResult
        One row per attribute and parent assignment (``2**len(parents)`` rows),
        assignments in ``itertools.product`` order.

    Raises
    ------
    LearningError
        A parent or child name that is not an attribute of the database, or
        parent sets that form a cycle (the message names it).
    """
    _check_db(db)
    opts = _options(options, overrides)
    names = db.attributes
    for child, ps in parents.items():
        for name in [child, *ps]:
            if name not in names:
                raise LearningError(f"CPT attribute {name!r} is not an attribute of the "
                                    f"database {list(names)}")
    _check_no_cycle(parents)
    better = db.better
    worse = db.worse
    rows = []
    full_parents = {a: list(parents.get(a, [])) for a in names}
    for i, name in enumerate(names):
        ps = full_parents[name]
        idx = [names.index(p) for p in ps]
        p = len(idx)
        size = 1 << p
        # parent assignment of each side as an integer code (first parent = highest bit),
        # times 2 plus the side's own value: one integer bincount gives both value counts
        code_g = np.zeros(len(db), dtype=np.int64)
        code_b = np.zeros(len(db), dtype=np.int64)
        for j in idx:
            code_g = (code_g << 1) | better[:, j]
            code_b = (code_b << 1) | worse[:, j]
        gi = better[:, i]
        bi = worse[:, i]
        key_g = (code_g << 1) | gi
        key_b = (code_b << 1) | bi
        if opts.cpt_rule == "literal":
            if opts.cpt_condition == "both":
                same = code_g == code_b
                key_g, key_b = key_g[same], key_b[same]
            g = np.bincount(key_g, minlength=2 * size).reshape(size, 2).tolist()
            b = np.bincount(key_b, minlength=2 * size).reshape(size, 2).tolist()
            for code, assignment in enumerate(_assignments(p)):
                c = {"g0": g[code][0], "g1": g[code][1], "b0": b[code][0], "b1": b[code][1]}
                zero_first = c["g0"] > c["b1"]
                one_first = c["g1"] > c["b0"]
                if zero_first and one_first:
                    preferred, status = None, "conflict"
                elif zero_first:
                    preferred, status = 0, "ok"
                elif one_first:
                    preferred, status = 1, "ok"
                else:
                    preferred = None
                    status = "no evidence" if sum(c.values()) == 0 else "tie"
                rows.append(CPTRow(name, dict(zip(ps, assignment)), preferred, status, c))
        else:
            keep = (gi != bi) & (code_g == code_b)
            wins = np.bincount(key_g[keep], minlength=2 * size).reshape(size, 2).tolist()
            for code, assignment in enumerate(_assignments(p)):
                c = {"wins0": wins[code][0], "wins1": wins[code][1]}
                if c["wins0"] > c["wins1"]:
                    preferred, status = 0, "ok"
                elif c["wins1"] > c["wins0"]:
                    preferred, status = 1, "ok"
                else:
                    preferred = None
                    status = "no evidence" if c["wins0"] == 0 else "tie"
                rows.append(CPTRow(name, dict(zip(ps, assignment)), preferred, status, c))
    return CPTResult(rows, full_parents, opts)


def _check_no_cycle(parents) -> None:
    """Raise LearningError naming a cycle of the parent sets ``{child: [parents]}``."""
    graph = nx.DiGraph()
    graph.add_edges_from((p, child) for child, ps in parents.items() for p in ps)
    try:
        cycle = nx.find_cycle(graph)
    except nx.NetworkXNoCycle:
        return
    path = " -> ".join(u for u, _ in cycle) + f" -> {cycle[0][0]}"
    raise LearningError(f"learn_cpt: the parent sets contain the cycle {path} (parent -> child); "
                        f"a CP-net's CPTs need an acyclic dependency graph")


def _topological(parents: dict[str, list[str]], names: Sequence[str]) -> list[str]:
    order, placed = [], set()
    remaining = list(names)
    while remaining:
        progress = False
        for name in list(remaining):
            if all(p in placed for p in parents.get(name, [])):
                order.append(name)
                placed.add(name)
                remaining.remove(name)
                progress = True
        if not progress:
            raise LearningError(f"the parent sets contain a cycle among {remaining}")
    return order


def optimal_sweep(cpt: CPTResult, names: Sequence[str]) -> dict[str, int | None]:
    """The forward sweep of an acyclic CP-net: each attribute takes its preferred
    value given its parents' values, in topological order.

    Parameters
    ----------
    cpt : CPTResult
    names : sequence of str
        All attribute names (attributes without parents are roots).

    Returns
    -------
    dict
        ``{attribute: 0, 1 or None}``; None where the row needed is flagged
        (and below it, where a parent is None).
    """
    table = {(row.variable, tuple(sorted(row.condition.items()))): row for row in cpt.rows}
    values: dict[str, int | None] = {}
    for name in _topological(cpt.parents, names):
        ps = cpt.parents.get(name, [])
        if any(values[p] is None for p in ps):
            values[name] = None
            continue
        row = table[(name, tuple(sorted((p, values[p]) for p in ps)))]
        values[name] = row.preferred
    return {name: values[name] for name in names}


# --------------------------------------------------------------------------- full learner
@dataclass
class Learned:
    """Structure, CPTs and optimum for one (alpha1, alpha2): the alpha explorer's result.

    Attributes
    ----------
    structure : Structure
    cpt : CPTResult
    optimum : dict
        ``{attribute: 0/1/None}`` from :func:`optimal_sweep`.
    """

    structure: Structure
    cpt: CPTResult
    optimum: dict

    @property
    def parents(self) -> dict:
        """``{attribute: [parents]}`` of the learned structure."""
        return self.structure.parents

    @property
    def optimum_string(self) -> str:
        """The optimum as digits, ``?`` where undetermined (e.g. ``"000001111"``)."""
        return "".join("?" if v is None else str(v) for v in self.optimum.values())

    def on_optimal_sweep(self, condition: dict) -> bool:
        """Whether a CPT row with this parent assignment is used by the forward sweep to the optimum.

        These are the rows Table 2 prints (``learning-table2-printed-rows``).

        Parameters
        ----------
        condition : dict
            ``{parent: value}`` of a CPT row; ``{}`` for a root.

        Returns
        -------
        bool
        """
        return all(self.optimum.get(p) == v for p, v in condition.items())


def learn(source, alpha1: float, alpha2: float, options: LearningOptions | None = None,
          **overrides) -> Learned:
    """Alg. 2 + Alg. 3 + forward sweep, without building a CPNet (fast; pure).

    Parameters
    ----------
    source : EvidenceCounts or PreferenceDatabase
        Pass counts to reuse them across many (alpha1, alpha2).
    alpha1, alpha2 : float
        Thresholds in [0, 1].
    options, **overrides
        See :class:`LearningOptions`.

    Returns
    -------
    Learned
    """
    opts = _options(options, overrides)
    counts = _counts(source, opts)
    structure = learn_structure(counts, alpha1, alpha2, opts)
    cpt = learn_cpt(counts.db, structure.parents, opts)
    optimum = optimal_sweep(cpt, counts.attributes)
    return Learned(structure, cpt, optimum)


def build_cpnet(learned: Learned):
    """Wrap a :class:`Learned` result in a :class:`cpnet_lab.cpnet.network.CPNet`.

    The CPNet is built with ``incomplete=True`` when some CPT rows are
    flagged; ``net.diagnostics`` holds the :class:`Learned` result.

    Parameters
    ----------
    learned : Learned

    Returns
    -------
    cpnet_lab.cpnet.network.CPNet
    """
    from cpnet_lab.cpnet.network import CPNet

    names = learned.structure.attributes
    domains = {a: [0, 1] for a in names}
    parents = {a: list(ps) for a, ps in learned.parents.items()}
    cpt = learned.cpt.cpt()
    incomplete = bool(learned.cpt.flagged())
    net = CPNet(domains, parents, cpt, incomplete=incomplete)
    net.diagnostics = learned
    return net


def learn_cpnet(db: PreferenceDatabase, alpha1: float, alpha2: float,
                options: LearningOptions | None = None, **overrides):
    """Learn a CP-net from a preference database (Alg. 2 then Alg. 3).

    Parameters
    ----------
    db : PreferenceDatabase
        At least two comparisons.
    alpha1, alpha2 : float
        Thresholds in [0, 1] (Definitions 2 and 5, Alg. 2).
    options : LearningOptions, optional
    **overrides
        Fields of :class:`LearningOptions`, e.g. ``cpt_rule="pairwise_vote"``.

    Returns
    -------
    cpnet_lab.cpnet.network.CPNet
        With ``net.diagnostics`` the :class:`Learned` result (g3 matrix,
        comparable attributes, factors, dropped edges, CPT evidence and flags).

    Raises
    ------
    LearningError
        Alpha outside [0, 1] or NaN, fewer than two comparisons, unknown option.
    """
    _check_db(db)
    return build_cpnet(learn(db, alpha1, alpha2, options, **overrides))


def table2(learned: Learned):
    """Every learned CPT row in Table 2's layout, marking the rows Table 2 prints.

    Parameters
    ----------
    learned : Learned
        The result of :func:`learn`.

    Returns
    -------
    pandas.DataFrame
        Columns ``Variable``, ``Condition`` (``"/"`` for a root, else
        ``"P7 = 1 ∧ P8 = 1"``), ``Preference`` (``"P7 = 1 ≻ P7 = 0"``, or the
        flag in brackets), ``status``, ``printed`` (the row whose parent values
        are the optimum's) and the evidence counts.  Rows are ordered as in
        Table 2: roots first, then by topological order, printed rows first.
    """
    import pandas as pd

    names = learned.structure.attributes
    order = _topological(learned.cpt.parents, names)
    roots = [a for a in order if not learned.cpt.parents[a]]
    order = roots + [a for a in order if a not in roots]
    rank = {a: i for i, a in enumerate(order)}
    records = []
    for row in learned.cpt.rows:
        if row.condition:
            condition = " ∧ ".join(f"{p} = {v}" for p, v in row.condition.items())
        else:
            condition = "/"
        printed = learned.on_optimal_sweep(row.condition)
        if row.preferred is None:
            preference = f"({row.status})"
        else:
            preference = f"{row.variable} = {row.preferred} ≻ {row.variable} = {1 - row.preferred}"
        records.append({"Variable": row.variable, "Condition": condition,
                        "Preference": preference, "status": row.status, "printed": printed,
                        "evidence": ", ".join(f"{k}={v}" for k, v in row.counts.items()),
                        "_rank": rank[row.variable]})
    frame = pd.DataFrame(records)
    frame = frame.sort_values(["_rank", "printed"], ascending=[True, False], kind="stable")
    return frame.drop(columns="_rank").reset_index(drop=True)


def alpha_phase_map(source, alpha1_grid: Sequence[float], alpha2_grid: Sequence[float],
                    options: LearningOptions | None = None, **overrides):
    """Which structure Alg. 2 learns at each (alpha1, alpha2) of a grid.

    Parameters
    ----------
    source : EvidenceCounts or PreferenceDatabase
    alpha1_grid, alpha2_grid : sequence of float
        Values in [0, 1].

    Returns
    -------
    codes : numpy.ndarray of int, shape (len(alpha1_grid), len(alpha2_grid))
        Index into ``labels`` of the structure learned at each grid point.
    labels : list of str
        :func:`structure_label` of each distinct structure, in order of first
        appearance (row-major scan of the grid).

    Notes
    -----
    Same result as calling :func:`learn_structure` at every grid point
    (:func:`alpha_phase_map_loop`), but the ``g3`` matrices of the whole grid
    are computed as arrays, and the edge drawing of Alg. 2 (ordering,
    threshold, cycle breaking) runs once per distinct set of candidate
    dependencies with their ``g3`` values, in order of first appearance.
    """
    opts = _options(options, overrides)
    counts = _counts(source, opts)
    a1 = np.array([_check_alpha("alpha1", a) for a in alpha1_grid], dtype=float)
    a2 = np.array([_check_alpha("alpha2", a) for a in alpha2_grid], dtype=float)
    n = len(counts.attributes)
    codes = np.zeros((len(a1), len(a2)), dtype=np.int64)
    if not len(a1) or not len(a2):
        return codes, []
    conditional = counts.conditional                                  # (n, V, n, 2)
    valid = ~np.isnan(conditional) & ~np.isnan(counts.g1)
    with np.errstate(invalid="ignore"):
        factor = _greater(conditional[None], a2[:, None, None, None, None], opts.strict)
    factor &= valid[None]
    g2 = np.where(factor, counts.g1[None], -np.inf).max(axis=4)        # (A2, n, V, n)
    if opts.edge_threshold is None:
        threshold = a2[:, None, None]
    else:
        threshold = np.full((len(a2), 1, 1), float(opts.edge_threshold))
    off_diagonal = ~np.eye(n, dtype=bool)
    comparable = _greater(counts.evidence[None], a1[:, None, None], opts.strict)   # (A1, n, V)
    # distinct comparable sets over the alpha1 grid (few: at most n * V + 1)
    sets, set_of_row = np.unique(comparable.reshape(len(a1), -1), axis=0, return_inverse=True)
    keys = np.empty((len(a1), len(a2), n * n))
    for k, flat in enumerate(sets):
        mask = flat.reshape(n, -1)                                      # (n, V)
        g3s = np.where(mask[None, :, :, None], g2, -np.inf).max(axis=2)    # (A2, n, n)
        candidate = np.isfinite(g3s) & _greater(g3s, threshold, opts.strict) & off_diagonal
        keys[set_of_row.ravel() == k] = np.where(candidate, g3s, -1.0).reshape(len(a2), -1)
    flat_keys = keys.reshape(-1, n * n)
    unique, first, inverse = np.unique(flat_keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    labels: list[str] = []
    index: dict[str, int] = {}
    code_of_key = np.empty(len(unique), dtype=np.int64)
    for u in np.argsort(first, kind="stable"):
        g3s = unique[u].reshape(n, n)
        g3s = np.where(g3s >= 0.0, g3s, np.nan)
        # every candidate's g3 is > its threshold >= 0, so -0.5 keeps exactly the candidates
        _, edges, _ = _draw_edges(g3s, -0.5, opts, counts.attributes)
        parents = {a: [] for a in counts.attributes}
        order = {a: i for i, a in enumerate(counts.attributes)}
        for parent, child in edges:
            parents[child].append(parent)
        for child in parents:
            parents[child].sort(key=order.__getitem__)
        label = structure_label(parents)
        if label not in index:
            index[label] = len(labels)
            labels.append(label)
        code_of_key[u] = index[label]
    codes[...] = code_of_key[inverse].reshape(len(a1), len(a2))
    return codes, labels


def alpha_phase_map_loop(source, alpha1_grid: Sequence[float], alpha2_grid: Sequence[float],
                         options: LearningOptions | None = None, **overrides):
    """:func:`alpha_phase_map` by one :func:`learn_structure` call per grid point (the oracle).

    Parameters
    ----------
    source : EvidenceCounts or PreferenceDatabase
    alpha1_grid, alpha2_grid : sequence of float
    options, **overrides
        See :class:`LearningOptions`.

    Returns
    -------
    codes : numpy.ndarray of int, shape (len(alpha1_grid), len(alpha2_grid))
    labels : list of str
        As for :func:`alpha_phase_map`.
    """
    opts = _options(options, overrides)
    counts = _counts(source, opts)
    a1 = [_check_alpha("alpha1", a) for a in alpha1_grid]
    a2 = [_check_alpha("alpha2", a) for a in alpha2_grid]
    codes = np.zeros((len(a1), len(a2)), dtype=np.int64)
    labels: list[str] = []
    index: dict[str, int] = {}
    for i, x in enumerate(a1):
        for j, y in enumerate(a2):
            label = learn_structure(counts, x, y, opts).label()
            if label not in index:
                index[label] = len(labels)
                labels.append(label)
            codes[i, j] = index[label]
    return codes, labels
