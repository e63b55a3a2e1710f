"""The α explorer's picture: the learned CP-net with its CPTs, drawn once per distinct network.

:func:`learned_at` learns at one (α1, α2) and collects what the explorer
shows, without drawing; :func:`draw_picture` draws it; :func:`render` does
both.  Few distinct networks are learned over the whole α1 × α2 square (the
phase map shows them), so the explorer keeps the PNG of each in a
:class:`PictureCache` keyed by :func:`picture_key`, a digest of everything the
picture shows (domains, parents, CPT rows, the g3 labels on the edges, the
title) and nothing else.  The picture therefore names no threshold: α1 and α2
are shown beside it (:mod:`cpnet_lab.reproduction.widgets`), and only an
exported figure carries them in its title (:func:`export`).

This is a plotting module of the explorer (:mod:`~cpnet_lab.reproduction.plots` holds the stage's
other figures): it imports matplotlib (through
:mod:`cpnet_lab.figures`), so the computing modules of the stage never import it.
"""

from __future__ import annotations

import hashlib
import io
import json
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

from cpnet_lab import figures, paths
from cpnet_lab.cpnet.draw import draw
from cpnet_lab.errors import LearningError
from cpnet_lab.learning import EvidenceCounts, Learned, build_cpnet, check_alpha, learn, table2
from cpnet_lab.reproduction.compare import structure_class

__all__ = ["Rendering", "learned_at", "draw_picture", "render", "picture_key", "PictureCache",
           "new_figure", "export", "FIGSIZE", "EXPORT_DIR", "MAX_EDGE_LABELS", "CPT_ROWS"]

#: Size of the explorer's picture, inches (width, height), whatever the thresholds.
FIGSIZE = (9.0, 5.6)
#: Edges are labelled with their g3 score up to this many edges (beyond, labels would only clutter).
MAX_EDGE_LABELS = 12
#: CPT rows shown per node in the picture (the full table is beside it).
CPT_ROWS = 4
#: Subfolder of the figures directory the Export button writes into.
EXPORT_DIR = "explorer"
_DPI = 100


@dataclass
class Rendering:
    """What one explorer update shows.

    Attributes
    ----------
    learned : cpnet_lab.learning.Learned
    net : cpnet_lab.cpnet.CPNet
        The learned network (:func:`cpnet_lab.learning.build_cpnet`).
    cpt : pandas.DataFrame
        Every CPT row (:func:`cpnet_lab.learning.table2`: ``Variable``,
        ``Condition``, ``Preference``, ``status``, ``printed``), made on
        first use.
    optimum : str
        E.g. ``"000001111"``; ``?`` where a flagged row leaves it open.
    structure : str
        One of :data:`cpnet_lab.reproduction.compare.PHASE_CLASSES`.
    alpha1, alpha2 : float
    edge_labels : dict
        ``{(parent, child): "0.93"}``, the g3 of each kept edge (empty beyond
        :data:`MAX_EDGE_LABELS` edges).
    key : str
        :func:`picture_key` of the picture.
    table_key : tuple
        Everything ``cpt`` holds, cheap to compare: equal keys, equal tables.
    figure : matplotlib.figure.Figure or None
        The drawn picture (:func:`render`); None when only learned
        (:func:`learned_at`).
    """

    learned: Learned
    net: object
    optimum: str
    structure: str
    alpha1: float
    alpha2: float
    edge_labels: dict = field(default_factory=dict)
    key: str = ""
    figure: object = None
    _cpt: object = field(default=None, repr=False)

    @property
    def cpt(self):
        """Every CPT row as :func:`cpnet_lab.learning.table2` lays them out (the explorer's table)."""
        if self._cpt is None:
            self._cpt = table2(self.learned)[["Variable", "Condition", "Preference", "status", "printed"]]
        return self._cpt

    @property
    def table_key(self) -> tuple:
        """The parents, the CPT rows (variable, condition, preference, status), the optimum: ``cpt`` as a key."""
        parents = tuple((child, tuple(ps)) for child, ps in self.learned.parents.items())
        rows = tuple((r.variable, tuple(sorted(r.condition.items())), r.preference, r.status)
                     for r in self.learned.cpt.rows)
        return parents, rows, self.optimum

    @property
    def title(self) -> str:
        """The picture's title: the structure's class and the optimum (no threshold)."""
        return f"{self.structure}: optimum {self.optimum}"

    def png(self) -> bytes:
        """The picture as PNG bytes at 100 dpi (what the explorer's image shows); drawn if need be."""
        figure = self.figure if self.figure is not None else draw_picture(self)
        return _png(figure)


