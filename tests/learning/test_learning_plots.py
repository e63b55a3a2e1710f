"""Tables and figures of notebooks 04 and 05: learning.explain, learning.plots, reproduction.compare."""


from fractions import Fraction

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from cpnet_lab import learning
from cpnet_lab.errors import LearningError, PreferenceError
from cpnet_lab.learning import PreferenceDatabase
from cpnet_lab.reproduction import compare, dataset
from cpnet_lab.reproduction import plots as reproduction_plots


HAND = PreferenceDatabase.from_pairs(
    [("001", "101"), ("010", "111"), ("100", "000"), ("111", "100")], attributes=("A", "B", "C"))


@pytest.fixture(scope="module")
def db():
    return dataset.database()


@pytest.fixture(scope="module")
def learned(db):
    return learning.learn(db, dataset.ALPHA1, dataset.ALPHA2)


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_structure_class():
    fig6 = dataset.FIG6_PARENTS
    assert compare.structure_class(fig6) == "Fig. 6"
    more = {**fig6, "P1": ["P5", "P6"]}
    assert compare.structure_class(more) == "Fig. 6 + extra edges"
    less = {**fig6, "P1": []}
    assert compare.structure_class(less) == "part of Fig. 6"
    assert compare.structure_class({a: [] for a in fig6}) == "no edge"
    assert compare.structure_class({"P1": ["P2"]}) == "other"
    assert compare.structure_class({"A": ["B"]}, target={"A": ["B"]}) == "Fig. 6"


def test_comparisons_frame_by_hand():
    frame = learning.comparisons_frame(HAND, "A", "B")
    assert len(frame) == 4
    assert frame["in O_A"].tolist() == [True, True, True, False]
    assert frame["E_B=0"].tolist() == [True, False, True, False]
    assert frame["E_B=1"].tolist() == [False, True, False, False]
    assert frame["A=0 wins"].tolist() == [True, True, False, False]
    with pytest.raises(PreferenceError, match="Z"):
        learning.comparisons_frame(HAND, "Z", "B")


def test_comparisons_frame_sums_match_the_definitions(db):
    frame = learning.comparisons_frame(db, "P6", "P7")
    assert frame["in O_P6"].sum() == len(learning.value_pair_subset(db, "P6"))
    for b in (0, 1):
        assert frame[f"E_P7={b}"].sum() == len(learning.conditional_subset(db, "P6", (0, 1), "P7", b))
    assert frame.loc[0, "better"] == dataset.NAMES[0]


@pytest.mark.parametrize("options", [{}, {"strict": False}, {"pair_reading": "ordered"}])
def test_definitions_table_loops_equal_counts(db, options):
    table = learning.definitions_table(db, "P6", "P7", 0.4, 0.7, **options)
    for quantity, row in table.iterrows():
        a, b = row["loops"], row["counts"]
        if a is None or (isinstance(a, float) and np.isnan(a)):   # undefined (pandas: NaN)
            assert b is None or np.isnan(b), quantity
        else:
            assert a == b and type(a) is type(b), quantity    # exact: Fractions, ints, bools


def test_definitions_table_hand_values():
    table = learning.definitions_table(HAND, "A", "B", 0.0, 0.3)
    assert table.loc["|O_A|", "loops"] == 3
    assert table.loc["E(A)", "loops"] == Fraction(3, 4)
    assert table.loc["E(B=0 | A)", "loops"] == Fraction(2, 3)
    assert table.loc["g1 on E_B=0", "loops"] == Fraction(1, 2)
    assert table.loc["g3(A, B)", "loops"] == 1
    with pytest.raises(LearningError, match="differ"):
        learning.definitions_table(HAND, "A", "A", 0.0, 0.3)
    with pytest.raises(LearningError, match="bogus"):
        learning.definitions_table(HAND, "A", "B", 0.0, 0.3, bogus=1)


def test_g3_heatmap_outlines_the_edges(learned):
    fig = learning.plot_g3_heatmap(learned.structure)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    outlined = [p for p in ax.patches if p.get_edgecolor()[:3] == (0.0, 0.0, 0.0)]
    assert len(outlined) == len(learned.structure.edges) == 8
    # the outline of P7 -> P6 sits on row P6 (Pm), column P7 (Pn)
    corners = {(round(p.get_x() + 0.5), round(p.get_y() + 0.5)) for p in outlined}
    assert (6, 5) in corners
    texts = [t.get_text() for t in ax.texts]
    assert len(texts) == int(np.isfinite(learned.structure.g3).sum())


