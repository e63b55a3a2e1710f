"""Tests of cpnet_lab.validation: planted nets, sampling, noise, metrics, the consistency learner."""

from __future__ import annotations

import numpy as np
import pytest

from cpnet_lab import errata
from cpnet_lab import learning as L
from cpnet_lab import validation as v
from cpnet_lab.errors import CPNetError, CpnetLabError, CyclicCPNetError, InputError, LearningError


# ---------------------------------------------------------------------- helpers
def dominance_closure(net: L.TableNet) -> np.ndarray:
    """Brute force: reach[a, b] is True when outcome code a dominates code b (improving flips b -> a)."""
    n = net.n
    codes = np.arange(2 ** n)
    outcomes = ((codes[:, None] >> np.arange(n)) & 1).astype(np.int8)
    reach = np.zeros((2 ** n, 2 ** n), dtype=bool)
    for var in range(n):
        best = net.preferred(outcomes, var)
        worse_rows = np.flatnonzero(outcomes[:, var] != best)
        reach[worse_rows ^ (1 << var), worse_rows] = True      # flipping var improves
    for k in range(2 ** n):
        reach |= reach[:, [k]] & reach[[k], :]
    return reach


def code(rows: np.ndarray) -> np.ndarray:
    return rows.astype(np.int64) @ (1 << np.arange(rows.shape[1]))


def chain_net() -> L.TableNet:
    """A -> B -> C: A prefers 1; B copies A; C prefers the opposite of B."""
    return L.TableNet(("A", "B", "C"), ((), (0,), (1,)), (np.array([1]), np.array([0, 1]), np.array([1, 0])))


# ---------------------------------------------------------------------- planted nets
@pytest.mark.parametrize("seed", range(6))
def test_random_cpnet_is_acyclic_bounded_and_every_parent_matters(seed):
    net = v.planted_cpnet(9, 2, seed=seed)
    net.order()                                   # raises if cyclic
    assert all(len(pa) <= 2 for pa in net.parents)
    for var, pa in enumerate(net.parents):
        table = net.tables[var]
        for j in range(len(pa)):
            codes = np.arange(table.size)
            assert (table != table[codes ^ (1 << j)]).any(), f"parent {j} of {var} is irrelevant"


def test_random_cpnet_is_seeded_and_larger_nets_work():
    a, b = v.planted_cpnet(12, 3, seed=5), v.planted_cpnet(12, 3, seed=5)
    assert a.parents == b.parents and all((x == y).all() for x, y in zip(a.tables, b.tables))
    c = v.planted_cpnet(12, 3, seed=6)
    assert a.to_dict() != c.to_dict()
    assert max(len(p) for p in v.planted_cpnet(30, 4, seed=1).parents) <= 4


@pytest.mark.parametrize("n, k", [(3, 3), (3, 5), (0, 0), (-1, 0), (4, -1)])
def test_random_cpnet_rejects_impossible_parameters(n, k):
    with pytest.raises(InputError):
        v.planted_cpnet(n, k, seed=0)


def test_tablenet_dict_round_trip_and_partial_conditions():
    net = v.planted_cpnet(6, 2, seed=3)
    again = L.TableNet.from_spec(net.to_dict())
    assert again.to_dict() == net.to_dict()
    spec = {"domains": {"A": [0, 1], "B": [0, 1]}, "parents": {"A": [], "B": ["A"]},
            "cpt": {"A": [{"if": {}, "prefer": [0, 1]}], "B": [{"if": {"A": 1}, "prefer": [1, 0]}]}}
    partial = L.TableNet.from_spec(spec)
    assert partial.tables[1].tolist() == [-1, 1] and not partial.is_complete()
    with pytest.raises(CPNetError):
        L.TableNet.from_spec({**spec, "domains": {"A": [0, 1, 2], "B": [0, 1]}})
    with pytest.raises(CyclicCPNetError, match=r"cycle through \['[AB]', '[AB]'\]"):
        L.TableNet(("A", "B"), ((1,), (0,)), (np.array([0, 1]), np.array([0, 1]))).order()


