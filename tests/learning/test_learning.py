"""Definitions 1-5, Alg. 2 (loop oracle vs counts), Alg. 3, options and bad input."""

import itertools
from fractions import Fraction

import numpy as np
import pytest

from cpnet_lab import learning as L
from cpnet_lab.errors import LearningError
from cpnet_lab.learning import PreferenceDatabase
from cpnet_lab.rng import make_rng

# A hand-worked database over A, B, C (see test_definitions_by_hand).
HAND = PreferenceDatabase.from_pairs(
    [("001", "101"), ("010", "111"), ("100", "000"), ("111", "100")], attributes=("A", "B", "C"))


def random_db(rng, n_attributes=5, n_outcomes=7):
    outcomes = set()
    n_outcomes = min(n_outcomes, 2 ** n_attributes)
    while len(outcomes) < n_outcomes:
        outcomes.add("".join(map(str, rng.integers(0, 2, n_attributes))))
    outcomes = sorted(outcomes)
    rng.shuffle(outcomes)
    return PreferenceDatabase.from_ranking(outcomes)


def test_definitions_by_hand():
    assert L.value_pair_subset(HAND, "A") == [0, 1, 2]
    assert L.unconditional_evidence(HAND, "A") == Fraction(3, 4)
    assert L.conditional_subset(HAND, "A", (0, 1), "B", 0) == [0, 2]
    assert L.conditional_evidence(HAND, "A", (0, 1), "B", 0) == Fraction(2, 3)
    assert L.conditional_evidence(HAND, "A", (0, 1), "B", 1) == Fraction(1, 3)
    assert L.g1(HAND, "A", (0, 1), "B", 0) == Fraction(1, 2)       # one win each way
    assert L.g1(HAND, "A", (0, 1), "B", 1) == 1
    # alpha2 = 0.5: only B = 0 is a factor, g3 = 1/2, not > 1/2: no edge B -> A
    assert L.g3(HAND, "A", "B", 0.0, 0.5) == Fraction(1, 2)
    assert ("B", "A") not in L.learn_structure_loop(HAND, 0.0, 0.5).edges
    # alpha2 = 0.3: both values are factors, g3 = 1: edge B -> A
    assert L.g3(HAND, "A", "B", 0.0, 0.3) == 1
    assert ("B", "A") in L.learn_structure_loop(HAND, 0.0, 0.3).edges
    # C splits 1/2 : 1/2 -> no factor at alpha2 = 0.5 strictly, both factors non-strictly
    assert L.g3(HAND, "A", "C", 0.0, 0.5) is None
    assert L.g3(HAND, "A", "C", 0.0, 0.5, strict=False) == 1
    # the ordered reading makes g1 trivially 1
    assert L.g1(HAND, "A", (0, 1), "B", 0, reading="ordered") == 1
    # alpha1: A is comparable iff 3/4 > alpha1
    assert L.g3(HAND, "A", "B", 0.75, 0.3) is None
    assert L.g3(HAND, "A", "B", 0.75, 0.3, strict=False) == 1
    # B differs only in the last comparison, where C differs too: E(C=b | B) is undefined
    assert L.conditional_evidence(HAND, "B", (0, 1), "C", 0) is None
    assert L.g1(HAND, "B", (0, 1), "C", 0) is None
    assert L.conditional_evidence(HAND, "C", (0, 1), "A", 0) == 0       # defined, empty share


def _same_structure(slow, fast):
    np.testing.assert_array_equal(slow.g3_exact, fast.g3_exact)
    np.testing.assert_array_equal(np.isnan(slow.g3), np.isnan(fast.g3))
    np.testing.assert_array_equal(slow.factor, fast.factor)
    np.testing.assert_array_equal(slow.comparable, fast.comparable)
    assert slow.candidates == fast.candidates
    assert slow.edges == fast.edges
    assert slow.dropped == fast.dropped


