"""The alpha explorer: ipywidgets sliders for alpha1 and alpha2 over the learned CP-net.

All computing is done by the pure function :func:`cpnet_lab.learning.core.learn`
on counts computed once per database (:class:`cpnet_lab.learning.core.EvidenceCounts`);
this module only wires sliders to it and redraws.  :func:`render` is the
drawing used on each update, callable without widgets (nbmake exercises it);
:func:`alpha_explorer` builds the sliders, which also works headless (no front
end): setting a slider's ``value`` re-renders.
"""

from __future__ import annotations

from dataclasses import dataclass

from cpnet_lab.reproduction import dataset
from cpnet_lab.learning.core import EvidenceCounts, Learned, build_cpnet, learn, table2
from cpnet_lab.reproduction.plots import structure_class
from cpnet_lab.learning.preferences import PreferenceDatabase
from cpnet_lab.errors import LearningError

__all__ = ["Rendering", "render", "AlphaExplorer", "alpha_explorer"]


@dataclass
class Rendering:
    """What one explorer update shows.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
        The network with its CPTs beside the nodes; the title names the
        thresholds, the optimum and how the structure relates to Fig. 6.
    learned : cpnet_lab.learning.core.Learned
    cpt : pandas.DataFrame
        Every CPT row (:func:`cpnet_lab.learning.core.table2`: ``Variable``,
        ``Condition``, ``Preference``, ``status``, ``printed``).
    optimum : str
        E.g. ``"000001111"``; ``?`` where a flagged row leaves it open.
    structure : str
        One of :data:`cpnet_lab.reproduction.plots.PHASE_CLASSES`.
    """

    figure: object
    learned: Learned
    cpt: object
    optimum: str
    structure: str


def render(counts: EvidenceCounts, alpha1: float, alpha2: float, **options) -> Rendering:
    """Learn at (alpha1, alpha2) and draw the network with its CPTs and optimum.

    Parameters
    ----------
    counts : EvidenceCounts
        Counts of the database (computed once, reused on every update).
    alpha1, alpha2 : float
        Thresholds in [0, 1].
    **options
        Fields of :class:`cpnet_lab.learning.core.LearningOptions`.

    Returns
    -------
    Rendering
        The caller owns (and should close) ``rendering.figure``.

    Raises
    ------
    LearningError
        Alpha outside [0, 1], an unknown option, or counts that are not
        :class:`~cpnet_lab.learning.core.EvidenceCounts`.
    """
    if not isinstance(counts, EvidenceCounts):
        raise LearningError(f"render() needs EvidenceCounts, got {type(counts).__name__}")
    learned = learn(counts, alpha1, alpha2, **options)
    net = build_cpnet(learned)
    structure = structure_class(learned.parents)
    ax = net.draw(max_rows=4)
    ax.set_title(f"α1 = {float(alpha1):.2f}, α2 = {float(alpha2):.2f}: {structure}, "
                 f"optimum {learned.optimum_string}", fontsize=10)
    ax.figure.tight_layout()
    rows = table2(learned)[["Variable", "Condition", "Preference", "status", "printed"]]
    return Rendering(ax.figure, learned, rows, learned.optimum_string, structure)


class AlphaExplorer:
    """Two sliders (α1, α2) and an output area redrawn by :func:`render` on every change.

    Build it with :func:`alpha_explorer`.  In a notebook, the object displays
    as its widget.

    Attributes
    ----------
    alpha1_slider, alpha2_slider : ipywidgets.FloatSlider
        Range [0, 1], ``continuous_update=False`` (one update per release).
    output : ipywidgets.Output
    widget : ipywidgets.VBox
        Sliders above the output.
    rendering : Rendering
        The latest update (its figure already closed).
    renders : int
        How many updates have run.
    """

    def __init__(self, counts: EvidenceCounts, alpha1: float, alpha2: float, step: float,
                 options: dict):
        import ipywidgets as widgets

        for name, value in (("alpha1", alpha1), ("alpha2", alpha2)):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                    not 0.0 <= float(value) <= 1.0:          # NaN fails too
                raise LearningError(f"{name} must be a number in [0, 1], got {value!r}")
        if isinstance(step, bool) or not isinstance(step, (int, float)) or \
                not 0.0 < float(step) <= 1.0:
            raise LearningError(f"slider step must be in (0, 1], got {step!r}")
        self.counts = counts
        self.options = dict(options)
        self.renders = 0
        self.rendering = None
        self.alpha1_slider = widgets.FloatSlider(
            value=alpha1, min=0.0, max=1.0, step=step, description="α1",
            continuous_update=False, readout_format=".2f")
        self.alpha2_slider = widgets.FloatSlider(
            value=alpha2, min=0.0, max=1.0, step=step, description="α2",
            continuous_update=False, readout_format=".2f")
        self.output = widgets.Output()
        self.widget = widgets.VBox([widgets.HBox([self.alpha1_slider, self.alpha2_slider]),
                                    self.output])
        self.update()
        self.alpha1_slider.observe(self.update, names="value")
        self.alpha2_slider.observe(self.update, names="value")

    def update(self, change=None) -> Rendering:
        """Re-learn at the sliders' values and redraw the output area.

        Parameters
        ----------
        change : dict, optional
            The ipywidgets change notification (unused; any slider change redraws).

        Returns
        -------
        Rendering
        """
        import matplotlib.pyplot as plt
        from IPython.display import display

        rendering = render(self.counts, self.alpha1_slider.value, self.alpha2_slider.value,
                           **self.options)
        with self.output:
            self.output.clear_output(wait=True)
            display(rendering.figure)
            display(rendering.cpt)
        plt.close(rendering.figure)
        self.rendering = rendering
        self.renders += 1
        return rendering

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)


def alpha_explorer(db: PreferenceDatabase | None = None, alpha1: float = dataset.ALPHA1,
                   alpha2: float = dataset.ALPHA2, step: float = 0.01,
                   **options) -> AlphaExplorer:
    """Sliders for alpha1 and alpha2 (``continuous_update=False``) redrawing net, CPTs, optimum.

    Parameters
    ----------
    db : PreferenceDatabase, optional
        Default: the reconstructed data set (:func:`cpnet_lab.reproduction.dataset.database`).
    alpha1, alpha2 : float
        Initial slider values, in [0, 1].
    step : float
        Slider step, in (0, 1].
    **options
        Fields of :class:`cpnet_lab.learning.core.LearningOptions`.

    Returns
    -------
    AlphaExplorer
        Displays as its ``widget``; the first rendering has already run, so
        bad thresholds or options raise here.
    """
    db = db if db is not None else dataset.database()
    counts = EvidenceCounts(db, options.get("pair_reading", "unordered"))
    return AlphaExplorer(counts, alpha1, alpha2, step, options)