def test_orient_agrees_with_brute_force_dominance():
    for seed in range(4):
        net = v.planted_cpnet(5, 2, seed=seed)
        reach = dominance_closure(net)
        a, b = np.nonzero(reach)
        bits = lambda c: ((c[:, None] >> np.arange(5)) & 1).astype(np.int8)
        assert (net.orient(bits(a), bits(b)) == 1).all()
        assert not np.diagonal(reach).any()                 # acyclic nets have no improving cycle


def test_orient_rejects_a_non_topological_order():
    net = chain_net()
    with pytest.raises(CPNetError, match="not topological"):
        net.orient(np.zeros((1, 3)), np.ones((1, 3)), order=["B", "A", "C"])


# ---------------------------------------------------------------------- sampling
@pytest.mark.parametrize("extension", ["utility", "lexicographic"])
def test_ranking_is_a_linear_extension_of_the_planted_order(extension):
    for seed in range(4):
        net = v.planted_cpnet(5, 2, seed=seed)
        reach = dominance_closure(net)
        comps = v.sample_ranking(net, 14, seed=seed, extension=extension)
        assert len(comps) == 14 * 13 // 2
        # no comparison puts a dominated outcome first
        assert not reach[code(comps.worse), code(comps.better)].any()


def test_lexicographic_ranking_meets_the_condition_of_the_consistency_learner():
    net = v.planted_cpnet(8, 2, seed=2)
    comps = v.sample_ranking(net, 20, seed=1, extension="lexicographic")
    learned = L.learn_consistent_cpnet(comps, max_parents=2, as_cpnet=False)
    assert learned.diagnostics["consistent"] and learned.diagnostics["relaxed_steps"] == 0


def test_swaps_are_distinct_entailed_and_seeded():
    net = v.planted_cpnet(9, 2, seed=4)
    comps = v.sample_swaps(net, 400, seed=1)
    assert comps.is_swap().all() and len(comps) == 400
    pairs = {tuple(sorted((code(comps.better[i:i + 1])[0], code(comps.worse[i:i + 1])[0]))) for i in range(400)}
    assert len(pairs) == 400
    assert v.pairwise_accuracy(net, comps) == 1.0
    again = v.sample_swaps(net, 400, seed=1)
    assert (again.better == comps.better).all()
    with pytest.raises(InputError, match="distinct swaps"):
        v.sample_swaps(v.planted_cpnet(3, 1, seed=0), 13, seed=0)
    big = v.planted_cpnet(40, 2, seed=0)
    assert v.sample_swaps(big, 50, seed=0).is_swap().all()


def test_sample_comparisons_rounds_rankings_up():
    net = v.planted_cpnet(9, 2, seed=0)
    assert len(v.sample_comparisons(net, "ranking", 45, seed=0)) == 45
    assert len(v.sample_comparisons(net, "ranking", 46, seed=0)) == 55
    assert len(v.sample_comparisons(net, "swap", 46, seed=0)) == 46
    with pytest.raises(InputError):
        v.sample_comparisons(net, "triples", 10)
    with pytest.raises(InputError):
        v.sample_ranking(net, 1)
    with pytest.raises(InputError):
        v.sample_swaps(net, -3)


def test_flip_comparisons_flips_an_exact_fraction_and_leaves_input_alone():
    net = v.planted_cpnet(9, 2, seed=0)
    comps = v.sample_swaps(net, 200, seed=0)
    before = comps.better.copy()
    noisy = v.flip_comparisons(comps, 0.15, seed=3)
    flipped = (noisy.better != comps.better).any(axis=1)
    assert flipped.sum() == 30
    assert (noisy.better[flipped] == comps.worse[flipped]).all()
    assert (comps.better == before).all()
    assert v.pairwise_accuracy(net, noisy) == pytest.approx(0.85)
    for bad in (-0.1, 0.6, float("nan"), "0.1"):
        with pytest.raises(InputError, match="noise"):
            v.flip_comparisons(comps, bad)


