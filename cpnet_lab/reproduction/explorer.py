"""The alpha explorer: ipywidgets sliders for alpha1 and alpha2 over the learned CP-net.

All computing is done by the pure function :func:`cpnet_lab.learning.learn`
on counts computed once per database (:class:`cpnet_lab.learning.EvidenceCounts`);
this module only wires sliders to it and redraws.  :func:`render` is the
drawing used on each update, callable without widgets (nbmake exercises it);
:func:`alpha_explorer` builds the sliders, which also works headless (no front
end): setting a slider's ``value`` re-renders.

The picture has a fixed size (:data:`FIGSIZE`) and is redrawn in place on one
figure, then sent to the page as PNG bytes of an ``ipywidgets.Image``: no
output area is cleared, so the page does not jump and the update is cheap
(``benchmarks/bench_explorer.py`` times it in a browser).
"""

from __future__ import annotations

import io
import numbers
from dataclasses import dataclass
from pathlib import Path

from cpnet_lab import figures, paths
from cpnet_lab.cpnet.draw import draw
from cpnet_lab.errors import LearningError
from cpnet_lab.learning import EvidenceCounts, Learned, build_cpnet, learn, table2
from cpnet_lab.learning.preferences import PreferenceDatabase
from cpnet_lab.reproduction import dataset
from cpnet_lab.reproduction.compare import structure_class

__all__ = ["Rendering", "render", "new_figure", "export", "AlphaExplorer", "alpha_explorer",
           "FIGSIZE", "EXPORT_DIR", "MAX_EDGE_LABELS"]

#: Size of the explorer's picture, inches (width, height), whatever the thresholds.
FIGSIZE = (9.0, 5.6)
#: Edges are labelled with their g3 score up to this many edges (beyond, labels would only clutter).
MAX_EDGE_LABELS = 12
#: Subfolder of the figures directory the Export button writes into.
EXPORT_DIR = "explorer"
_DPI = 100


@dataclass
class Rendering:
    """What one explorer update shows.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
        The network with its CPTs beside the nodes and g3 on the edges (up
        to :data:`MAX_EDGE_LABELS` edges); the
        title names the thresholds, the optimum and how the structure relates
        to Fig. 6.
    learned : cpnet_lab.learning.Learned
    cpt : pandas.DataFrame
        Every CPT row (:func:`cpnet_lab.learning.table2`: ``Variable``,
        ``Condition``, ``Preference``, ``status``, ``printed``).
    optimum : str
        E.g. ``"000001111"``; ``?`` where a flagged row leaves it open.
    structure : str
        One of :data:`cpnet_lab.reproduction.compare.PHASE_CLASSES`.
    alpha1, alpha2 : float
    """

    figure: object
    learned: Learned
    cpt: object
    optimum: str
    structure: str
    alpha1: float = 0.0
    alpha2: float = 0.0

    def png(self) -> bytes:
        """The picture as PNG bytes (what the explorer's image shows)."""
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=_DPI, pil_kwargs={"compress_level": 1})
        return buffer.getvalue()


