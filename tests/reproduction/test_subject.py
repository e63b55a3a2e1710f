"""The synthetic subject: human-likeness from recordings, Bradley-Terry judgments, and the targets."""

import numpy as np
import pytest

from cpnet_lab.errors import InputError
from cpnet_lab.synthetic import simulate
from cpnet_lab.reproduction import dataset as D
from cpnet_lab.reproduction import recorded_trajectories, load_data
from cpnet_lab.reproduction.search import TARGETS, planned_likeness
from cpnet_lab.reproduction.subject import Subject, human_likeness, minimum_jerk_points, summarise


def test_minimum_jerk_reach_scores_zero_and_encodes_on_the_p5_boundary():
    target = np.array([0.3, -0.2, 0.1])
    points = minimum_jerk_points(target)
    assert human_likeness(points) == pytest.approx(0.0, abs=1e-9)
    radius = np.linalg.norm(points[1:10], axis=1)
    reference = np.arange(1, 10) / 10 * np.linalg.norm(target)
    bits = np.sign(np.round(radius - reference, 12))
    assert bits.tolist() == [-1, -1, -1, -1, 0, 1, 1, 1, 1]      # 0000?1111


def test_likeness_of_recordings_is_close_to_the_planned_likeness():
    recording = simulate.simulate_reach("000001111", seed=D.SEEDS[0])
    assert abs(human_likeness(recording.trajectory) - planned_likeness("000001111")) < 10.0


def test_bradley_terry_probabilities_likelihood_and_fit():
    subject = Subject(10.0)
    assert subject.probability(10.0, 0.0) == pytest.approx(1 / (1 + np.exp(-1)))
    h = np.array([0.0, -10.0, -40.0])
    many = subject.judge(h, rng=3, draws=20000)
    assert many.mean(axis=0) == pytest.approx(subject.probability(h[[0, 0, 1]], h[[1, 2, 2]]), abs=0.02)
    judged = [(0, 1), (0, 2), (2, 1)]
    assert subject.log_likelihood(h, judged) == pytest.approx(
        np.log(subject.probability(0, -10)) + np.log(subject.probability(0, -40))
        + np.log(subject.probability(-40, -10)))
    assert subject.agreement(h, judged) == pytest.approx(2 / 3)
    h = np.linspace(0, -60, 6)
    draws = Subject(7.0).judge(h, rng=1, draws=400).ravel()
    i, j = (np.tile(k, 400) for k in np.triu_indices(6, 1))
    pairs = np.stack([np.where(draws, i, j), np.where(draws, j, i)], axis=1)
    assert Subject(1.0).fit(h, pairs).scale == pytest.approx(7.0, rel=0.15)


@pytest.mark.parametrize("scale", [0, -1.0, float("nan"), "15", True])
def test_bad_scale(scale):
    with pytest.raises(InputError, match="Subject scale"):
        Subject(scale)


@pytest.mark.parametrize("h, judgments, fragment", [
    ("abc", [(0, 1)], "must be numbers"),
    ([1.0, float("inf")], [(0, 1)], "must be finite"),
    ([1.0, 2.0], [(0, 0)], "distinct indices"),
    ([1.0, 2.0], [(0, 5)], "distinct indices"),
    ([1.0, 2.0], [("a", "b")], "index pairs"),
])
def test_bad_scores_and_judgments(h, judgments, fragment):
    with pytest.raises(InputError, match=fragment):
        Subject(10.0).log_likelihood(h, judgments)


@pytest.fixture(scope="module")
def shipped():
    data = load_data("raw")
    recorded = recorded_trajectories("raw")
    h = np.array([human_likeness(t) for t in recorded.trajectories])
    index = {n: k for k, n in enumerate(recorded.names)}
    judgments = [(index[b], index[w]) for b, w in data.judgments]
    return summarise(D.SUBJECT, h, judgments, recorded.patterns.index(D.PAPER_OPTIMUM)), h, judgments


def test_subject_targets_is_the_same_computation(shipped):
    targets = D.subject_targets("raw")
    assert targets.summary == shipped[0] and targets.source == "raw"
    assert targets.table()["met"].all()
    assert targets.frame["wins"].sum() == 45


def test_the_three_targets_hold_on_the_shipped_recordings_and_judgments(shipped):
    summary, h, judgments = shipped
    assert summary.optimum_wins >= TARGETS["optimum_wins"]
    assert summary.agreement >= TARGETS["agreement"]
    assert summary.percentile >= TARGETS["percentile"]
    assert int(np.argmax(h)) == [o for o in D.OUTCOMES].index(D.PAPER_OPTIMUM)   # the most human-like


def test_errata_numbers_are_the_computed_ones(shipped):
    summary, h, judgments = shipped
    text = " ".join(e.ours for e in D.ERRATA)
    fit = D.SUBJECT.fit(h, judgments)
    for fragment in (f"the optimum wins {summary.optimum_wins} of its 9",
                     f"{round(summary.agreement * 45)} of the 45 judgments ({summary.agreement:.0%})",
                     f"log-likelihood {summary.log_likelihood:.2f} is at percentile {summary.percentile:.0f} of 2,000",
                     f"wins and human-likeness {summary.kendall_tau:.2f}",
                     f"noise scale of the judgments is {fit.scale:.1f} mm"):
        assert fragment in text, fragment
    ranking = D.database("ranking")
    wins = sum(1 for b, _ in ranking.pairs() if b == D.PAPER_OPTIMUM)
    assert f"ranks 000001111 {D.RANKING_OUTCOMES.index(D.PAPER_OPTIMUM) + 1}th of 10, so the optimum wins " \
           f"{wins} of its 9" in text