def test_comparisons_copy_and_validate_their_input():
    better = np.array([[1, 0], [0, 1]])
    comps = L.Comparisons(better, np.array([[0, 0], [0, 0]]), ("A", "B"))
    better[0, 0] = 0
    assert comps.better[0, 0] == 1
    with pytest.raises(ValueError):
        comps.better[0, 0] = 0
    with pytest.raises(InputError, match="itself"):
        L.Comparisons([[1, 0]], [[1, 0]], ("A", "B"))
    with pytest.raises(InputError, match="only 0 and 1"):
        L.Comparisons([[2, 0]], [[1, 0]], ("A", "B"))
    with pytest.raises(InputError, match="duplicate"):
        L.Comparisons([[1, 0]], [[0, 0]], ("A", "A"))


# ---------------------------------------------------------------------- metrics
def test_metrics_of_a_net_against_itself_are_perfect():
    net = v.planted_cpnet(9, 2, seed=8)
    test = v.sample_swaps(net, 100, seed=0)
    result = v.evaluate(net, net, test)
    assert result == {"shd": 0, "precision": 1.0, "recall": 1.0, "cpt_agreement": 1.0,
                      "optimum_hamming": 0, "n_edges": len(net.edges()), "accuracy": 1.0}


def test_shd_precision_recall_on_known_graphs():
    truth = chain_net()                                   # A->B, B->C
    reversed_edge = L.TableNet(("A", "B", "C"), ((1,), (), (1,)),
                               (np.array([1, 0]), np.array([1]), np.array([1, 0])))
    assert v.structural_hamming_distance(truth, reversed_edge) == 1
    assert v.edge_precision_recall(truth, reversed_edge) == (0.5, 0.5)
    empty = L.TableNet(("A", "B", "C"), ((), (), ()), (np.array([1]), np.array([1]), np.array([0])))
    assert v.structural_hamming_distance(truth, empty) == 2
    assert v.edge_precision_recall(truth, empty) == (1.0, 0.0)
    extra = L.TableNet(("A", "B", "C"), ((), (0,), (0, 1)),
                       (np.array([1]), np.array([0, 1]), np.array([1, 1, 0, 0])))
    assert v.structural_hamming_distance(truth, extra) == 1
    assert v.edge_precision_recall(truth, extra) == (2 / 3, 1.0)
    # the extra parent A of C is irrelevant in that table: same swap semantics
    assert v.cpt_agreement(truth, extra) == 1.0


def test_cpt_agreement_and_optimum_of_a_reversed_net():
    truth = L.TableNet(("A", "B", "C"), ((), (), ()), (np.array([1]), np.array([0]), np.array([1])))
    opposite = L.TableNet(("A", "B", "C"), ((), (), ()), (np.array([0]), np.array([1]), np.array([0])))
    assert v.cpt_agreement(truth, opposite) == 0.0
    assert v.optimum_hamming(truth, opposite) == 3
    missing = L.TableNet(("A", "B", "C"), ((), (), ()), (np.array([1]), np.array([-1]), np.array([1])))
    assert v.optimum_hamming(truth, missing) == 1
    assert v.cpt_agreement(truth, missing) == pytest.approx(2 / 3)
    comps = L.Comparisons([[1, 1, 1]], [[1, 0, 1]], ("A", "B", "C"))
    assert v.pairwise_accuracy(missing, comps) == 0.5


def test_metrics_accept_a_reordered_dict_and_reject_other_attributes():
    net = v.planted_cpnet(5, 2, seed=1)
    spec = net.to_dict()
    reordered = {key: dict(reversed(list(value.items()))) for key, value in spec.items()}
    assert v.structural_hamming_distance(net, reordered) == 0
    assert v.cpt_agreement(net, reordered) == 1.0
    other = v.planted_cpnet(5, 2, seed=1, names=["Q1", "Q2", "Q3", "Q4", "Q5"])
    with pytest.raises(InputError):
        v.evaluate(net, other)
    with pytest.raises(InputError, match="attributes"):
        v.pairwise_accuracy(net, v.sample_swaps(other, 10, seed=0))


