"""The reconstructed data set reproduces Fig. 6, Table 2 and the optimum; the search is seeded."""

import numpy as np
import pytest

from cpnet_lab.reproduction import dataset as D
from cpnet_lab.learning import core as L
from cpnet_lab.errors import InputError


def test_data_set_contains_table1_and_respects_the_orders():
    assert len(set(D.OUTCOMES)) == 10
    assert set(D.TABLE1_OUTCOMES) <= set(D.OUTCOMES)
    assert D.orders_hold(D.OUTCOMES) == []
    named = dict(zip(D.NAMES, D.OUTCOMES))
    assert all(named[k] == v for k, v in D.FIG4.items())
    assert list(D.SCORES) == sorted(D.SCORES, reverse=True)
    assert len(D.database()) == 45


def test_literal_learner_reproduces_the_paper():
    check = D.check_reproduction(D.OUTCOMES, D.ALPHA1, D.ALPHA2)
    assert check.ok, check
    assert check.optimum == D.PAPER_OPTIMUM == "000001111"


def _grid_inside(segment, k=4):
    a1_low, a1_high, a2_low, a2_high = segment
    return [(a1_low + (a1_high - a1_low) * i / k, a2_low + (a2_high - a2_low) * j / k)
            for i in range(k) for j in range(k)]


def test_reproduction_holds_on_the_window():
    segments = D.reproduction_window()
    assert segments
    for segment in segments:
        for alpha1, alpha2 in _grid_inside(segment):
            assert D.check_reproduction(D.OUTCOMES, alpha1, alpha2).ok, (alpha1, alpha2)
    assert any(s[0] <= D.ALPHA1 < s[1] and s[2] <= D.ALPHA2 < s[3] for s in segments)


def test_outside_the_window_the_structure_changes():
    segments = D.reproduction_window()
    a1_low, a1_high, a2_low, a2_high = max(segments, key=lambda s: s[3] - s[2])
    alpha1 = (a1_low + a1_high) / 2
    assert not D.check_reproduction(D.OUTCOMES, alpha1, a2_high).structure_ok
    assert not D.check_reproduction(D.OUTCOMES, alpha1, a2_high + 0.01).structure_ok
    if a2_low > 0:
        assert not D.check_reproduction(D.OUTCOMES, alpha1, a2_low - 1e-9).structure_ok
    # past the largest alpha1 of the window a child of Fig. 6 is no longer comparable
    top = max(s[1] for s in segments)
    assert not D.check_reproduction(D.OUTCOMES, top, D.ALPHA2).structure_ok


def test_window_agrees_with_the_learner_on_a_grid():
    """The window is exact up to cycle-dropped extras: inside -> Fig. 6; Fig. 6 outside
    only where an extra dependency was dropped for a cycle."""
    from cpnet_lab.learning.core import learn
    counts = L.EvidenceCounts(D.database())
    segments = D.reproduction_window()
    for alpha1 in np.linspace(0, 1, 21):
        for alpha2 in np.linspace(0.5, 1, 51):
            inside = any(s[0] <= alpha1 < s[1] and s[2] <= alpha2 < s[3] for s in segments)
            learned = learn(counts, alpha1, alpha2)
            fig6 = learned.parents == D.FIG6_PARENTS
            if inside:
                assert fig6, (alpha1, alpha2)
            elif fig6:
                assert learned.structure.dropped, (alpha1, alpha2)


def test_structure_margin_agrees_with_the_learner():
    counts = L.EvidenceCounts(D.database())
    violations, margin, alpha1, low, high = D._structure_margin(counts)
    assert violations == 0 and margin > 0
    assert low <= D.ALPHA2 < high or any(seg[2] <= D.ALPHA2 < seg[3]
                                         for seg in D.reproduction_window())
    rows = np.array([D._bits(o) for o in D.OUTCOMES])
    assert D._table2_violations(rows) == (0, 0.0)


def test_search_is_seeded_and_short_runs_are_deterministic():
    a = D.search_dataset(seed=1, iterations=40)
    b = D.search_dataset(seed=1, iterations=40)
    assert (a.ranking, a.violations, a.plausibility) == (b.ranking, b.violations, b.plausibility)
    assert set(D.TABLE1_OUTCOMES) <= set(a.ranking) and len(set(a.ranking)) == 10
    with pytest.raises(InputError, match="iterations must be positive"):
        D.search_dataset(iterations=0)


def test_comfort_and_plausibility():
    assert D.comfort("000001111") > D.comfort("010101010")
    assert D.plausibility(["000000000", "010101010"]) == 1.0
    assert D.plausibility(["010101010", "000000000"]) == -1.0
    assert -1 <= D.plausibility(D.OUTCOMES) <= 1
    with pytest.raises(InputError):
        D.plausibility(["000000000"])


def test_raw_recordings_listing():
    rows = D.raw_recordings()
    assert [r[2] for r in rows] == list(D.OUTCOMES)
    assert rows[0][0] == f"learn10_{D.NAMES[0]}.json" and rows[-1][1] == "T2"
    assert {r[1]: r[2] for r in rows}["T1"] == D.FIG4["T1"]


def test_plausibility_score_is_documented_sum():
    score = D.plausibility_score(D.OUTCOMES)
    assert score.tau == pytest.approx(D.plausibility(D.OUTCOMES))
    assert score.optimum_rank == D.OUTCOMES.index(D.PAPER_OPTIMUM) + 1
    assert score.optimum_term == pytest.approx((10 - score.optimum_rank) / 9)
    area = sum((s[1] - s[0]) * (s[3] - s[2]) for s in D.reproduction_window())
    assert score.window_area == pytest.approx(area) and area > 0
    assert score.window_term == pytest.approx(min(1.0, area / D.WINDOW_FULL_AREA))
    assert score.total == pytest.approx(score.tau + score.optimum_term + score.window_term)
    assert D.SEARCH_SCORE == pytest.approx(score.total, abs=5e-4)
    assert D.optimum_rank(["111111111", "000001111"]) == 2
    assert D.optimum_rank(["111111111"]) == 2                 # absent: one past the end


def test_refinement_keeps_feasibility_and_never_lowers_the_score():
    start = D.search_dataset(seed=3, iterations=30)
    refined = D.search_dataset(seed=3, iterations=30, refine_iterations=30)
    assert refined.phase1_ranking == start.ranking
    if start.violations == 0:
        assert refined.violations == 0
        assert refined.score.total >= start.score.total
    with pytest.raises(InputError, match="refine_iterations"):
        D.search_dataset(iterations=5, refine_iterations=-1)
    with pytest.raises(InputError, match="optimum_weight"):
        D.search_dataset(iterations=5, optimum_weight=float("nan"))


def test_recommended_alpha1_is_the_window_centre():
    (low, high, _, _), = D.reproduction_window()
    assert abs(D.ALPHA1 - (low + high) / 2) < 0.01