OPTION_SETS = [
    {},
    {"strict": False},
    {"pair_reading": "ordered"},
    {"direction": "varying_is_parent"},
    {"tie_break": "reverse_attribute_order"},
    {"edge_threshold": 0.8},
]


@pytest.mark.parametrize("overrides", OPTION_SETS)
def test_counts_match_the_loop_oracle(overrides):
    rng = make_rng(7)
    for _ in range(12):
        db = random_db(rng, n_attributes=int(rng.integers(2, 6)), n_outcomes=int(rng.integers(3, 9)))
        counts = L.EvidenceCounts(db, overrides.get("pair_reading", "unordered"))
        for alpha1, alpha2 in [(0.0, 0.0), (0.0, 0.5), (0.2, 0.6), (0.4, 0.75), (1.0, 1.0),
                               tuple(rng.random(2))]:
            slow = L.learn_structure_loop(db, alpha1, alpha2, **overrides)
            fast = L.learn_structure(counts, alpha1, alpha2, **overrides)
            _same_structure(slow, fast)


def test_edges_are_acyclic_and_above_threshold():
    rng = make_rng(3)
    import networkx as nx
    for _ in range(20):
        db = random_db(rng, 5, 8)
        s = L.learn_structure(db, 0.0, float(rng.uniform(0, 0.9)))
        graph = nx.DiGraph(s.edges)
        assert nx.is_directed_acyclic_graph(graph)
        idx = {a: i for i, a in enumerate(s.attributes)}
        for parent, child in s.edges:
            assert s.g3[idx[child], idx[parent]] > s.edge_threshold
        # every candidate not kept was dropped for a cycle
        kept = set(s.edges)
        dropped = {(d["parent"], d["child"]) for d in s.dropped}
        assert {(p, c) for p, c, _ in s.candidates} == kept | dropped


def test_two_cycle_is_broken_by_the_tie_break():
    # g3(A, B) = g3(B, A) = 1: B -> A and A -> B form a 2-cycle of equal g3
    db = PreferenceDatabase.from_pairs(
        [("00", "10"), ("01", "11"), ("00", "01"), ("11", "10")], attributes=("A", "B"))
    s = L.learn_structure_loop(db, 0.0, 0.0)
    assert s.g3_exact[0, 1] == s.g3_exact[1, 0] == 1
    assert s.edges == [("B", "A")]
    assert s.dropped == [{"parent": "A", "child": "B", "g3": 1, "cycle": ["B", "A", "B"]}]
    r = L.learn_structure(db, 0.0, 0.0, tie_break="reverse_attribute_order")
    assert r.edges == [("A", "B")]
    with pytest.raises(LearningError, match="closes the cycle"):
        L.learn_structure_loop(db, 0.0, 0.0, cycles="error")


def test_direction_option_reverses_every_edge():
    rng = make_rng(11)
    db = random_db(rng, 5, 8)
    a = L.learn_structure(db, 0.0, 0.55, cycles="drop_lowest")
    b = L.learn_structure(db, 0.0, 0.55, direction="varying_is_parent")
    assert [(p, c) for p, c, _ in a.candidates] == [(c, p) for p, c, _ in b.candidates]


def loop_literal_cpt(db, variable, parents, assignment, condition="own"):
    """Alg. 3's Sums as plain loops."""
    i = db.index_of(variable)
    idx = [db.index_of(p) for p in parents]
    sums = {"sum_g0": 0, "sum_g1": 0, "sum_b0": 0, "sum_b1": 0}
    for b, w in zip(db.better, db.worse):
        gm = all(b[j] == v for j, v in zip(idx, assignment))
        bm = all(w[j] == v for j, v in zip(idx, assignment))
        if condition == "both":
            gm = bm = gm and bm
        if gm:
            sums[f"sum_g{b[i]}"] += 1
        if bm:
            sums[f"sum_b{w[i]}"] += 1
    return sums