# ---------------------------------------------------------------------- consistency learner
@pytest.mark.parametrize("seed", range(5))
def test_consistency_learner_recovers_the_net_from_all_swaps(seed):
    net = v.planted_cpnet(5, 2, seed=seed)
    every_swap = v.sample_swaps(net, 5 * 16, seed=seed)
    learned = L.learn_consistent_cpnet(every_swap, max_parents=2, as_cpnet=False)
    assert v.structural_hamming_distance(net, learned) == 0
    assert v.cpt_agreement(net, learned) == 1.0


@pytest.mark.parametrize("seed", range(5))
def test_consistency_learner_entails_every_training_swap(seed):
    net = v.planted_cpnet(9, 2, seed=seed)
    train = v.sample_swaps(net, 60, seed=seed)
    learned = L.learn_consistent_cpnet(train, max_parents=2, as_cpnet=False)
    assert learned.diagnostics["consistent"]
    assert all(len(p) <= 2 for p in learned.parents)
    assert (learned.orient(train.better, train.worse) == 1).all()


def test_consistency_learner_reproduces_general_pairs_in_its_placement_order():
    net = v.planted_cpnet(7, 2, seed=3)
    train = v.sample_ranking(net, 15, seed=0, extension="lexicographic")
    learned = L.learn_consistent_cpnet(train, as_cpnet=False)
    verdict = learned.orient(train.better, train.worse, order=learned.diagnostics["order"])
    assert (verdict == 1).all()


def test_consistency_learner_tolerates_noise_when_asked():
    net = v.planted_cpnet(9, 2, seed=11)
    train = v.flip_comparisons(v.sample_swaps(net, 1500, seed=0), 0.1, seed=0)
    strict = L.learn_consistent_cpnet(train, max_parents=2, as_cpnet=False)
    tolerant = L.learn_consistent_cpnet(train, max_parents=2, tolerance=0.2, as_cpnet=False)
    assert not strict.diagnostics["consistent"]
    assert v.structural_hamming_distance(net, tolerant) < v.structural_hamming_distance(net, strict) \
        or v.structural_hamming_distance(net, tolerant) == 0
    assert v.cpt_agreement(net, tolerant) >= 0.95


def test_consistency_learner_with_zero_parents_and_bad_options():
    net = v.planted_cpnet(6, 2, seed=0)
    train = v.sample_swaps(net, 100, seed=0)
    flat = L.learn_consistent_cpnet(train, max_parents=0, as_cpnet=False)
    assert not flat.edges()
    for bad in (6, -1, 1.5, True):
        with pytest.raises(LearningError, match="max_parents"):
            L.learn_consistent_cpnet(train, max_parents=bad)
    with pytest.raises(LearningError, match="tolerance"):
        L.learn_consistent_cpnet(train, tolerance=0.7)
    with pytest.raises(LearningError):
        L.learn_consistent_cpnet([[0, 1]])
    with pytest.raises(LearningError, match="attributes"):
        L.fit_learner("consistency", L.to_preference_database(train), attributes=["P1", "P2", "P3", "P4", "P5", "P6"])
    with pytest.raises(LearningError, match="unknown learner"):
        L.fit_learner("oracle", L.to_preference_database(train))


# ---------------------------------------------------------------------- experiments and plots
def test_learning_curve_with_the_consistency_learner():
    frame = v.learning_curve([20, 190], n_nets=3, n_variables=6, design="swap", learners=("consistency",),
                             n_test=100, seed=1)
    assert len(frame) == 6 and set(frame["size"]) == {20, 190}
    big = frame[frame["size"] == 190]
    assert (big["shd"] == 0).all() and (big["accuracy"] == 1.0).all()
    assert frame[frame["size"] == 20]["accuracy"].mean() < 1.0
    again = v.learning_curve([20, 190], n_nets=3, n_variables=6, design="swap", learners=("consistency",),
                             n_test=100, seed=1)
    assert frame.drop(columns="seconds").equals(again.drop(columns="seconds"))
    with pytest.raises(InputError):
        v.learning_curve([10], noise=0.9)
    with pytest.raises(LearningError):
        v.learning_curve([10], learners=("nope",))


