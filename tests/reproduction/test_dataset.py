"""The reconstructed data set reproduces Fig. 6, Table 2 and the optimum; feasibility is one definition."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cpnet_lab.errors import InputError
from cpnet_lab.learning import EvidenceCounts, PreferenceDatabase, learn, learn_cpt
from cpnet_lab.reproduction import dataset as D
from cpnet_lab.reproduction import feasibility as F
from cpnet_lab.reproduction import search as S


def test_data_set_contains_table1_and_respects_the_printed_orders():
    assert len(set(D.OUTCOMES)) == 10 and set(D.TABLE1_OUTCOMES) <= set(D.OUTCOMES)
    db = D.database()
    assert len(db) == 45 and D.orders_hold(db) == []
    named = dict(zip(D.NAMES, D.OUTCOMES))
    assert all(named[k] == v for k, v in D.FIG4.items())
    assert {frozenset(p) for p in D.JUDGMENTS} == {frozenset((a, b)) for i, a in enumerate(D.NAMES)
                                                    for b in D.NAMES[i + 1:]}
    assert list(D.SCORES) == list(D.wins()) and list(D.SCORES) == sorted(D.SCORES, reverse=True)
    assert D.SEEDS == tuple(3000 + int(c, 2) for c in D.OUTCOMES)


@pytest.mark.parametrize("kind, alphas", [("judgments", (D.ALPHA1, D.ALPHA2)),
                                          ("ranking", (D.RANKING_ALPHA1, D.RANKING_ALPHA2))])
def test_literal_learner_reproduces_the_paper(kind, alphas):
    check = D.check_reproduction(D.database(kind), *alphas)
    assert check.ok, check
    assert check.optimum == D.PAPER_OPTIMUM == "000001111"


def test_window_is_the_one_in_the_errata_and_contains_the_recommended_point():
    window = D.reproduction_window(D.database())
    assert window.rectangles == [(Fraction(0), Fraction(8, 15), Fraction(2, 3), Fraction(3, 4))]
    assert window.recommended() == (D.ALPHA1, D.ALPHA2)
    assert f"{window.area:.4f}" == "0.0444"
    text = " ".join(e.ours for e in D.ERRATA)
    assert "α1 in [0, 8/15) and α2 in [2/3, 3/4) (area 0.0444)" in text


def _cells(counts):
    a1, a2 = F.breakpoints(counts)
    e1, e2 = a1 + [Fraction(1)], a2 + [Fraction(1)]
    return [((l1 + h1) / 2, (l2 + h2) / 2) for l1, h1 in zip(e1, e1[1:]) for l2, h2 in zip(e2, e2[1:])]


def test_window_agrees_with_check_reproduction_on_every_cell_and_a_grid():
    db = D.database()
    counts = EvidenceCounts(db)
    window = D.reproduction_window(counts)
    for a1, a2 in _cells(counts):
        assert window.contains(a1, a2) == D.check_reproduction(counts, float(a1), float(a2)).ok
    for a1 in np.linspace(0, 1, 11):
        for a2 in np.linspace(0.5, 0.99, 15):
            assert window.contains(a1, a2) == D.check_reproduction(counts, a1, a2).ok, (a1, a2)


def test_the_review_set_with_a_cycle_step_is_feasible():
    """A ranking whose Fig. 6 needs Alg. 2's cycle removal (P1 -> P6 ties P6 -> P1) is feasible."""
    ranking = S.START
    window = D.reproduction_window(ranking)
    assert window
    a1, a2 = window.recommended()
    learned = learn(PreferenceDatabase.from_ranking(list(ranking)), a1, a2)
    assert learned.structure.dropped and D.check_reproduction(ranking, a1, a2).ok


def _random_db(seed, k=8):
    rng = np.random.default_rng(seed)
    codes = [format(int(v), "09b") for v in rng.choice(512, size=k - 5, replace=False)]
    codes = list(dict.fromkeys(list(D.TABLE1_OUTCOMES) + codes))
    order = list(rng.permutation(len(codes)))
    return PreferenceDatabase.from_ranking([codes[i] for i in order])


@pytest.mark.slow
@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_property_window_equals_check_on_random_sets(seed):
    db = _random_db(seed)
    counts = EvidenceCounts(db)
    distance = D.reproduction_distance(counts)
    window = distance.window
    assert (distance.violations == 0) == bool(window)
    for a1, a2 in _cells(counts)[::3]:
        assert window.contains(a1, a2) == D.check_reproduction(counts, float(a1), float(a2)).ok