def test_plot_cpnet_title(learned):
    fig = learning.plot_cpnet(learned)
    assert dataset.PAPER_OPTIMUM in fig.axes[0].get_title()


def test_phase_map_classes(db):
    grid1 = np.round(np.linspace(0, 1, 11), 2)
    grid1[2] = dataset.ALPHA1                    # 0.2 -> the recommended alpha1
    assert np.all(np.diff(grid1) > 0)
    grid2 = np.array([0.0, 0.5, dataset.ALPHA2, 0.99])   # the third column reproduces Fig. 6
    phase = compare.phase_map(db, grid1, grid2)
    assert phase.classes.shape == phase.codes.shape == phase.n_edges.shape == (11, 4)
    for i, a1 in enumerate(grid1):
        for j, a2 in enumerate(grid2):
            parents = learning.learn_structure(db, a1, a2).parents
            assert phase.classes[i, j] == compare.PHASE_CLASSES.index(compare.structure_class(parents))
            assert phase.n_edges[i, j] == sum(len(p) for p in parents.values())
    assert phase.region("Fig. 6")[2, 2]          # (ALPHA1, ALPHA2): the reconstructed thresholds
    assert phase.region("no edge")[:, 3].all()
    frame = phase.frame()
    assert frame["grid points"].sum() == 44
    assert set(frame["class"]) <= set(compare.PHASE_CLASSES)
    with pytest.raises(LearningError, match="phase class"):
        phase.region("Fig. 7")
    fig = reproduction_plots.plot_alpha_phase_map(phase, marker=(dataset.ALPHA1, dataset.ALPHA2))
    assert len(fig.axes) == 3                     # two panels and a colour bar


def test_options_table_marks_defaults_and_errata(db):
    table = compare.options_table(db, dataset.ALPHA1, dataset.ALPHA2)
    defaults = table[table["default"]]
    assert len(defaults) == len(learning.OPTION_CHOICES)
    assert defaults["reproduces"].all()
    from cpnet_lab import errata
    assert set(table["erratum"]) <= set(errata.table("learning").index)
    vote = table[(table.option == "cpt_rule") & (table.value == "'pairwise_vote'")].iloc[0]
    assert vote["optimum"] == learning.learn(db, dataset.ALPHA1, dataset.ALPHA2,
                                             cpt_rule="pairwise_vote").optimum_string


def test_options_table_reports_cycle_errors():
    # A and B depend on each other with the same g3: cycles='error' must raise inside the table
    cyclic = PreferenceDatabase.from_ranking(["00", "11", "01", "10"])
    ok = learning.learn(cyclic, 0.0, 0.0)
    assert ok.structure.dropped, "the database must contain a cycle for this test"
    table = compare.options_table(cyclic, 0.0, 0.0)
    row = table[(table.option == "cycles") & (table.value == "'error'")].iloc[0]
    assert row["structure"] == "(error)"


@pytest.mark.parametrize("condition", ["own", "both"])
def test_alg3_contributions_add_up_to_the_package_counts(db, condition):
    learned = learning.learn(db, dataset.ALPHA1, dataset.ALPHA2, cpt_condition=condition)
    for row in learned.cpt.rows:
        frame = learning.alg3_contributions(db, row.variable, row.condition, condition)
        sums = frame[["Sum(Pi=0|T_g)", "Sum(Pi=1|T_g)", "Sum(Pi=0|T_b)", "Sum(Pi=1|T_b)"]].sum()
        assert tuple(int(v) for v in sums) == tuple(row.counts[k] for k in learning.SUM_KEYS)
    with pytest.raises(LearningError):
        learning.alg3_contributions(db, "P6", {}, "neither")