def _check_alpha(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0.0 <= float(value) <= 1.0:
        raise LearningError(f"{name} must be a real number in [0, 1], got {value!r}")
    return float(value)


def new_figure():
    """A figure of :data:`FIGSIZE` outside pyplot (so no backend shows it by itself), with one axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGSIZE, dpi=_DPI)
    FigureCanvasAgg(fig)
    fig.add_axes((0.0, 0.0, 1.0, 1.0 - 0.4 / FIGSIZE[1]))
    return fig


def render(counts: EvidenceCounts, alpha1: float, alpha2: float, figure=None, **options) -> Rendering:
    """Learn at (alpha1, alpha2) and draw the network with its CPTs and optimum.

    Parameters
    ----------
    counts : EvidenceCounts
        Counts of the database (computed once, reused on every update).
    alpha1, alpha2 : float
        Thresholds in [0, 1]; strings and booleans are refused.
    figure : matplotlib.figure.Figure, optional
        A figure from :func:`new_figure` to redraw in place; a new one when None.
    **options
        Fields of :class:`cpnet_lab.learning.LearningOptions`.

    Returns
    -------
    Rendering
        The picture is :data:`FIGSIZE` inches at every threshold.

    Raises
    ------
    LearningError
        Alpha not a real number in [0, 1], an unknown option, or counts that
        are not :class:`~cpnet_lab.learning.EvidenceCounts`.

    Examples
    --------
    >>> from cpnet_lab.learning import EvidenceCounts
    >>> r = render(EvidenceCounts(dataset.database()), dataset.ALPHA1, dataset.ALPHA2)
    >>> r.structure, r.optimum, r.figure.get_size_inches().tolist()
    ('Fig. 6', '000001111', [9.0, 5.6])
    """
    if not isinstance(counts, EvidenceCounts):
        raise LearningError(f"render() needs EvidenceCounts, got {type(counts).__name__}")
    alpha1, alpha2 = _check_alpha("alpha1", alpha1), _check_alpha("alpha2", alpha2)
    learned = learn(counts, alpha1, alpha2, **options)
    net = build_cpnet(learned)
    structure = structure_class(learned.parents)
    fig = figure if figure is not None else new_figure()
    ax = fig.axes[0]
    ax.clear()
    edges = set(learned.structure.edges)
    g3 = {(p, c): f"{float(score):.2f}" for p, c, score in learned.structure.candidates
          if (p, c) in edges} if len(edges) <= MAX_EDGE_LABELS else None
    draw(net, ax=ax, max_rows=4, edge_labels=g3)
    ax.set_title(f"α1 = {alpha1:.2f}, α2 = {alpha2:.2f}: {structure}, "
                 f"optimum {learned.optimum_string}", fontsize=10)
    rows = table2(learned)[["Variable", "Condition", "Preference", "status", "printed"]]
    return Rendering(fig, learned, rows, learned.optimum_string, structure, alpha1, alpha2)


def _stem(rendering: Rendering) -> str:
    return f"fig6_cpnet_a1-{rendering.alpha1:.2f}_a2-{rendering.alpha2:.2f}"


def export(rendering: Rendering, directory: Path | None = None) -> list[Path]:
    """Save a rendering's network (PNG, PDF) and CPT table (CSV) under α-stamped names.

    Parameters
    ----------
    rendering : Rendering
    directory : pathlib.Path, optional
        Default ``<figures>/explorer/`` (``figures/explorer/`` of the
        checkout, or below ``CPNET_LAB_FIGURES``): never the paper's files.

    Returns
    -------
    list of pathlib.Path
        E.g. ``figures/explorer/fig6_cpnet_a1-0.30_a2-0.80.png``, ``.pdf``
        and ``..._cpt.csv``.
    """
    target = Path(directory) if directory is not None else paths.figures_dir() / EXPORT_DIR
    stem = _stem(rendering)
    written = list(figures.save(rendering.figure, stem, directory=target))
    written += figures.save_table(rendering.cpt, stem + "_cpt", directory=target)
    return written


def _info_html(rendering: Rendering) -> str:
    edges = len(rendering.learned.structure.edges)
    return ("<div style='font-family: sans-serif; font-size: 13px; line-height: 1.6'>"
            f"<b>α1</b> = <span class='cpnet-alpha1'>{rendering.alpha1:.2f}</span><br>"
            f"<b>α2</b> = <span class='cpnet-alpha2'>{rendering.alpha2:.2f}</span><br>"
            f"<b>structure</b>: <span class='cpnet-structure'>{rendering.structure}</span> "
            f"({edges} edge{'s' if edges != 1 else ''})<br>"
            f"<b>optimum</b>: <code class='cpnet-optimum'>{rendering.optimum}</code></div>")


class AlphaExplorer:
    """Two sliders (α1, α2), the network as an image with a text readout beside it, an Export button.

    Build it with :func:`alpha_explorer`.  In a notebook, the object displays
    as its widget.

    Attributes
    ----------
    alpha1_slider, alpha2_slider : ipywidgets.FloatSlider
        Range [0, 1], ``continuous_update=False`` (one update per release).
    image : ipywidgets.Image
        The network, PNG, :data:`FIGSIZE` at 100 dpi (shown at most that wide,
        smaller on a narrow page, in proportion).
    info : ipywidgets.HTML
        The slider values, the structure's class and the optimum, as text.
    export_button : ipywidgets.Button
        Saves the current picture and CPT table (:func:`export`);
        ``export_note`` lists what it wrote.
    table : ipywidgets.HTML
        Every CPT row, in a box of fixed height.
    widget : ipywidgets.VBox
    rendering : Rendering
        The latest update.
    renders : int
        How many updates have run.
    exported : list of pathlib.Path
        The files the last export wrote.
    """

    def __init__(self, counts: EvidenceCounts, alpha1: float, alpha2: float, step: float,
                 options: dict, reuse_figure: bool = True, export_dir: Path | None = None):
        import ipywidgets as widgets

        alpha1, alpha2 = _check_alpha("alpha1", alpha1), _check_alpha("alpha2", alpha2)
        if isinstance(step, bool) or not isinstance(step, numbers.Real) or not 0.0 < float(step) <= 1.0:
            raise LearningError(f"slider step must be a real number in (0, 1], got {step!r}")
        self.counts = counts
        self.options = dict(options)
        self.renders = 0
        self.rendering = None
        self.exported = []
        self._figure = new_figure() if reuse_figure else None
        self._export_dir = export_dir
        slider = dict(min=0.0, max=1.0, step=float(step), continuous_update=False, readout_format=".2f")
        self.alpha1_slider = widgets.FloatSlider(value=alpha1, description="α1", **slider)
        self.alpha2_slider = widgets.FloatSlider(value=alpha2, description="α2", **slider)
        # The picture keeps its proportions and shrinks with a narrow page (the readout stays
        # beside it); its size never depends on the thresholds.
        width = int(FIGSIZE[0] * _DPI)
        self.image = widgets.Image(format="png", layout=widgets.Layout(
            flex="1 1 auto", min_width="320px", max_width=f"{width}px", height="auto",
            object_fit="contain"))
        self.info = widgets.HTML()
        self.export_button = widgets.Button(description="Export", icon="download",
                                            tooltip="save this network and its CPT table, α-stamped")
        self.export_note = widgets.HTML()
        self.table = widgets.HTML(layout=widgets.Layout(height="240px", overflow="auto"))
        side = widgets.VBox([self.info, self.export_button, self.export_note],
                            layout=widgets.Layout(flex="0 0 210px", margin="0 0 0 12px"))
        self.widget = widgets.VBox([widgets.HBox([self.alpha1_slider, self.alpha2_slider]),
                                    widgets.HBox([self.image, side]), self.table])
        self.widget.add_class("cpnet-alpha-explorer")
        self.update()
        self.alpha1_slider.observe(self.update, names="value")
        self.alpha2_slider.observe(self.update, names="value")
        self.export_button.on_click(self.export)

    def update(self, change=None) -> Rendering:
        """Re-learn at the sliders' values and redraw the image, readout and table.

        Parameters
        ----------
        change : dict, optional
            The ipywidgets change notification (unused; any slider change redraws).

        Returns
        -------
        Rendering
        """
        rendering = render(self.counts, self.alpha1_slider.value, self.alpha2_slider.value,
                           figure=self._figure, **self.options)
        self.image.value = rendering.png()
        self.info.value = _info_html(rendering)
        self.table.value = rendering.cpt.to_html(index=False, border=0)
        self.rendering = rendering
        self.renders += 1
        return rendering

    def export(self, button=None) -> list[Path]:
        """Save the current network and CPT table with α-stamped names and list them beside the picture.

        Parameters
        ----------
        button : ipywidgets.Button, optional
            The clicked button (unused).

        Returns
        -------
        list of pathlib.Path
        """
        import html

        self.exported = export(self.rendering, self._export_dir)
        listing = "<br>".join(html.escape(paths.display_path(p)) for p in self.exported)
        self.export_note.value = f"<div style='font-size: 12px'>wrote<br>{listing}</div>"
        return self.exported

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)


def alpha_explorer(db: PreferenceDatabase | None = None, alpha1: float = dataset.ALPHA1,
                   alpha2: float = dataset.ALPHA2, step: float = 0.01, reuse_figure: bool = True,
                   export_dir: Path | None = None, **options) -> AlphaExplorer:
    """Sliders for alpha1 and alpha2 (``continuous_update=False``) redrawing net, CPTs, optimum.

    Parameters
    ----------
    db : PreferenceDatabase, optional
        Default: the reconstructed data set (:func:`cpnet_lab.reproduction.dataset.database`).
    alpha1, alpha2 : float
        Initial slider values, real numbers in [0, 1].
    step : float
        Slider step, in (0, 1].
    reuse_figure : bool
        Redraw one figure in place (default, faster) instead of a new figure per update.
    export_dir : pathlib.Path, optional
        Where Export writes; default ``figures/explorer/``.
    **options
        Fields of :class:`cpnet_lab.learning.LearningOptions`.

    Returns
    -------
    AlphaExplorer
        Displays as its ``widget``; the first rendering has already run, so
        bad thresholds or options raise here.

    Examples
    --------
    >>> explorer = alpha_explorer(alpha2=0.8)
    >>> explorer.rendering.structure, bytes(explorer.image.value[:4])
    ('no edge', b'\\x89PNG')
    """
    db = db if db is not None else dataset.database()
    counts = EvidenceCounts(db, options.get("pair_reading", "unordered"))
    return AlphaExplorer(counts, alpha1, alpha2, step, options, reuse_figure, export_dir)
