"""The alpha explorer: the pure render function and the headless sliders."""


import matplotlib.pyplot as plt
import pytest

from cpnet_lab.reproduction import dataset
from cpnet_lab.learning import core as learning
from cpnet_lab.reproduction import explorer as widgets
from cpnet_lab.errors import LearningError
from cpnet_lab.reproduction.plots import PHASE_CLASSES


@pytest.fixture(scope="module")
def counts():
    return learning.EvidenceCounts(dataset.database())


def test_render_is_the_learner_drawn(counts):
    rendering = widgets.render(counts, dataset.ALPHA1, dataset.ALPHA2)
    try:
        expected = learning.learn(counts, dataset.ALPHA1, dataset.ALPHA2)
        assert rendering.learned.parents == expected.parents
        assert rendering.optimum == expected.optimum_string == dataset.PAPER_OPTIMUM
        assert rendering.structure == PHASE_CLASSES[0]
        assert rendering.optimum in rendering.figure.axes[0].get_title()
        assert list(rendering.cpt.columns) == ["Variable", "Condition", "Preference", "status",
                                               "printed"]
        assert int(rendering.cpt["printed"].sum()) == len(dataset.TABLE2_ROWS)
        assert len(rendering.cpt) == len(expected.cpt.rows)
    finally:
        plt.close(rendering.figure)


def test_render_follows_thresholds_and_options(counts):
    high = widgets.render(counts, 0.99, 0.99)
    plt.close(high.figure)
    assert high.structure == "no edge"
    assert high.learned.structure.edges == []
    vote = widgets.render(counts, dataset.ALPHA1, dataset.ALPHA2, cpt_rule="pairwise_vote")
    plt.close(vote.figure)
    assert vote.learned.cpt.options.cpt_rule == "pairwise_vote"
    assert vote.optimum == learning.learn(counts, dataset.ALPHA1, dataset.ALPHA2,
                                          cpt_rule="pairwise_vote").optimum_string


def test_render_bad_input(counts):
    with pytest.raises(LearningError, match="alpha1"):
        widgets.render(counts, 1.5, 0.5)
    with pytest.raises(LearningError, match="nonsense"):
        widgets.render(counts, 0.4, 0.5, nonsense=1)
    with pytest.raises(LearningError, match="EvidenceCounts"):
        widgets.render(dataset.database(), 0.4, 0.5)


def test_explorer_sliders_and_rerender():
    explorer = widgets.alpha_explorer(alpha1=0.4, alpha2=0.74, step=0.01)
    for slider, value in ((explorer.alpha1_slider, 0.4), (explorer.alpha2_slider, 0.74)):
        assert (slider.min, slider.max, slider.step) == (0.0, 1.0, 0.01)
        assert slider.continuous_update is False
        assert slider.value == pytest.approx(value)
    assert explorer.renders == 1
    assert explorer.rendering.optimum == dataset.PAPER_OPTIMUM
    explorer.alpha2_slider.value = 0.99
    assert explorer.renders == 2
    assert explorer.rendering.structure == "no edge"
    assert explorer.rendering.learned.structure.alpha2 == pytest.approx(0.99)
    explorer.alpha1_slider.value = 0.2
    assert explorer.renders == 3
    assert explorer.rendering.learned.structure.alpha1 == pytest.approx(0.2)
    assert not plt.get_fignums() or explorer.rendering.figure.number not in plt.get_fignums()
    bundle = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle


def test_explorer_passes_options_and_database():
    db = dataset.database(dataset.OUTCOMES[:6])
    explorer = widgets.alpha_explorer(db, 0.1, 0.6, pair_reading="ordered")
    assert explorer.counts.db is db
    assert explorer.counts.pair_reading == "ordered"
    assert explorer.rendering.learned.structure.options.pair_reading == "ordered"


@pytest.mark.parametrize("kwargs", [{"alpha1": 1.5}, {"alpha2": float("nan")}, {"step": 0},
                                    {"alpha1": True}, {"cycles": "ignore"}])
def test_explorer_bad_input(kwargs):
    with pytest.raises(LearningError):
        widgets.alpha_explorer(**kwargs)