@pytest.mark.slow
@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_property_window_on_random_judgments_containing_table1(seed):
    """Random non-transitive judgments with the printed orders: window and check agree."""
    rng = np.random.default_rng(seed)
    state = S._start(rng, 5, S.planned_likeness, None)
    flips = [p for p in range(45) if p not in S._fixed_pairs(state.codes)]
    wins = list(state.first_wins)
    for p in rng.choice(flips, size=8, replace=False):
        wins[p] = not wins[p]
    db = S.judgment_database(state.codes, S.SearchState(state.codes, tuple(wins)).judgments())
    counts = EvidenceCounts(db)
    window = D.reproduction_window(counts)
    for a1, a2 in _cells(counts)[::4]:
        assert window.contains(a1, a2) == D.check_reproduction(counts, float(a1), float(a2)).ok


def test_alpha_free_part_is_learn_cpt():
    """The window's Alg. 3 step is the learner's learn_cpt on Fig. 6's parents (no second Alg. 3)."""
    db = D.database()
    learned = learn(db, D.ALPHA1, D.ALPHA2)
    assert learned.cpt.rows == learn_cpt(db, D.FIG6_PARENTS).rows
    assert F._alpha_free_problems(db, learned.cpt.options) == 0


def test_check_reports_what_is_wrong():
    check = D.check_reproduction(D.database(), D.ALPHA1, 0.9)
    assert not check.ok and check.violations >= 1 and check.missing_edges
    bad = D.check_reproduction(["111111111", "000000111", "000001111", "111110000", "111100000"], 0.2, 0.7)
    assert "000000111 is not judged better than 111111111" in bad.order_problems and not bad.orders_ok
    assert D.orders_hold(["111111111", "000000111"])[0] == "000000111 must rank above 111111111"
    with pytest.raises(InputError, match="best-first ranking"):
        D.check_reproduction("000001111", 0.2, 0.7)
    with pytest.raises(InputError, match="strict=True"):
        D.reproduction_window(D.database(), strict=False)


def test_search_is_seeded_and_short_runs_are_deterministic():
    a = S.search_dataset(seed=1, iterations=15, refine_iterations=5, recordings=False, draws=50)
    b = S.search_dataset(seed=1, iterations=15, refine_iterations=5, recordings=False, draws=50)
    assert a.codes == b.codes and (a.judgments == b.judgments).all() and a.violations == b.violations
    assert set(D.TABLE1_OUTCOMES) <= set(a.codes) and len(set(a.codes)) == 10
    fixed = S._fixed_pairs(a.codes)
    db = S.judgment_database(a.codes, a.judgments)
    assert D.orders_hold(db) == [] and len(fixed) == len(D.REQUIRED_ORDERS) == 4


@pytest.mark.parametrize("kwargs, fragment", [
    ({"iterations": 0}, "iterations must be positive"),
    ({"iterations": 2.5}, "iterations must be an integer"),
    ({"refine_iterations": -1}, "refine_iterations must be an integer >= 0"),
    ({"draws": True}, "draws must be an integer"),
    ({"start": ("000001111",) * 10}, "start must be distinct codes"),
])
def test_search_bad_input(kwargs, fragment):
    with pytest.raises(InputError, match=fragment):
        S.search_dataset(recordings=False, **kwargs)


def test_one_annealing_loop_finds_a_minimum():
    rng = np.random.default_rng(0)
    best, energy, info = S.anneal(10, lambda x: (float(x * x), x), lambda x, r: x + int(r.choice([-1, 1])),
                                  300, 5.0, rng)
    assert best == 0 and energy == 0.0 and info == 0


def test_raw_recordings_listing():
    rows = D.raw_recordings()
    assert [r[2] for r in rows] == list(D.OUTCOMES)
    assert rows[0][0] == f"learn10_{D.NAMES[0]}.json"
    assert {r[1]: r[2] for r in rows}["T1"] == D.FIG4["T1"]
    with pytest.raises(InputError, match="kind must be one of"):
        D.stored("scores")


def test_pipeline_erratum_states_the_computed_window_and_thresholds():
    from cpnet_lab.reproduction import pipeline

    window = D.reproduction_window(D.database())
    (a1_low, a1_high, a2_low, a2_high), = window.rectangles
    text = pipeline.ERRATA[0].ours
    assert f"ALPHA1 = {D.ALPHA1}, ALPHA2 = {D.ALPHA2}" in text
    assert f"α1 in [{a1_low}, {a1_high}), α2 in [{a2_low}, {a2_high})" in text