def _png(figure) -> bytes:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=_DPI, pil_kwargs={"compress_level": 1})
    return buffer.getvalue()


def new_figure():
    """A figure of :data:`FIGSIZE` outside pyplot (so no backend shows it by itself), with one axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGSIZE, dpi=_DPI)
    FigureCanvasAgg(fig)
    fig.add_axes((0.0, 0.0, 1.0, 1.0 - 0.4 / FIGSIZE[1]))
    return fig


def picture_key(net, edge_labels, title: str) -> str:
    """A digest of everything the picture shows: two networks drawn alike get the same key.

    Parameters
    ----------
    net : cpnet_lab.cpnet.CPNet
        Its variables in order, domains, parents and CPT rows.
    edge_labels : mapping
        ``{(parent, child): text}`` written on the edges.
    title : str

    Returns
    -------
    str
        Hexadecimal SHA-256 (also covering :data:`FIGSIZE` and
        :data:`CPT_ROWS`).

    Examples
    --------
    >>> from cpnet_lab.learning import EvidenceCounts
    >>> from cpnet_lab.reproduction import dataset
    >>> counts = EvidenceCounts(dataset.database())
    >>> a, b = learned_at(counts, 0.27, 0.95), learned_at(counts, 0.5, 0.99)
    >>> a.structure, a.key == b.key, a.key == learned_at(counts, 0.27, 0.71).key
    ('no edge', True, False)
    """
    described = {"variables": list(net.variables), "net": net.to_dict(),
                 "edge_labels": sorted([list(edge), str(text)] for edge, text in dict(edge_labels).items()),
                 "title": title, "figsize": list(FIGSIZE), "dpi": _DPI, "cpt_rows": CPT_ROWS}
    text = json.dumps(described, default=str, ensure_ascii=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def learned_at(counts: EvidenceCounts, alpha1: float, alpha2: float, **options) -> Rendering:
    """Learn at (alpha1, alpha2) and collect what the explorer shows, without drawing.

    Parameters
    ----------
    counts : EvidenceCounts
        Counts of the database (computed once, reused on every update).
    alpha1, alpha2 : float
        Thresholds in [0, 1]; strings and booleans are refused.
    **options
        Fields of :class:`cpnet_lab.learning.LearningOptions`.

    Returns
    -------
    Rendering
        ``figure`` is None; ``key`` says which picture it needs.

    Raises
    ------
    LearningError
        Alpha not a real number in [0, 1], an unknown option, or counts that
        are not :class:`~cpnet_lab.learning.EvidenceCounts`.

    Examples
    --------
    >>> from cpnet_lab.learning import EvidenceCounts
    >>> from cpnet_lab.reproduction import dataset
    >>> r = learned_at(EvidenceCounts(dataset.database()), dataset.ALPHA1, dataset.ALPHA2)
    >>> r.structure, r.optimum, r.figure is None, len(r.key)
    ('Fig. 6', '000001111', True, 64)
    """
    if not isinstance(counts, EvidenceCounts):
        raise LearningError(f"the explorer learns from EvidenceCounts, got {type(counts).__name__}")
    alpha1, alpha2 = check_alpha("alpha1", alpha1), check_alpha("alpha2", alpha2)
    learned = learn(counts, alpha1, alpha2, **options)
    net = build_cpnet(learned)
    edges = set(learned.structure.edges)
    labels = {(p, c): f"{float(score):.2f}" for p, c, score in learned.structure.candidates
              if (p, c) in edges} if len(edges) <= MAX_EDGE_LABELS else {}
    rendering = Rendering(learned, net, learned.optimum_string, structure_class(learned.parents),
                          alpha1, alpha2, labels)
    rendering.key = picture_key(net, labels, rendering.title)
    return rendering


def draw_picture(rendering: Rendering, figure=None, stamp: bool = False):
    """Draw a rendering's network with its CPTs beside the nodes and g3 on the edges.

    Parameters
    ----------
    rendering : Rendering
    figure : matplotlib.figure.Figure, optional
        A figure from :func:`new_figure` to redraw in place; a new one when None.
    stamp : bool
        Put α1 and α2 in the title (an exported file); the explorer's
        picture leaves them out, they are shown beside it.

    Returns
    -------
    matplotlib.figure.Figure
        :data:`FIGSIZE` inches at every threshold.

    Examples
    --------
    >>> from cpnet_lab.learning import EvidenceCounts
    >>> from cpnet_lab.reproduction import dataset
    >>> r = learned_at(EvidenceCounts(dataset.database()), dataset.ALPHA1, dataset.ALPHA2)
    >>> draw_picture(r).axes[0].get_title()
    'Fig. 6: optimum 000001111'
    >>> draw_picture(r, stamp=True).axes[0].get_title()
    'α1 = 0.27, α2 = 0.71: Fig. 6, optimum 000001111'
    """
    fig = figure if figure is not None else new_figure()
    ax = fig.axes[0]
    ax.clear()
    draw(rendering.net, ax=ax, max_rows=CPT_ROWS, edge_labels=rendering.edge_labels or None)
    title = (f"α1 = {rendering.alpha1:.2f}, α2 = {rendering.alpha2:.2f}: {rendering.structure}, "
             f"optimum {rendering.optimum}") if stamp else rendering.title
    ax.set_title(title, fontsize=10)
    return fig


def render(counts: EvidenceCounts, alpha1: float, alpha2: float, figure=None, **options) -> Rendering:
    """Learn at (alpha1, alpha2) and draw the network with its CPTs and optimum.

    Parameters
    ----------
    counts, alpha1, alpha2, **options
        As :func:`learned_at`.
    figure : matplotlib.figure.Figure, optional
        A figure from :func:`new_figure` to redraw in place; a new one when None.

    Returns
    -------
    Rendering
        With its ``figure`` drawn (:func:`draw_picture`).

    Raises
    ------
    LearningError
        As :func:`learned_at`.

    Examples
    --------
    >>> from cpnet_lab.learning import EvidenceCounts
    >>> from cpnet_lab.reproduction import dataset
    >>> r = render(EvidenceCounts(dataset.database()), dataset.ALPHA1, dataset.ALPHA2)
    >>> r.structure, r.optimum, r.figure.get_size_inches().tolist()
    ('Fig. 6', '000001111', [9.0, 5.6])
    """
    rendering = learned_at(counts, alpha1, alpha2, **options)
    rendering.figure = draw_picture(rendering, figure)
    return rendering


class PictureCache:
    """PNG bytes of the explorer's pictures by :func:`picture_key`, each network drawn once.

    Parameters
    ----------
    maxsize : int
        Pictures kept (least recently used dropped first).
    reuse_figure : bool
        Draw every picture in place on one figure (faster) instead of a new
        figure each time.

    Attributes
    ----------
    drawn : int
        Pictures drawn so far (cache misses).
    hits : int
        Pictures served from the cache.

    Examples
    --------
    >>> from cpnet_lab.learning import EvidenceCounts
    >>> from cpnet_lab.reproduction import dataset
    >>> counts = EvidenceCounts(dataset.database())
    >>> cache = PictureCache()
    >>> png = cache.png(learned_at(counts, 0.27, 0.95))
    >>> png == cache.png(learned_at(counts, 0.3, 0.99)), cache.drawn, cache.hits, len(cache)
    (True, 1, 1, 1)
    """

    def __init__(self, maxsize: int = 128, reuse_figure: bool = True):
        if isinstance(maxsize, bool) or not isinstance(maxsize, int) or maxsize < 1:
            raise LearningError(f"picture cache size must be a positive integer, got {maxsize!r}")
        self.maxsize = maxsize
        self.drawn = 0
        self.hits = 0
        self._pictures = OrderedDict()
        self._figure = new_figure() if reuse_figure else None

    def __len__(self) -> int:
        return len(self._pictures)

    def __contains__(self, key) -> bool:
        return key in self._pictures

    def png(self, rendering: Rendering) -> bytes:
        """The rendering's picture as PNG bytes: from the cache, or drawn now and kept.

        Parameters
        ----------
        rendering : Rendering
            From :func:`learned_at` (or :func:`render`).

        Returns
        -------
        bytes
        """
        key = rendering.key
        if key in self._pictures:
            self._pictures.move_to_end(key)
            self.hits += 1
            return self._pictures[key]
        png = _png(draw_picture(rendering, self._figure))
        self.drawn += 1
        self._pictures[key] = png
        if len(self._pictures) > self.maxsize:
            self._pictures.popitem(last=False)
        return png


def _stem(rendering: Rendering) -> str:
    return f"fig6_cpnet_a1-{rendering.alpha1:.2f}_a2-{rendering.alpha2:.2f}"


def export(rendering: Rendering, directory: Path | None = None) -> list[Path]:
    """Save a rendering's network (PNG, PDF) and CPT table (CSV) under α-stamped names.

    The exported picture names α1 and α2 in its title (:func:`draw_picture`
    with ``stamp=True``).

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
    written = list(figures.save(draw_picture(rendering, stamp=True), stem, directory=target))
    written += figures.save_table(rendering.cpt, stem + "_cpt", directory=target)
    return written
