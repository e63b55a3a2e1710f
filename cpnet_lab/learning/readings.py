"""The points of §3 (Definitions 1-5, Alg. 2, Alg. 3, Table 2) that the text leaves open or gets wrong.

Each reading is an option of :class:`cpnet_lab.learning.options.LearningOptions`
whose field declares the erratum key below; :mod:`cpnet_lab.errata` collects
this tuple with every other module's.
"""

from __future__ import annotations

from cpnet_lab.errata import Erratum

__all__ = ["ERRATA"]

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
        key="learning-exact-thresholds",
        where="§3 Definitions 2 and 5, Alg. 2 (E > α1, E > α2, g3 > α2)",
        kind="interpretation",
        paper="The evidences and g-scores are compared with α1 and α2; the number type is not said.",
        ours="Every evidence and score is a ratio of comparison counts and is compared exactly "
             "(fractions.Fraction); a float threshold means the decimal it prints as (0.7 is "
             "7/10), a Fraction may be passed for values such as 2/3. Strings and booleans are "
             "refused.",
        why="With floats, g1 = 1 - 1/3 = 0.6666666666666667 exceeds α2 = 2/3 = "
            "0.6666666666666666 while the equal ratio 2/3 does not, so the learned structure "
            "and the order of tied edges depended on rounding.",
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
             "counts preferred outcomes with Pi = v, Sum(Pi=v|T_b) less-preferred ones (CPTRow.counts "
             "keys sum_gv and sum_bv). If both "
             "tests hold the row is flagged 'conflict', if neither it is 'tie' (or 'no evidence' "
             "when no comparison matches): flagged rows are left out of the CPT, never filled. "
             "cpt_rule='pairwise_vote' is the option: the majority of the winners' values over "
             "the comparisons where Pi differs and the parents agree with the row.",
        why="The literal sums also count comparisons in which Pi does not change; without "
            "parents, Sum(0|T_g) > Sum(1|T_b) holds exactly when more comparisons have Pi = 0 on "
            "both sides than Pi = 1 on both sides. So a root whose values split identically "
            "between the preferred and the less-preferred outcomes (Sum(0|T_g) = Sum(0|T_b), "
            "Sum(1|T_g) = Sum(1|T_b)) still gets the majority value as preferred "
            "(learning.majority_rule_cases lists such rows). The option is the usual "
            "ceteris-paribus vote.",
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