def test_alg3_steps(learned):
    steps = learning.alg3_steps(learned)
    assert len(steps) == len(learned.cpt.rows)
    ok = steps[steps.status == "ok"]
    assert (ok["0 ≻ 1 test"] != ok["1 ≻ 0 test"]).all()
    flagged = steps[steps.status != "ok"]
    assert (flagged["Preference"] == "(" + flagged["status"] + ")").all()
    assert int(steps["printed"].sum()) == 9
    vote = learning.alg3_steps(learning.learn(dataset.database(), dataset.ALPHA1, dataset.ALPHA2, cpt_rule="pairwise_vote"))
    assert {"wins0", "wins1"} <= set(vote.columns)


def test_sweep_reaches_the_optimum(learned):
    steps = learning.sweep_steps(learned)
    assert len(steps) == 9
    assert steps["outcome so far"].iloc[-1] == learned.optimum_string == dataset.PAPER_OPTIMUM
    assert steps["outcome so far"].iloc[0].count("·") == 8
    order = steps["Variable"].tolist()
    for child, parents in learned.parents.items():
        assert all(order.index(p) < order.index(child) for p in parents)


def test_sweep_with_undetermined_values():
    ranking = dataset.database("ranking")                    # the ranking-based reconstruction
    learned = learning.learn(ranking, dataset.ALPHA1, 0.8)   # P7 -> P6 missing: a flagged row
    steps = learning.sweep_steps(learned)
    assert steps["outcome so far"].iloc[-1] == learned.optimum_string
    assert "?" in learned.optimum_string


def test_table2_comparison(learned, db):
    comparison = compare.table2_comparison(learned)
    assert len(comparison) == len(dataset.TABLE2_ROWS)
    assert comparison["match"].all()
    other = compare.table2_comparison(learning.learn(db, dataset.ALPHA1, dataset.ALPHA2),
                                 paper_rows=[("P1", {"P6": 1}, 1), ("P1", {"P7": 1}, 0)])
    assert other["match"].tolist() == [False, False]
    assert other["learned"].iloc[1] == "(no such row)"
    fig = reproduction_plots.plot_table2(other)
    assert isinstance(fig, Figure)


def test_rule_comparison(db):
    optima, rows = learning.rule_comparison(db, dataset.ALPHA1, dataset.ALPHA2)
    assert optima["literal"] == dataset.PAPER_OPTIMUM
    vote = learning.learn(db, dataset.ALPHA1, dataset.ALPHA2, cpt_rule="pairwise_vote")
    assert optima["pairwise_vote"] == vote.optimum_string
    assert [None if v is None or v is np.nan or str(v) == "<NA>" else int(v)
            for v in rows["pairwise_vote"].astype(object)] == [r.preferred for r in vote.cpt.rows]
    assert (rows["agree"] == (rows["literal"].fillna(-1) == rows["pairwise_vote"].fillna(-1))).all()


def test_flagged_rows(learned, db):
    flagged = learning.flagged_rows(learned)
    assert len(flagged) == len(learned.cpt.flagged()) > 0
    assert set(flagged["status"]) <= {"tie", "conflict", "no evidence"}
    assert set(learning.SUM_KEYS) <= set(flagged.columns)
    decided = learning.learn(db, 0.99, 0.99)        # no edge: every root row has evidence
    assert learning.flagged_rows(decided).empty == (not decided.cpt.flagged())


def test_phase_map_with_options_and_lists(db):
    grid2 = [0.5, dataset.ALPHA2]
    phase = compare.phase_map(db, [0.0, dataset.ALPHA1], grid2, direction="varying_is_parent")
    for i, a1 in enumerate([0.0, dataset.ALPHA1]):
        for j, a2 in enumerate(grid2):
            parents = learning.learn_structure(db, a1, a2, direction="varying_is_parent").parents
            assert phase.classes[i, j] == compare.PHASE_CLASSES.index(compare.structure_class(parents))
    assert not phase.region("Fig. 6").any()
    with pytest.raises(LearningError, match="unknown"):
        compare.phase_map(db, [0.1], [0.1], nonsense=True)


def test_option_choices_are_derived_from_the_declaration():
    from dataclasses import fields
    assert [c[0] for c in learning.OPTION_CHOICES] == [f.name for f in fields(learning.LearningOptions)]
    frame = learning.options_frame()
    assert list(frame.index) == [c[0] for c in learning.OPTION_CHOICES]
    assert list(frame["erratum"]) == [c[2] for c in learning.OPTION_CHOICES]
    for name, shown, _ in learning.OPTION_CHOICES:
        assert getattr(learning.LearningOptions(), name) == shown[0]      # the default comes first
        assert f"{name} : " in learning.LearningOptions.__doc__