@pytest.mark.parametrize("condition", ["own", "both"])
def test_literal_cpt_matches_loops(condition):
    rng = make_rng(5)
    for _ in range(10):
        db = random_db(rng, 4, 7)
        parents = {"P1": ["P2", "P3"], "P4": ["P1"]}
        result = L.learn_cpt(db, parents, cpt_condition=condition)
        for row in result.rows:
            ps = parents.get(row.variable, [])
            expected = loop_literal_cpt(db, row.variable, ps, [row.condition[p] for p in ps],
                                        condition)
            assert row.counts == expected
            zero = expected["sum_g0"] > expected["sum_b1"]
            one = expected["sum_g1"] > expected["sum_b0"]
            if zero and one:
                assert row.status == "conflict" and row.preferred is None
            elif zero or one:
                assert row.preferred == (0 if zero else 1) and row.status == "ok"
            else:
                assert row.preferred is None and row.status in ("tie", "no evidence")


def test_literal_root_rule_is_a_frequency_rule():
    """Without parents, Sum(0|T_g) > Sum(1|T_b) iff more pairs have Pi = 0 on both sides."""
    rng = make_rng(9)
    for _ in range(20):
        db = random_db(rng, 3, 6)
        result = L.learn_cpt(db, {})
        for row in result.rows:
            i = db.index_of(row.variable)
            same0 = int(np.sum((db.better[:, i] == 0) & (db.worse[:, i] == 0)))
            same1 = int(np.sum((db.better[:, i] == 1) & (db.worse[:, i] == 1)))
            expected = 0 if same0 > same1 else 1 if same1 > same0 else None
            assert row.preferred == expected


def test_pairwise_vote_and_flags():
    db = PreferenceDatabase.from_pairs([("010", "110"), ("001", "100"), ("111", "011")],
                                       attributes=("A", "B", "C"))
    result = L.learn_cpt(db, {"A": ["B"]}, cpt_rule="pairwise_vote")
    row_b0 = result.lookup("A", {"B": 0})
    row_b1 = result.lookup("A", {"B": 1})
    assert (row_b0.preferred, row_b0.status, row_b0.counts) == (0, "ok", {"wins0": 1, "wins1": 0})
    assert (row_b1.preferred, row_b1.status) == (None, "tie")
    assert row_b1 in result.flagged()
    assert {"if": {"B": 1}, "prefer": [0, 1]} not in result.cpt()["A"]
    db = PreferenceDatabase.from_pairs([("00", "10"), ("10", "11")], attributes=("A", "B"))
    assert L.learn_cpt(db, {"A": ["B"]}, cpt_rule="pairwise_vote").lookup(
        "A", {"B": 1}).status == "no evidence"


def test_learn_sweep_and_table2_marks_printed_rows():
    ranking = ["000001111", "000000111", "111111111", "111110000", "111100000", "000011111"]
    db = PreferenceDatabase.from_ranking(ranking)
    learned = L.learn(db, 0.1, 0.6)
    frame = L.table2(learned)
    assert list(frame.columns[:5]) == ["Variable", "Condition", "Preference", "status", "printed"]
    printed = frame[frame.printed]
    assert printed.Variable.is_unique
    determined = {a for a, ps in learned.parents.items()
                  if all(learned.optimum[p] is not None for p in ps)}
    assert set(printed.Variable) == determined
    for _, row in printed.iterrows():
        parents = learned.parents[row.Variable]
        assert (row.Condition == "/") == (not parents)
    # the sweep follows the printed rows
    for name, value in learned.optimum.items():
        if value is not None:
            row = printed[printed.Variable == name].iloc[0]
            assert row.Preference.startswith(f"{name} = {value} ≻")


@pytest.mark.parametrize("alpha", [-0.1, 1.5, float("nan"), "x", "0.5", None, True,
                                   np.bool_(False), Fraction(3, 2), 1j])
