"""The robustness study counts what the learners give on simulated subjects."""

import numpy as np
import pytest

from cpnet_lab.errors import InputError
from cpnet_lab.learning import PreferenceDatabase, learn
from cpnet_lab.reproduction import SUBJECT, human_likeness, orders_hold, recorded_trajectories
from cpnet_lab.reproduction.feasibility import check_learned
from cpnet_lab.rng import make_rng
from cpnet_lab.validation import plots, robustness


@pytest.fixture(scope="module")
def small():
    return robustness.robustness_study(6, seed=3, grid_step=0.1)


def test_frequencies_match_the_learner_on_the_same_subjects(small):
    recorded = recorded_trajectories("auto")
    codes = list(recorded.patterns)
    h = np.array([human_likeness(t) for t in recorded.trajectories])
    first = SUBJECT.judge(h, make_rng(3), draws=6)
    i, j = np.triu_indices(10, 1)
    for a, alpha1 in enumerate(small.alpha1[:6]):
        for b, alpha2 in enumerate(small.alpha2[5:9], start=5):
            hits, missed = 0, 0
            for s in range(6):
                db = PreferenceDatabase([codes[x] for x in np.where(first[s], i, j)],
                                        [codes[x] for x in np.where(first[s], j, i)])
                c = check_learned(learn(db, alpha1, alpha2), db)
                hits += c.structure_ok and c.table2_ok and c.optimum_ok
                missed += len(c.missing_edges) + len(c.extra_edges)
            assert small.frequency[a, b] == pytest.approx(hits / 6)
            assert small.mean_mismatches[a, b] == pytest.approx(missed / 6)
    assert (small.frequency <= small.structure_frequency + 1e-12).all()
    assert 0 <= small.table2_share <= 1 and 0 <= small.orders_share <= 1
    assert list(small.consistency.columns) == ["Fig. 6", "Table 2", "optimum", "all three"]


def test_plot_and_table(small):
    fig = plots.plot_robustness(small)
    assert len(fig.axes) == 4 and "misses Fig. 6" in fig.axes[0].get_title()
    assert small.table().shape == (3, 5)


@pytest.mark.parametrize("kwargs, fragment", [({"n_subjects": 0}, "n_subjects"), ({"n_subjects": True}, "n_subjects"),
                                              ({"grid_step": 0}, "grid_step"), ({"grid_step": "0.1"}, "grid_step"),
                                              ({"noise_scale": 0}, "noise_scale"), ({"noise_scale": "5"}, "noise_scale"),
                                              ({"noise_scale": True}, "noise_scale"),
                                              ({"noise_scale": float("nan")}, "noise_scale")])
def test_bad_input(kwargs, fragment):
    with pytest.raises(InputError, match=fragment):
        robustness.robustness_study(**kwargs)


def test_noise_scale_changes_the_subjects(small):
    assert small.noise_scale == SUBJECT.scale
    quiet = robustness.robustness_study(6, seed=3, grid_step=0.1, noise_scale=SUBJECT.scale / 4)
    assert quiet.noise_scale == SUBJECT.scale / 4
    recorded = recorded_trajectories("auto")
    codes = list(recorded.patterns)
    h = np.array([human_likeness(t) for t in recorded.trajectories])
    first = type(SUBJECT)(SUBJECT.scale / 4).judge(h, make_rng(3), draws=6)
    i, j = np.triu_indices(10, 1)
    orders = [orders_hold(PreferenceDatabase([codes[x] for x in np.where(first[s], i, j)],
                                                        [codes[x] for x in np.where(first[s], j, i)]))
              for s in range(6)]
    assert quiet.orders_share == pytest.approx(sum(not o for o in orders) / 6)