def test_leave_one_out_and_bootstrap_on_a_small_scored_set():
    net = v.planted_cpnet(6, 1, seed=2)
    comps = v.sample_ranking(net, 8, seed=0, extension="lexicographic")
    ranked = np.array([comps.better[0]] + [comps.worse[i] for i in range(7)])
    scores = np.arange(8, 0, -1)
    attributes = net.variables
    loo = v.leave_one_out(ranked, scores, attributes, learners=("consistency",))
    assert len(loo) == 8 and (loo["n_train"] == 21).all() and (loo["n_test"] == 7).all()
    assert loo["accuracy"].between(0, 1).all()
    freq = v.bootstrap_edge_frequencies(ranked, scores, attributes, learner="consistency", n_resamples=20, seed=0)
    assert freq.shape == (6, 6) and freq.attrs["n_used"] == 20
    assert ((freq.to_numpy() >= 0) & (freq.to_numpy() <= 1)).all()
    assert np.diagonal(freq.to_numpy()).sum() == 0
    with pytest.raises(InputError, match="distinct"):
        v.leave_one_out(np.vstack([ranked, ranked[:1]]), np.arange(9), attributes)
    with pytest.raises(InputError, match="shape"):
        v.bootstrap_edge_frequencies(ranked[:, :5], scores, attributes)


def test_plots_return_figures():
    import matplotlib.pyplot as plt

    frame = v.learning_curve([10, 40], n_nets=2, n_variables=5, design="swap", learners=("consistency",),
                             n_test=30, seed=0)
    fig = v.plot_learning_curves(frame)
    assert len(fig.axes) == 4
    plt.close(fig)
    with pytest.raises(InputError):
        v.plot_learning_curves(frame, metrics=("nothing",))
    net = v.planted_cpnet(4, 1, seed=0)
    table = v.bootstrap_edge_frequencies(
        np.array([[0, 0, 0, 0], [1, 0, 0, 0], [1, 1, 0, 0], [1, 1, 1, 1]]), [4, 3, 2, 1], net.variables,
        learner="consistency", n_resamples=5, seed=0)
    fig = v.plot_edge_stability({"consistency": table})
    plt.close(fig)


def test_errata_are_collected_with_unique_keys():
    keys = list(errata.table("validation").index)
    assert "validation-noise" in keys
    assert all(key.startswith("validation-") for key in keys)
    assert "learning-consistency-learner-nonswap" in errata.table("learning.consistency").index
    assert issubclass(InputError, CpnetLabError)


def test_learning_curve_bad_size_names_its_index():
    with pytest.raises(InputError, match=r"sizes\[1\] must be >= 1, got -1"):
        v.learning_curve([10, -1], n_nets=1)


def _smallest_first_kahn(net):
    """Literal oracle of the canonical order: repeatedly take the smallest variable whose parents are placed."""
    placed = []
    while len(placed) < net.n:
        ready = [i for i in range(net.n) if i not in placed and set(net.parents[i]) <= set(placed)]
        placed.append(min(ready))
    return tuple(placed)


@pytest.mark.parametrize("seed", range(8))
def test_canonical_order_is_the_smallest_first_topological_order(seed):
    net = v.planted_cpnet(9, 3, seed=seed)
    order = net.order()
    assert order == _smallest_first_kahn(net)
    position = {var: i for i, var in enumerate(order)}
    assert all(position[p] < position[c] for p, c in net.edges())


