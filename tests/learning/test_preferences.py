"""PreferenceDatabase: builders, Table 1 layout, bad input."""

import numpy as np
import pytest

from cpnet_lab.errors import CpnetLabError, PreferenceError
from cpnet_lab.learning.preferences import PASSING_POINTS, PreferenceDatabase, as_outcome, outcome_string

TABLE1 = [("000000111", "111111111"), ("000001111", "111110000"), ("111111111", "111100000")]


def test_table1_pairs_in_table1_layout():
    db = PreferenceDatabase.from_pairs(TABLE1)
    assert db.attributes == PASSING_POINTS
    frame = db.to_frame()
    assert list(frame.columns) == list(PASSING_POINTS)
    assert frame.index.get_level_values(0).tolist() == ["O_g"] * 3 + ["O_b"] * 3
    assert frame.index.get_level_values(1).tolist() == ["T_g1", "T_g2", "T_g3",
                                                        "T_b1", "T_b2", "T_b3"]
    assert "".join(map(str, frame.loc[("O_g", "T_g2")])) == "000001111"
    assert "".join(map(str, frame.loc[("O_b", "T_b3")])) == "111100000"


def test_ranking_gives_all_pairs_best_first():
    ranking = ["000001111", "000000111", "111111111", "111110000", "111100000"]
    db = PreferenceDatabase.from_ranking(ranking, names=list("ABCDE"))
    assert len(db) == 10
    assert db.pairs()[0] == ("000001111", "000000111")
    assert db.labels[3] == ("A", "E")
    assert db.outcomes() == ranking
    ten = [format(v, "09b") for v in range(10)]
    assert len(PreferenceDatabase.from_ranking(ten)) == 45
    assert "Trajectory" in db.to_frame().columns


def test_scores_ties_give_no_pair():
    db = PreferenceDatabase.from_scores(["001", "010", "100"], [3, 3, 1])
    assert sorted(db.pairs()) == [("001", "100"), ("010", "100")]
    db = PreferenceDatabase.from_scores(["001", "010", "100"], [1, 2, 3])
    assert db.pairs() == [("100", "010"), ("100", "001"), ("010", "001")]
    with pytest.raises(PreferenceError, match="all scores are equal"):
        PreferenceDatabase.from_scores(["001", "010"], [2, 2])
    with pytest.raises(PreferenceError, match="score 1 is nan"):
        PreferenceDatabase.from_scores(["001", "010"], [2, float("nan")])


def test_outcome_formats():
    assert outcome_string(as_outcome("[0, 1, 1]")) == "011"
    assert outcome_string(as_outcome([1, 0, 1])) == "101"
    assert outcome_string(as_outcome({"A": 1, "B": 0}, attributes=("A", "B"))) == "10"
    arr = as_outcome(np.array([1, 0]))
    assert not arr.flags.writeable


def test_inputs_are_not_mutated_and_storage_is_read_only():
    better = [np.array([0, 1, 1]), np.array([1, 1, 0])]
    worse = [np.array([1, 1, 1]), np.array([0, 0, 0])]
    copies = [b.copy() for b in better]
    db = PreferenceDatabase(better, worse)
    with pytest.raises(ValueError):
        db.better[0, 0] = 1
    assert all(np.array_equal(a, b) for a, b in zip(better, copies))


@pytest.mark.parametrize("pairs, message", [
    ([("011", "011")], "compared with itself"),
    ([("011", "01")], "has 2 values, expected 3"),
    ([("012", "011")], "not a string of 0/1"),
    ([([0, 2, 1], [0, 1, 1])], "value 2 of P2 is not 0 or 1"),
    ([("011", "001"), ("011", "001")], "duplicates pair 0"),
    ([("011", "001"), ("001", "011")], "contradict each other"),
    ([], "at least one pair"),
    ([("011",)], "not a \\(better, worse\\) couple"),
])
def test_bad_pairs(pairs, message):
    with pytest.raises(PreferenceError, match=message):
        PreferenceDatabase.from_pairs(pairs)


def test_policies():
    db = PreferenceDatabase.from_pairs([("011", "001"), ("011", "001"), ("111", "000")],
                                       duplicates="drop")
    assert len(db) == 2
    db = PreferenceDatabase.from_pairs([("011", "001"), ("001", "011"), ("111", "000")],
                                       contradictions="drop")
    assert db.pairs() == [("111", "000")]
    with pytest.raises(PreferenceError, match="duplicates must be one of"):
        PreferenceDatabase.from_pairs([("011", "001")], duplicates="merge")


