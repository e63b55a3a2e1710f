"""Tables that show Definitions 1-5, Alg. 2 and Alg. 3 at work (notebooks 04 and 05).

Everything here *presents* what the learner computes; the only counting done
again is the per-comparison breakdown of one quantity
(:func:`comparisons_frame`, :func:`alg3_contributions`), which the notebooks
add up and compare with the package's counts.  None of it needs the paper's
published results (those comparisons live in :mod:`cpnet_lab.reproduction.compare`).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Mapping

from cpnet_lab.cpnet.draw import condition_text
from cpnet_lab.errors import LearningError
from cpnet_lab.learning._docs import fill_doc
from cpnet_lab.learning.alg3 import SUM_KEYS, learn_cpt, row_preference, topological_order
from cpnet_lab.learning.counts import EvidenceCounts, learn_structure
from cpnet_lab.learning.definitions import (conditional_evidence, conditional_subset, g1, g2, g3,
                                            unconditional_evidence, value_pair_subset)
from cpnet_lab.learning.exact import exceeds, ratio
from cpnet_lab.learning.learner import Learned, learn
from cpnet_lab.learning.options import LearningOptions, resolve_options
from cpnet_lab.learning.preferences import PreferenceDatabase

__all__ = ["SUM_COLUMNS", "comparisons_frame", "definitions_table", "alg3_contributions", "alg3_steps",
           "flagged_rows", "sweep_steps", "rule_comparison", "majority_rule_cases"]

#: Column names of the four Sums of Alg. 3's literal rule, in :data:`SUM_KEYS` order.
SUM_COLUMNS = ("Sum(Pi=0|T_g)", "Sum(Pi=1|T_g)", "Sum(Pi=0|T_b)", "Sum(Pi=1|T_b)")


def _pair_names(db: PreferenceDatabase) -> list:
    return list(db.labels) if db.labels is not None else db.pairs()


@fill_doc
def comparisons_frame(db: PreferenceDatabase, attribute: str, condition: str):
    """One row per comparison with what Definitions 1-3 and N of Alg. 2 look at.

    Parameters
    ----------
    %(db)s
    %(attribute)s
    %(condition)s

    Returns
    -------
    pandas.DataFrame
        Columns ``better``, ``worse`` (names when the database has labels,
        else digit strings), ``Pm: better``, ``Pm: worse``, ``Pn: better``,
        ``Pn: worse``, ``in O_Pm`` (Pm differs: Definition 1, unordered
        reading), ``E_Pn=0``, ``E_Pn=1`` (Pn = b on both sides: Definition 3)
        and ``Pm=0 wins`` (the comparison counts in N).

    Raises
    ------
    PreferenceError
        An attribute name the database does not have.
    """
    import pandas as pd

    m, n = db.index_of(attribute), db.index_of(condition)
    rows = []
    for k, name in enumerate(_pair_names(db)):
        bm, wm = int(db.better[k, m]), int(db.worse[k, m])
        bn, wn = int(db.better[k, n]), int(db.worse[k, n])
        rows.append({"better": name[0], "worse": name[1],
                     f"{attribute}: better": bm, f"{attribute}: worse": wm,
                     f"{condition}: better": bn, f"{condition}: worse": wn,
                     f"in O_{attribute}": bm != wm,
                     f"E_{condition}=0": bm != wm and bn == wn == 0,
                     f"E_{condition}=1": bm != wm and bn == wn == 1,
                     f"{attribute}=0 wins": bm != wm and bm == 0})
    frame = pd.DataFrame(rows)
    frame.index.name = "comparison"
    return frame


def _counted(counts: EvidenceCounts, m: int, n: int, b: int):
    """(|E_b|, E(Pn=b|Pm), g1) of the first value pair from the integer counts, exactly."""
    size = int(counts.subset[m, 0, n, b])
    wins = int(counts.first_wins[m, 0, n, b])
    union = int(counts.subset[m, 0, n].sum())
    return size, ratio(size, union), ratio(max(wins, size - wins), size)


@fill_doc
def definitions_table(db: PreferenceDatabase, attribute: str, condition: str, alpha1,
                      alpha2, options: LearningOptions | None = None, **overrides):
    """Definitions 1-5 and g1-g3 of one attribute pair, by the loop functions and by the counts.

    Parameters
    ----------
    %(db)s
    attribute, condition : str
        ``Pm`` and ``Pn`` of ``g3(Pm, Pn)``.
    %(alphas)s
    %(options)s
        ``pair_reading`` and ``strict`` matter here.

    Returns
    -------
    pandas.DataFrame
        Index: the quantity (``"|O_Pm|"``, ``"E(Pm)"``, ``"comparable"``, ...,
        ``"g3"``); columns ``definition`` (where in §3), ``loops`` (the literal
        functions of :mod:`cpnet_lab.learning.definitions`) and ``counts``
        (:class:`~cpnet_lab.learning.counts.EvidenceCounts` and
        :func:`~cpnet_lab.learning.counts.learn_structure`).  Ratios are exact
        fractions, None where undefined.  The first value pair of the reading,
        ``(0, 1)``, is shown.

    Examples
    --------
    >>> db = PreferenceDatabase.from_pairs([("001", "101"), ("010", "111"), ("100", "000"),
    ...                                     ("111", "100")], attributes=("A", "B", "C"))
    >>> table = definitions_table(db, "A", "B", 0, 0.3)
    >>> table.loc["E(B=0 | A)", ["loops", "counts"]].tolist()
    [Fraction(2, 3), Fraction(2, 3)]
    """
    import pandas as pd

    opts = resolve_options(options, overrides)
    reading, strict = opts.pair_reading, opts.strict
    m, n = db.index_of(attribute), db.index_of(condition)
    if m == n:
        raise LearningError(f"attribute and condition must differ, got {attribute!r} twice")
    pair = (0, 1)
    counts = EvidenceCounts(db, reading)
    structure = learn_structure(counts, alpha1, alpha2, opts)
    evidence = unconditional_evidence(db, attribute, pair, reading)
    rows = [
        ("|P|", "database size", len(db), counts.n_pairs),
        (f"|O_{attribute}|", "Definition 1", len(value_pair_subset(db, attribute, pair, reading)),
         int(counts.in_pair[m, 0])),
        (f"E({attribute})", "Definition 2", evidence,
         Fraction(int(counts.in_pair[m, 0]), counts.n_pairs)),
        (f"{attribute} comparable", f"Definition 2, E > α1 = {float(structure.alpha1):g}",
         exceeds(evidence, structure.alpha1, strict), bool(structure.comparable[m, 0])),
    ]
    factor_scores = []
    for b in (0, 1):
        size, e_counted, g1_counted = _counted(counts, m, n, b)
        e = conditional_evidence(db, attribute, pair, condition, b, reading)
        if structure.factor[m, 0, n, b] and g1_counted is not None:
            factor_scores.append(g1_counted)
        rows += [
            (f"|E_{condition}={b}|", "Definition 3",
             len(conditional_subset(db, attribute, pair, condition, b, reading)), size),
            (f"E({condition}={b} | {attribute})", "Definition 4", e, e_counted),
            (f"{condition}={b} is a factor", f"Definition 5, E > α2 = {float(structure.alpha2):g}",
             exceeds(e, structure.alpha2, strict), bool(structure.factor[m, 0, n, b])),
            (f"g1 on E_{condition}={b}", "Alg. 2, max(N, 1 - N)",
             g1(db, attribute, pair, condition, b, reading), g1_counted),
        ]
    rows += [
        ("g2", "Alg. 2, max g1 over factors",
         g2(db, attribute, pair, condition, structure.alpha2, reading, strict),
         max(factor_scores, default=None)),
        (f"g3({attribute}, {condition})", "Alg. 2, max g2 over comparable pairs",
         g3(db, attribute, condition, structure.alpha1, structure.alpha2, reading, strict),
         structure.g3_exact[m, n]),
    ]
    frame = pd.DataFrame(rows, columns=["quantity", "definition", "loops", "counts"])
    return frame.set_index("quantity")


@fill_doc
def alg3_contributions(db: PreferenceDatabase, variable: str, condition: Mapping[str, int],
                       cpt_condition: str = "own"):
    """Which comparisons add to the four Sums of Alg. 3's literal rule for one CPT row.

    Parameters
    ----------
    %(db)s
    variable : str
        ``Pi``.
    condition : mapping
        The row's parent values ``APa(Pi)``, ``{}`` for a root.
    cpt_condition : {"own", "both"}
        ``"own"``: each Sum counts the outcomes (T_g resp. T_b) whose own
        parent values match; ``"both"``: only comparisons whose two outcomes match.

    Returns
    -------
    pandas.DataFrame
        One row per comparison: ``better``, ``worse``, ``Pi: better``,
        ``Pi: worse``, ``better matches``, ``worse matches`` and the 0/1
        contributions :data:`SUM_COLUMNS`; their column sums are the counts
        ``sum_g0, sum_g1, sum_b0, sum_b1`` of :class:`~cpnet_lab.learning.alg3.CPTRow`.
    """
    import pandas as pd

    resolve_options(None, {"cpt_condition": cpt_condition})
    i = db.index_of(variable)
    idx = {p: db.index_of(p) for p in condition}
    rows = []
    for k, name in enumerate(_pair_names(db)):
        g_match = all(int(db.better[k, j]) == int(condition[p]) for p, j in idx.items())
        b_match = all(int(db.worse[k, j]) == int(condition[p]) for p, j in idx.items())
        if cpt_condition == "both":
            g_match = b_match = g_match and b_match
        gv, bv = int(db.better[k, i]), int(db.worse[k, i])
        sums = (g_match and gv == 0, g_match and gv == 1, b_match and bv == 0, b_match and bv == 1)
        rows.append({"better": name[0], "worse": name[1], f"{variable}: better": gv,
                     f"{variable}: worse": bv, "better matches": g_match,
                     "worse matches": b_match, **dict(zip(SUM_COLUMNS, map(int, sums)))})
    frame = pd.DataFrame(rows)
    frame.index.name = "comparison"
    return frame


@fill_doc
def alg3_steps(learned: Learned):
    """Every CPT row of Alg. 3 with the comparisons of its rule and the verdict.

    Parameters
    ----------
    %(learned)s

    Returns
    -------
    steps : pandas.DataFrame
        Literal rule: columns ``Variable``, ``Condition``, ``Sum(Pi=0|T_g)``,
        ``Sum(Pi=1|T_b)``, ``0 ≻ 1 test``, ``Sum(Pi=1|T_g)``, ``Sum(Pi=0|T_b)``,
        ``1 ≻ 0 test``, ``status``, ``Preference`` and ``printed`` (on the
        optimal sweep, as Table 2 prints).  Pairwise vote: ``wins0``,
        ``wins1`` instead of the sums and tests.
    """
    import pandas as pd

    rows = []
    for row in learned.cpt.rows:
        record = {"Variable": row.variable, "Condition": condition_text(row.condition)}
        c = row.counts
        if "sum_g0" in c:
            record.update({"Sum(Pi=0|T_g)": c["sum_g0"], "Sum(Pi=1|T_b)": c["sum_b1"],
                           "0 ≻ 1 test": c["sum_g0"] > c["sum_b1"],
                           "Sum(Pi=1|T_g)": c["sum_g1"], "Sum(Pi=0|T_b)": c["sum_b0"],
                           "1 ≻ 0 test": c["sum_g1"] > c["sum_b0"]})
        else:
            record.update(c)
        record.update({"status": row.status, "Preference": row.preference,
                       "printed": learned.on_optimal_sweep(row.condition)})
        rows.append(record)
    return pd.DataFrame(rows)


@fill_doc
def flagged_rows(learned: Learned):
    """The CPT rows Alg. 3 leaves undecided (tie, conflict, no evidence), with their counts.

    Parameters
    ----------
    %(learned)s

    Returns
    -------
    flagged : pandas.DataFrame
        Columns ``Variable``, ``Condition``, ``status`` and the rule's counts
        (``sum_g0, sum_g1, sum_b0, sum_b1`` or ``wins0, wins1``); empty (with
        the first three columns) when every row is decided.
    """
    import pandas as pd

    rows = [{"Variable": r.variable, "Condition": condition_text(r.condition), "status": r.status,
             **r.counts} for r in learned.cpt.flagged()]
    return pd.DataFrame(rows) if rows else pd.DataFrame(columns=["Variable", "Condition", "status"])


@fill_doc
def sweep_steps(learned: Learned):
    """The forward sweep that reaches the optimum, one attribute per step.

    Parameters
    ----------
    %(learned)s

    Returns
    -------
    sweep : pandas.DataFrame
        Columns ``step``, ``Variable``, ``parents' values`` (as chosen in the
        earlier steps), ``CPT row status``, ``value`` (None where the row
        needed is flagged) and ``outcome so far`` (``·`` = not yet chosen,
        ``?`` = undetermined).
    """
    import pandas as pd

    names = list(learned.structure.attributes)
    chosen: dict[str, int | None] = {}
    rows = []
    for step, name in enumerate(topological_order(learned.cpt.parents, names), start=1):
        ps = learned.cpt.parents.get(name, [])
        if any(chosen[p] is None for p in ps):
            value, status, condition = None, "parent undetermined", "?"
        else:
            assignment = {p: chosen[p] for p in ps}
            row = learned.cpt.lookup(name, assignment)
            value, status, condition = row.preferred, row.status, condition_text(assignment)
        chosen[name] = value
        so_far = "".join("·" if a not in chosen else "?" if chosen[a] is None else str(chosen[a])
                         for a in names)
        rows.append({"step": step, "Variable": name, "parents' values": condition,
                     "CPT row status": status, "value": value, "outcome so far": so_far})
    return pd.DataFrame(rows)


@fill_doc
def rule_comparison(db: PreferenceDatabase, alpha1, alpha2,
                    options: LearningOptions | None = None, **overrides):
    """The literal Alg. 3 and the pairwise vote on the same structure, row by row.

    Parameters
    ----------
    %(db)s
    %(alphas)s
    %(options)s
        ``cpt_rule`` is set by the comparison.

    Returns
    -------
    summary : dict
        ``{"literal": optimum, "pairwise_vote": optimum}``.
    rows : pandas.DataFrame
        ``Variable``, ``Condition``, ``literal``, ``literal status``,
        ``pairwise_vote``, ``vote status``, ``wins0``, ``wins1``, ``printed``
        (on the literal rule's sweep) and ``agree``.
    """
    import pandas as pd

    literal = learn(db, alpha1, alpha2, options, **{**overrides, "cpt_rule": "literal"})
    vote = learn(db, alpha1, alpha2, options, **{**overrides, "cpt_rule": "pairwise_vote"})
    rows = [{"Variable": a.variable, "Condition": condition_text(a.condition),
             "literal": a.preferred, "literal status": a.status,
             "pairwise_vote": b.preferred, "vote status": b.status,
             "wins0": b.counts["wins0"], "wins1": b.counts["wins1"],
             "printed": literal.on_optimal_sweep(a.condition), "agree": a.preferred == b.preferred}
            for a, b in zip(literal.cpt.rows, vote.cpt.rows)]
    frame = pd.DataFrame(rows).astype({"literal": "Int64", "pairwise_vote": "Int64"})
    return {"literal": literal.optimum_string, "pairwise_vote": vote.optimum_string}, frame


@fill_doc
def majority_rule_cases(db: PreferenceDatabase, learned: Learned):
    """CPT rows whose values split identically between the better and the worse outcomes.

    For such a row ``Sum(Pi=v|T_g) = Sum(Pi=v|T_b)`` for both values ``v``:
    the attribute's value is distributed the same among the preferred and the
    less-preferred outcomes, so the comparisons say nothing about which value
    the subject prefers.  The literal rule's tests then reduce to
    ``Sum(Pi=1|T_g) > Sum(Pi=0|T_g)``: the row gets the value that is simply
    more frequent (a majority rule), and a tie only when both values are
    equally frequent.

    Parameters
    ----------
    %(db)s
        The database ``learned`` was learned from.
    %(learned)s
        Learned with the literal rule (``cpt_rule="literal"``).

    Returns
    -------
    pandas.DataFrame
        One row per such CPT row: ``Variable``, ``Condition``, the four sums
        ``sum_g0, sum_g1, sum_b0, sum_b1``, ``Preference`` (the literal
        verdict), ``printed`` (Table 2 prints it), ``wins0``, ``wins1`` and
        ``vote`` (the pairwise vote's verdict on the same row).  Empty (with
        these columns) when there is none.

    Raises
    ------
    LearningError
        ``learned`` was not learned with the literal rule.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["110", "000", "010", "100", "011"])
    >>> cases = majority_rule_cases(db, learn(db, 1, 1))
    >>> cases[["Variable", "sum_g0", "sum_g1", "sum_b0", "sum_b1", "Preference", "vote"]].values.tolist()
    [['P2', 4, 6, 4, 6, 'P2 = 1 ≻ P2 = 0', '(tie)']]
    """
    import pandas as pd

    if learned.cpt.options.cpt_rule != "literal":
        raise LearningError("majority_rule_cases needs a result learned with cpt_rule='literal', "
                            f"got {learned.cpt.options.cpt_rule!r}")
    vote = learn_cpt(db, learned.cpt.parents, learned.cpt.options, cpt_rule="pairwise_vote")
    columns = ["Variable", "Condition", *SUM_KEYS, "Preference", "printed", "wins0", "wins1",
               "vote"]
    rows = []
    for row in learned.cpt.rows:
        c = row.counts
        if c["sum_g0"] != c["sum_b0"] or c["sum_g1"] != c["sum_b1"] or not sum(c.values()):
            continue
        other = vote.lookup(row.variable, row.condition)
        rows.append({"Variable": row.variable, "Condition": condition_text(row.condition),
                     **{k: c[k] for k in SUM_KEYS}, "Preference": row.preference,
                     "printed": learned.on_optimal_sweep(row.condition), **other.counts,
                     "vote": row_preference(row.variable, other.preferred, other.status)})
    return pd.DataFrame(rows, columns=columns)