def test_bad_alpha(alpha):
    with pytest.raises(LearningError, match="alpha1 must be a number in \\[0, 1\\]"):
        L.learn_structure(HAND, alpha, 0.5)
    with pytest.raises(LearningError, match="alpha2"):
        L.learn(HAND, 0.5, alpha)


def test_bad_database_and_options():
    one = PreferenceDatabase.from_pairs([("01", "10")])
    with pytest.raises(LearningError, match="at least two comparisons, the database has 1"):
        L.learn_structure(one, 0.1, 0.5)
    with pytest.raises(LearningError, match="PreferenceDatabase"):
        L.learn_structure([("01", "10")], 0.1, 0.5)
    with pytest.raises(LearningError, match="direction='up'"):
        L.learn(HAND, 0.1, 0.5, direction="up")
    with pytest.raises(LearningError, match="unknown learning option"):
        L.learn(HAND, 0.1, 0.5, colour="red")
    with pytest.raises(LearningError, match="edge_threshold"):
        L.LearningOptions(edge_threshold=2.0)
    with pytest.raises(LearningError, match="'Q' is not an attribute"):
        L.learn_cpt(HAND, {"A": ["Q"]})
    counts = L.EvidenceCounts(HAND)
    with pytest.raises(LearningError, match="pair_reading"):
        L.learn_structure(counts, 0.1, 0.5, pair_reading="ordered")


def test_phase_map_labels():
    rng = make_rng(2)
    db = random_db(rng, 4, 7)
    codes, labels = L.alpha_phase_map(db, [0.0, 0.5, 1.0], [0.0, 0.6, 1.0])
    assert codes.shape == (3, 3)
    assert labels[codes[2, 2]] == "(no edge)"          # alpha1 = 1: nothing is comparable
    for i, a1 in enumerate([0.0, 0.5, 1.0]):
        for j, a2 in enumerate([0.0, 0.6, 1.0]):
            assert labels[codes[i, j]] == L.learn_structure(db, a1, a2).label()


def test_large_database_counts_are_exact():
    rng = make_rng(0)
    better = rng.integers(0, 2, (3000, 6))
    worse = better.copy()
    flip = rng.random((3000, 6)) < 0.4
    worse[flip] = 1 - worse[flip]
    keep = flip.any(axis=1)
    db = PreferenceDatabase(better[keep], worse[keep], duplicates="drop", contradictions="drop")
    counts = L.EvidenceCounts(db)
    b, w = db.better, db.worse
    for m, n, v in itertools.product(range(6), range(6), (0, 1)):
        if m == n:
            continue
        sel = (b[:, m] != w[:, m]) & (b[:, n] == v) & (w[:, n] == v)
        assert counts.subset[m, 0, n, v] == sel.sum()
        assert counts.first_wins[m, 0, n, v] == (sel & (b[:, m] == 0)).sum()


PHASE_OPTION_SETS = OPTION_SETS + [{"strict": False, "edge_threshold": 0.0},
                                   {"cycles": "error"}]


@pytest.mark.parametrize("overrides", PHASE_OPTION_SETS)
def test_phase_map_matches_the_per_point_oracle(overrides):
    rng = make_rng(17)
    grid1 = np.linspace(0, 1, 13)
    grid2 = np.r_[np.linspace(0, 1, 21), 0.5, 2 / 3, 0.75]        # exact tie values included
    for _ in range(6):
        db = random_db(rng, n_attributes=int(rng.integers(2, 6)), n_outcomes=int(rng.integers(3, 9)))
        counts = L.EvidenceCounts(db, overrides.get("pair_reading", "unordered"))
        try:
            expected = L.alpha_phase_map_loop(counts, grid1, grid2, **overrides)
        except LearningError as error:
            with pytest.raises(LearningError) as raised:
                L.alpha_phase_map(counts, grid1, grid2, **overrides)
            assert str(raised.value) == str(error)
            continue
        codes, labels = L.alpha_phase_map(counts, grid1, grid2, **overrides)
        assert labels == expected[1]
        np.testing.assert_array_equal(codes, expected[0])