@pytest.mark.parametrize("judgments, match", [
    ("4321", "judgments must be"),
    ([True, False, True, False], "must be numbers"),
    ([1.0, float("nan"), 2.0, 3.0], "finite"),
    (np.array([[0, 1], [2, 7]]), "index the 4 outcomes"),
    (np.zeros((3, 3), dtype=int), r"\(m, 2\) integer array"),
])
def test_stability_refuses_bad_judgments(judgments, match):
    from cpnet_lab.errors import InputError
    outcomes = np.array([[1, 1, 0], [1, 0, 0], [0, 1, 1], [0, 0, 1]])
    with pytest.raises(InputError, match=match):
        v.leave_one_out(outcomes, judgments, ("A", "B", "C"), learners=("consistency",))


def test_intransitive_judgments_are_used_as_given():
    outcomes = np.array([[1, 1, 0], [1, 0, 0], [0, 1, 1]])
    cycle = np.array([[0, 1], [1, 2], [2, 0]])
    loo = v.leave_one_out(outcomes, cycle, ("A", "B", "C"), learners=("consistency",))
    assert loo["n_test"].tolist() == [2, 2, 2] and loo["n_train"].tolist() == [1, 1, 1]


def _toy_curves():
    import pandas as pd

    rows = []
    for li, learner in enumerate(("alg2", "consistency")):
        for di, design in enumerate(("ranking", "swap")):
            for ni, noise in enumerate((0.0, 0.1)):
                for size in (10, 40, 100):
                    for net in range(3):
                        value = ((7 * li + 5 * di + 3 * ni + size + 11 * net) ** 2 % 97) / 97
                        rows.append({"learner": learner, "design": design, "noise": noise, "size": size,
                                     "net": net, "precision": value, "recall": 1 - value, "accuracy": value / 2,
                                     "optimum_hamming": 9 * value, "shd": round(36 * value)})
    return pd.DataFrame(rows)


def test_curve_verdict_ranges_are_the_extreme_cell_means():
    frame = _toy_curves()
    verdict = v.curves.curve_verdict(frame, n_variables=7)
    assert "alg2_vote" not in set(verdict["learner"])          # no such runs: its quantities are left out
    for row in verdict.itertuples():
        if row.cells == 0:
            continue
        part = frame[frame["learner"] == row.learner]
        if "swaps" in row.quantity:
            part = part[part["design"] == "swap"]
        elif "rankings" in row.quantity:
            part = part[part["design"] == "ranking"]
        if "size 100" in row.quantity:
            part = part[part["size"] == 100]
        elif "size 40" in row.quantity:                        # the size closest to the paper's 45
            part = part[part["size"] == 40]
        metric = {"precision": "precision", "recall": "recall", "accuracy": "accuracy",
                  "optimum": "optimum_hamming", "SHD": "shd"}
        column = next(c for word, c in metric.items() if word in row.quantity)
        means = [part[(part.design == d) & (part.noise == n) & (part["size"] == s)][column].mean()
                 for d, n, s in set(zip(part.design, part.noise, part["size"]))]
        assert row.cells == len(means)
        assert row.low == pytest.approx(min(means)) and row.high == pytest.approx(max(means))
    reference = verdict.set_index("learner")
    assert reference.loc["(random optimum)", "low"] == 3.5
    assert reference.loc["(any)", "high"] == 21


@pytest.mark.parametrize("change, fragment", [
    (lambda f: f.drop(columns="design"), "design"),
    (lambda f: f.drop(columns="shd"), "shd"),
    (lambda f: f.iloc[:0], "no rows"),
])
def test_curve_verdict_refuses_frames_it_cannot_read(change, fragment):
    with pytest.raises(InputError, match=fragment):
        v.curves.curve_verdict(change(_toy_curves()))


@pytest.mark.parametrize("n_variables", [0, True, "9"])
def test_curve_verdict_refuses_bad_variable_counts(n_variables):
    with pytest.raises(InputError, match="n_variables"):
        v.curves.curve_verdict(_toy_curves(), n_variables=n_variables)