def test_majority_rule_cases_on_the_reconstructed_set(db, learned):
    cases = learning.majority_rule_cases(db, learned)
    for _, case in cases.iterrows():
        row = learned.cpt.lookup(case.Variable, {} if case.Condition == "/" else
                                 dict((p, int(v)) for p, v in
                                      (c.split(" = ") for c in case.Condition.split(" ∧ "))))
        assert row.counts["sum_g0"] == row.counts["sum_b0"]
        assert row.counts["sum_g1"] == row.counts["sum_b1"]
        assert case.Preference == row.preference
        # the literal verdict is the majority value; a tie only when the values are equally frequent
        if row.counts["sum_g1"] != row.counts["sum_g0"]:
            assert row.preferred == int(row.counts["sum_g1"] > row.counts["sum_g0"])
    vote = learning.learn(db, dataset.ALPHA1, dataset.ALPHA2, cpt_rule="pairwise_vote")
    with pytest.raises(LearningError, match="cpt_rule='literal'"):
        learning.majority_rule_cases(db, vote)


def test_majority_rule_cases_finds_a_constructed_case():
    db = PreferenceDatabase.from_ranking(["110", "000", "010", "100", "011"])
    learned = learning.learn(db, 1, 1)
    cases = learning.majority_rule_cases(db, learned)
    assert cases.Variable.tolist() == ["P2"]
    assert cases.iloc[0][list(learning.SUM_KEYS)].tolist() == [4, 6, 4, 6]
    assert cases.iloc[0].Preference == "P2 = 1 ≻ P2 = 0" and cases.iloc[0].vote == "(tie)"
    # no other row of this database splits identically
    other = [r for r in learned.cpt.rows if r.variable != "P2"]
    assert all(r.counts["sum_g0"] != r.counts["sum_b0"] or r.counts["sum_g1"] != r.counts["sum_b1"]
               for r in other)


def test_phase_map_class_table_and_description(db):
    grid1 = np.array([0.0, dataset.ALPHA1, 0.99])
    grid2 = np.array([0.0, 0.5, dataset.ALPHA2, 0.99])
    phase = compare.phase_map(db, grid1, grid2)
    table = phase.class_table()
    assert table["grid points"].sum() == phase.classes.size
    assert list(table["class"]) == [c for c in compare.PHASE_CLASSES if phase.classes.__eq__(compare.PHASE_CLASSES.index(c)).any()]
    for row in table.itertuples():
        assert row[2] == int(phase.region(row[1]).sum())
    text = phase.describe()
    assert text.startswith(f"Of {phase.classes.size} grid points, Fig. 6 is learned on {int(phase.region().sum())}")
    below = {compare.PHASE_CLASSES[k] for k in phase.classes[1, :2]}    # (ALPHA1, 0.0), (ALPHA1, 0.5)
    above = compare.PHASE_CLASSES[phase.classes[1, 3]]
    assert f"below its α2 band: {', '.join(c for c in compare.PHASE_CLASSES if c in below)}; above it: {above}." in text
    for absent in set(compare.PHASE_CLASSES) - set(table["class"]):
        assert absent in text.split("(never: ")[1]


def test_phase_map_description_when_the_class_is_absent(db):
    phase = compare.phase_map(db, [0.99], [0.99])
    assert phase.describe() == ("Of 1 grid points, no edge is learned on 1 (never: Fig. 6, Fig. 6 + extra edges, "
                                "part of Fig. 6, other); Fig. 6 is learned nowhere.")


def test_options_summary_groups_every_alternative(db):
    table = compare.options_table(db, dataset.ALPHA1, dataset.ALPHA2)
    text = compare.options_summary(table)
    alternatives = table[~table["default"]]
    assert text.startswith(f"Of {len(alternatives)} alternative readings, ")
    groups = text.rstrip(".").split(": ", 1)[-1].split("; ")
    assert len(groups) == 3
    for row in alternatives.itertuples():
        label = f"{row.option}={row.value}"
        k = 0 if row.reproduces else 1 if row.structure == "Fig. 6" else 2
        assert label in groups[k] and all(label not in g for i, g in enumerate(groups) if i != k)