def test_phase_map_on_the_reconstructed_data_set_and_empty_grids():
    from cpnet_lab.reproduction import dataset
    counts = L.EvidenceCounts(dataset.database())
    grid = np.linspace(0, 1, 41)
    codes, labels = L.alpha_phase_map(counts, grid, grid)
    expected = L.alpha_phase_map_loop(counts, grid, grid)
    assert labels == expected[1] and (codes == expected[0]).all()
    assert len(labels) > 3
    codes, labels = L.alpha_phase_map(counts, [], grid)
    assert codes.shape == (0, 41) and labels == []
    with pytest.raises(LearningError, match="alpha2 must be a number"):
        L.alpha_phase_map(counts, grid, [0.5, 1.2])


@pytest.mark.parametrize("reading", ["unordered", "ordered"])
def test_bit_packed_counts_match_plain_sums(reading):
    """EvidenceCounts (bit sets + popcount) against direct boolean sums, with a
    comparison count that is not a multiple of 64 and more than one word."""
    rng = make_rng(4)
    n = 7
    better = rng.integers(0, 2, (1000, n))
    worse = better.copy()
    flip = rng.random((1000, n)) < 0.5
    worse[flip] = 1 - worse[flip]
    keep = flip.any(axis=1)
    db = PreferenceDatabase(better[keep], worse[keep], duplicates="drop", contradictions="drop")
    assert len(db) % 64 and len(db) > 128
    counts = L.EvidenceCounts(db, reading)
    b, w = db.better, db.worse
    pairs = L.value_pairs(reading)
    for v, (first, second) in enumerate(pairs):
        for m in range(n):
            member = (b[:, m] == first) & (w[:, m] == second) if reading == "ordered" \
                else b[:, m] != w[:, m]
            assert counts.in_pair[m, v] == member.sum()
            for c in range(n):
                for value in (0, 1):
                    sel = member & (b[:, c] == value) & (w[:, c] == value) if c != m \
                        else np.zeros(len(db), bool)
                    assert counts.subset[m, v, c, value] == sel.sum()
                    assert counts.first_wins[m, v, c, value] == (sel & (b[:, m] == first)).sum()
    with pytest.raises(LearningError, match="pair_reading='both'"):
        L.EvidenceCounts(db, "both")


def test_learn_cpt_rejects_cyclic_parents_naming_the_cycle():
    with pytest.raises(LearningError, match=r"cycle (A -> B -> A|B -> A -> B)"):
        L.learn_cpt(HAND, {"A": ["B"], "B": ["A"]})
    with pytest.raises(LearningError, match=r"cycle C -> C"):
        L.learn_cpt(HAND, {"C": ["C"]})
    # an acyclic chain is still accepted
    assert len(L.learn_cpt(HAND, {"B": ["A"], "C": ["B"]}).rows) == 1 + 2 + 2


# --------------------------------------------------------------------------- exact thresholds
# g3(A, B) = 2/3 exactly: A differs in three comparisons, all with B = 0 on both sides, and the
# outcome with A = 0 wins one of them (N = 1/3, g1 = 1 - 1/3) or, mirrored, two (N = 2/3).
TWO_THIRDS = {
    "N = 1/3": PreferenceDatabase.from_pairs([("000", "100"), ("101", "001"), ("100", "001")],
                                             attributes=("A", "B", "C")),
    "N = 2/3": PreferenceDatabase.from_pairs([("100", "000"), ("001", "101"), ("001", "100")],
                                             attributes=("A", "B", "C")),
}


