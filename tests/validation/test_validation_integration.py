"""cpnet_lab.validation against the CP-net core, the preference database and Alg. 2.

These tests need the modules other stages provide; each is skipped with an
explicit reason if its module is absent.
"""

from __future__ import annotations

import numpy as np
import pytest

from cpnet_lab import learning as L
from cpnet_lab.learning import PreferenceDatabase
from cpnet_lab import validation as v
from cpnet_lab.errors import InputError, LearningError
from cpnet_lab.rng import make_rng

from cpnet_lab import cpnet  # noqa: E402


def outcome_dict(net, row):
    return {name: int(value) for name, value in zip(net.variables, row)}


@pytest.mark.parametrize("seed", range(4))
def test_planted_net_converts_to_an_equivalent_cpnet(seed):
    table = v.planted_cpnet(7, 2, seed=seed)
    net = table.to_cpnet()
    assert isinstance(net, cpnet.CPNet)
    assert list(net.variables) == list(table.variables)
    best, _ = table.optimum()
    assert net.optimal_outcome() == outcome_dict(table, best)
    back = L.TableNet.from_spec(net)
    assert v.structural_hamming_distance(table, back) == 0 and v.cpt_agreement(table, back) == 1.0


@pytest.mark.parametrize("extension", ["utility", "lexicographic"])
def test_ranked_pairs_never_contradict_cpnet_dominance(extension):
    table = v.planted_cpnet(6, 2, seed=7)
    net = table.to_cpnet()
    comps = v.sample_ranking(table, 12, seed=1, extension=extension)
    for better, worse in zip(comps.better, comps.worse):
        assert not net.dominates(outcome_dict(table, worse), outcome_dict(table, better))


def test_orient_agrees_with_cpnet_dominance_on_dominated_pairs():
    table = v.planted_cpnet(6, 2, seed=3)
    net = table.to_cpnet()
    rng = make_rng(0)
    first = rng.integers(0, 2, size=(150, 6))
    second = rng.integers(0, 2, size=(150, 6))
    verdict = table.orient(first, second)
    for a, b, answer in zip(first, second, verdict):
        if net.dominates(outcome_dict(table, a), outcome_dict(table, b)):
            assert answer == 1
        if net.dominates(outcome_dict(table, b), outcome_dict(table, a)):
            assert answer == -1


def test_consistency_learner_returns_a_cpnet_with_diagnostics():
    table = v.planted_cpnet(9, 2, seed=1)
    fitted = L.make_learner("consistency").fit(L.to_preference_database(v.sample_swaps(table, 300, seed=0)))
    assert fitted.diagnostics_ is fitted.cpnet_.diagnostics
    learned = fitted.cpnet_
    assert isinstance(learned, cpnet.CPNet)
    assert learned.diagnostics["consistent"]
    assert v.evaluate(table, learned)["shd"] == 0


def test_preference_database_round_trip():
    comps = v.sample_ranking(v.planted_cpnet(9, 2, seed=0), 10, seed=0)
    db = L.to_preference_database(comps)
    assert len(db) == 45 and tuple(db.attributes) == comps.attributes
    back = L.comparisons_from_database(db)
    assert (back.better == comps.better).all() and (back.worse == comps.worse).all()
    with pytest.raises(InputError):
        L.comparisons_from_database(object())


def test_alg2_runs_through_the_same_interface():
    table = v.planted_cpnet(9, 2, seed=2)
    train = v.sample_comparisons(table, "ranking", 45, seed=0)
    learned = L.fit_learner("alg2", L.to_preference_database(train)).cpnet_
    assert isinstance(learned, cpnet.CPNet)
    test = v.sample_comparisons(table, "ranking", 100, seed=1)
    metrics = v.evaluate(table, learned, test)
    assert metrics["accuracy"] == v.pairwise_accuracy(learned, test)
    assert metrics["shd"] == v.structural_hamming_distance(table, learned)
    assert v.evaluate(table, table, test)["shd"] == 0
    with pytest.raises(LearningError):
        L.fit_learner("alg2", L.to_preference_database(train), alpha1=1.5)
    frame = v.learning_curve([10, 45], n_nets=2, learners=("alg2", "consistency"), n_test=45, seed=0)
    assert set(frame["learner"]) == {"alg2", "consistency"} and len(frame) == 8


def test_paper_data_is_a_view_over_a_data_set_and_refuses_anything_else():
    from cpnet_lab.reproduction import dataset, sources

    shipped = v.paper_data()
    loaded = sources.load_data("dataset")
    assert shipped["names"] == list(loaded.names) and len(shipped["judgments"]) == len(loaded.database)
    with pytest.raises(InputError, match="DataSet"):
        v.paper_data({"outcomes": []})
    names, outcomes = ("T1", "T4", "T3", "T2"), ("000000111", "000001111", "111111111", "111110000")
    judgments = tuple((names[i], names[j]) for i in range(4) for j in range(i + 1, 4))
    small = sources.DataSet(names, dict(zip(names, outcomes)), np.array([4.0, 3.0, 2.0, 1.0]), judgments,
                            PreferenceDatabase.from_scores(outcomes, (4, 3, 2, 1)), "dataset", ())
    paper = v.paper_data(small)
    assert paper["outcomes"].shape == (4, 9) and paper["outcomes"][2].sum() == 9
    assert sorted(map(tuple, paper["judgments"].tolist())) == [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    by_pairs = v.leave_one_out(paper["outcomes"], paper["judgments"], paper["attributes"], learners=("consistency",))
    by_scores = v.leave_one_out(paper["outcomes"], paper["scores"], paper["attributes"], learners=("consistency",))
    assert by_pairs["accuracy"].tolist() == by_scores["accuracy"].tolist()
    assert paper["alg2_options"] == {"alpha1": float(dataset.ALPHA1), "alpha2": float(dataset.ALPHA2)}
    loo = v.leave_one_out(paper["outcomes"], paper["scores"], paper["attributes"], learners=("consistency",),
                          names=paper["names"])
    assert list(loo["left_out"]) == ["T1", "T4", "T3", "T2"]