def test_ranking_errors_name_the_value():
    with pytest.raises(PreferenceError, match="011 appears twice, at positions 0 and 2 \\(a and c\\)"):
        PreferenceDatabase.from_ranking(["011", "001", "011"], names=["a", "b", "c"])
    with pytest.raises(PreferenceError, match="at least two outcomes"):
        PreferenceDatabase.from_ranking(["011"])
    with pytest.raises(PreferenceError, match="ranking\\[1\\]: has 2 values"):
        PreferenceDatabase.from_ranking(["011", "01"])


def test_attribute_names():
    db = PreferenceDatabase.from_pairs([({"x": 1, "y": 0}, {"x": 0, "y": 0})],
                                       attributes=("x", "y"))
    assert db.index_of("y") == 1
    with pytest.raises(PreferenceError, match="'z' is not in the database's attributes"):
        db.index_of("z")
    with pytest.raises(PreferenceError, match="do not match"):
        PreferenceDatabase.from_pairs([({"x": 1, "z": 0}, {"x": 0, "y": 0})],
                                      attributes=("x", "y"))
    with pytest.raises(CpnetLabError):
        PreferenceDatabase.from_pairs([("01", "00")], attributes=("x", "x"))


def test_cyclic_triples_match_brute_force():
    """The sparse count of intransitive triples equals a brute-force count over all triples."""
    import itertools

    from cpnet_lab.rng import make_rng
    rng = make_rng(8)
    for _ in range(30):
        codes = sorted({format(int(v), "04b") for v in rng.integers(0, 16, 9)})
        pairs = [(a, b) if rng.random() < 0.5 else (b, a)
                 for a, b in itertools.combinations(codes, 2) if rng.random() < 0.7]
        if len(pairs) < 2:
            continue
        db = PreferenceDatabase.from_pairs(pairs)
        beats = set(pairs)
        brute = {min((a, b, c), (b, c, a), (c, a, b)) for a, b, c in itertools.permutations(codes, 3)
                 if (a, b) in beats and (b, c) in beats and (c, a) in beats}
        assert db.n_cyclic_triples == len(brute)
        for a, b, c in db.cyclic_triples(50):
            assert (a, b) in beats and (b, c) in beats and (c, a) in beats
        assert len(db.cyclic_triples(50)) == min(len(brute), 50)
        assert ("cyclic triple" in repr(db)) == bool(brute)


def test_summary_names_labelled_cycles():
    db = PreferenceDatabase.from_ranking(["01", "00", "11"], names=["T1", "T2", "T3"])
    assert db.n_cyclic_triples == 0 and "transitive" in db.summary()
    cyclic = PreferenceDatabase(["01", "00", "11"], ["00", "11", "01"],
                                labels=[("T1", "T2"), ("T2", "T3"), ("T3", "T1")])
    assert cyclic.cyclic_triples() == [("T1", "T2", "T3")]
    assert "e.g. T1 ≻ T2 ≻ T3 ≻ T1" in cyclic.summary()
    assert repr(cyclic).endswith("1 cyclic triple (e.g. T1 ≻ T2 ≻ T3 ≻ T1))")


def test_integer_matrices_give_the_rows_of_row_by_row_reading():
    rng = np.random.default_rng(3)
    better = rng.integers(0, 2, size=(40, 5))
    worse = 1 - better
    worse[::7, 0] = better[::7, 0]                        # some pairs differ in fewer places
    names = ("A", "B", "C", "D", "E")
    fast = PreferenceDatabase(better, worse, attributes=names, duplicates="drop", contradictions="drop")
    slow = PreferenceDatabase(list(better), list(worse), attributes=names, duplicates="drop",
                              contradictions="drop")
    assert fast.better.dtype == np.int8 and not fast.better.flags.writeable
    np.testing.assert_array_equal(fast.better, slow.better)
    np.testing.assert_array_equal(fast.worse, slow.worse)


def test_integer_matrix_with_a_bad_value_names_it():
    better = np.array([[0, 1, 1], [1, 2, 0]])
    worse = np.array([[1, 0, 0], [0, 0, 1]])
    with pytest.raises(PreferenceError, match=r"better\[1\]: value 2 of P2 is not 0 or 1"):
        PreferenceDatabase(better, worse, attributes=("P1", "P2", "P3"))
    with pytest.raises(PreferenceError, match="compared with itself"):
        PreferenceDatabase(better[:1], better[:1], attributes=("P1", "P2", "P3"))