def test_the_float_rounding_the_exact_tests_avoid():
    """The erratum learning-exact-thresholds quotes these two floats."""
    assert repr(1 - 1 / 3) == "0.6666666666666667" and repr(2 / 3) == "0.6666666666666666"
    assert max(1 / 3, 1 - 1 / 3) > 2 / 3                 # the float g1 used to pass alpha2 = 2/3
    assert L.exact_threshold("alpha2", 2 / 3) == Fraction(2, 3)
    assert L.exact_threshold("alpha2", 0.7) == Fraction(7, 10)
    assert L.exact_threshold("alpha1", 0.23) == Fraction(23, 100)


@pytest.mark.parametrize("name", list(TWO_THIRDS))
@pytest.mark.parametrize("alpha2", [2 / 3, Fraction(2, 3), "0.66", "0.67"])
def test_alpha2_two_thirds_is_a_tie_in_both_implementations(name, alpha2):
    db = TWO_THIRDS[name]
    alpha2 = {"0.66": 0.66, "0.67": 0.67}.get(alpha2, alpha2)
    for strict in (True, False):
        slow = L.learn_structure_loop(db, 0, alpha2, strict=strict)
        fast = L.learn_structure(db, 0, alpha2, strict=strict)
        _same_structure(slow, fast)
        assert slow.g3_exact[0, 1] == Fraction(2, 3)
        drawn = ("B", "A") in fast.edges
        exact = L.exact_threshold("alpha2", alpha2)
        expected = exact < Fraction(2, 3) if strict else exact <= Fraction(2, 3)
        assert drawn == expected, (strict, alpha2)
        codes, labels = L.alpha_phase_map(db, [0], [alpha2], strict=strict)
        assert labels[codes[0, 0]] == fast.label()


def test_window_edges_of_every_ratio_on_the_reconstructed_data_set():
    """At alpha = each evidence or g3 value of the data (as a Fraction and as its float), the
    strict tests exclude it and the non-strict ones include it, in both implementations."""
    from cpnet_lab.reproduction import dataset
    db = dataset.database()
    counts = L.EvidenceCounts(db)
    evidences = sorted(set(counts.scale.values[r] for r in counts.scale.ranks["evidence"].ravel()))
    base = L.learn_structure(counts, 0, 0.5)
    g3s = sorted({v for v in base.g3_exact.ravel() if v is not None})
    assert Fraction(2, 3) in g3s                # the ratio the float code got wrong
    for e in evidences:
        for alpha1 in (e, float(e)):
            strict = L.learn_structure(counts, alpha1, 0.5)
            loose = L.learn_structure(counts, alpha1, 0.5, strict=False)
            exact = np.array([counts.scale.values[r] for r in counts.scale.ranks["evidence"].ravel()])
            assert (strict.comparable.ravel() == (exact > e)).all()
            assert (loose.comparable.ravel() == (exact >= e)).all()
    for v in g3s:
        for alpha2 in (v, float(v)):
            for strict in (True, False):
                fast = L.learn_structure(counts, dataset.ALPHA1, alpha2, strict=strict)
                slow = L.learn_structure_loop(db, dataset.ALPHA1, alpha2, strict=strict)
                _same_structure(slow, fast)
                for _, _, g in fast.candidates:
                    assert g > v if strict else g >= v


def _old_float_order(db, alpha1, alpha2):
    """The candidate order of the former float implementation (g1 = max(share, 1 - share))."""
    counts = L.EvidenceCounts(db)
    s = L.learn_structure(counts, alpha1, alpha2)
    share = np.where(counts.subset > 0, counts.first_wins / np.maximum(counts.subset, 1), np.nan)
    g1 = np.maximum(share, 1.0 - share)
    index = {a: i for i, a in enumerate(s.attributes)}
    floats = {}
    for parent, child, _ in s.candidates:
        m, c = index[child], index[parent]
        factors = [g1[m, 0, c, b] for b in (0, 1) if s.factor[m, 0, c, b] and np.isfinite(g1[m, 0, c, b])]
        floats[(parent, child)] = max(factors)
    return sorted(floats, key=lambda e: (-floats[e], index[e[1]], index[e[0]]))


def test_tied_candidates_follow_attribute_order_not_float_noise():
    rng = make_rng(21)
    differs = 0
    for _ in range(300):
        db = random_db(rng, n_attributes=int(rng.integers(3, 6)), n_outcomes=int(rng.integers(5, 10)))
        for tie_break, sign in (("attribute_order", 1), ("reverse_attribute_order", -1)):
            s = L.learn_structure(db, 0, 0.5, tie_break=tie_break)
            index = {a: i for i, a in enumerate(s.attributes)}
            for (p1, c1, g1), (p2, c2, g2) in zip(s.candidates, s.candidates[1:]):
                assert g1 >= g2
                if g1 == g2:
                    assert (sign * index[c1], sign * index[p1]) < (sign * index[c2], sign * index[p2])
        s = L.learn_structure(db, 0, 0.5)
        differs += _old_float_order(db, 0, 0.5) != [(p, c) for p, c, _ in s.candidates]
    assert differs > 0          # the sample holds databases the float order got wrong


# --------------------------------------------------------------------------- property test
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402


@st.composite
def databases_and_thresholds(draw):
    n = draw(st.integers(2, 5))
    outcomes = draw(st.lists(st.integers(0, 2 ** n - 1), min_size=3, max_size=min(9, 2 ** n),
                             unique=True))
    codes = [format(o, f"0{n}b") for o in outcomes]
    pairs = [(a, b) for i, a in enumerate(codes) for b in codes[i + 1:]]
    flips = draw(st.lists(st.booleans(), min_size=len(pairs), max_size=len(pairs)))
    pairs = [(b, a) if f else (a, b) for (a, b), f in zip(pairs, flips)]      # may be intransitive
    keep = draw(st.lists(st.booleans(), min_size=len(pairs), max_size=len(pairs)))
    kept = [p for p, k in zip(pairs, keep) if k]
    db = PreferenceDatabase.from_pairs(kept if len(kept) >= 2 else pairs[:2])
    ratios = sorted({Fraction(a, b) for b in range(1, 7) for a in range(b + 1)})
    threshold = st.one_of(st.sampled_from(ratios), st.sampled_from(ratios).map(float),
                          st.floats(0, 1))
    return db, draw(threshold), draw(threshold), draw(st.sampled_from(OPTION_SETS))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(databases_and_thresholds())
def test_fast_path_equals_the_loop_oracle_on_random_databases(case):
    db, alpha1, alpha2, overrides = case
    slow = L.learn_structure_loop(db, alpha1, alpha2, **overrides)
    fast = L.learn_structure(db, alpha1, alpha2, **overrides)
    _same_structure(slow, fast)
    codes, labels = L.alpha_phase_map(db, [alpha1], [alpha2], **overrides)
    assert labels[codes[0, 0]] == fast.label()


def test_learned_edges_with_a_shared_memo_are_learn_structures_edges():
    from cpnet_lab.learning.counts import EvidenceCounts, learn_structure, learned_edges
    from cpnet_lab.learning.preferences import PreferenceDatabase

    rng = np.random.default_rng(5)
    outcomes = sorted({"".join(map(str, row)) for row in rng.integers(0, 2, size=(12, 6))})
    db = PreferenceDatabase.from_ranking(list(rng.permutation(outcomes)))
    counts, memo = EvidenceCounts(db), {}
    grid = [0.0, 0.15, 0.3, 0.45, 0.6, 0.75, 0.9, 1.0]
    found = set()
    for alpha1 in grid:
        for alpha2 in grid:
            edges = learned_edges(counts, alpha1, alpha2, memo=memo)
            assert edges == learn_structure(db, alpha1, alpha2).edges
            found.add(tuple(edges))
    assert len(found) > 1 and len(memo) < len(grid) ** 2      # several structures, drawn once each
