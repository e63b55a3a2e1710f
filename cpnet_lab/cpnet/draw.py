"""Presentation of a CP-net: Table 2 layout (:func:`cpt_table`) and Fig. 6 drawing (:func:`draw`).

Use through :meth:`cpnet_lab.cpnet.network.CPNet.cpt_table` and :meth:`cpnet_lab.cpnet.network.CPNet.draw`.
"""

from __future__ import annotations

import functools

from cpnet_lab.errors import CPNetError

__all__ = ["cpt_table", "draw", "condition_text", "preference_text"]


def condition_text(condition) -> str:
    """``{"P7": 1, "P8": 1}`` -> ``"P7 = 1 ∧ P8 = 1"``; ``{}`` -> ``"/"`` (Table 2 style).

    Parameters
    ----------
    condition : mapping
        ``{parent: value}`` of one CPT row; empty for a root.

    Returns
    -------
    str
    """
    if not condition:
        return "/"
    return " ∧ ".join(f"{p} = {v}" for p, v in condition.items())


def preference_text(var, order) -> str:
    """``("P7", (1, 0))`` -> ``"P7 = 1 ≻ P7 = 0"`` (Table 2 style).

    Parameters
    ----------
    var : str
        Variable name.
    order : sequence
        Its values, best first.

    Returns
    -------
    str
    """
    return " ≻ ".join(f"{var} = {v}" for v in order)


def _ordered_variables(net, order):
    if order == "topological":
        return net.topological_order() if net.is_acyclic() else net.variables
    if order == "variables":
        return net.variables
    raise CPNetError(f"order must be 'topological' or 'variables', got {order!r}")


def _drawn_optimum(net):
    """The outcome of the forward sweep, or None for a cyclic net.

    Parameters
    ----------
    net : CPNet

    Returns
    -------
    dict or None
        ``{var: value}`` of :meth:`CPNet.optimal_outcome` (a missing CPT row
        takes the first domain value); None when the net is cyclic.
    """
    if not net.is_acyclic():
        return None
    return net.optimal_outcome(missing="first")


def _is_printed(row, optimum):
    return optimum is not None and all(optimum[p] == v for p, v in row["if"].items())


def cpt_table(net, order="topological"):
    """The CPTs of ``net`` in Table 2's layout, marking the rows Table 2 prints.

    Parameters
    ----------
    net : CPNet
    order : {"topological", "variables"}
        Row order (a cyclic net always uses variable order).

    Returns
    -------
    pandas.DataFrame
        Columns Variable, Condition, Preference and ``printed``: True for the
        row on the forward sweep to the optimum (the row whose condition the
        optimum satisfies, one per variable; all False for a cyclic net).
        One line per CPT row present, rows of a variable in mixed-radix order
        of its parents' values.
    """
    import pandas as pd

    d = net.to_dict()
    optimum = _drawn_optimum(net)
    lines = []
    for var in _ordered_variables(net, order):
        for row in d["cpt"][var]:
            lines.append({"Variable": var, "Condition": condition_text(row["if"]),
                          "Preference": preference_text(var, row["prefer"]),
                          "printed": _is_printed(row, optimum)})
    return pd.DataFrame(lines, columns=["Variable", "Condition", "Preference", "printed"])


# Geometry of the drawing, in inches: the axes' data units are inches, so text
# measured by the renderer and node positions live in one coordinate system.
_RADIUS = 0.2           # node radius
_COLUMN = 1.7           # column pitch of the natural-size drawing
_ROW = 1.25             # row pitch of the natural-size drawing
_PER_ROW = 5            # a generation wider than this wraps onto further rows
_TITLE = 0.35           # band above the axes kept for the title
_GAP = 0.04             # clearance between a CPT box and anything else
_CPT_FONT = 6.5
_LABEL_FONT = 6.0


def _generations(net):
    """Rows of the drawing: networkx topological generations, each ordered by its parents' columns."""
    import networkx as nx

    g = net.graph
    if not net.is_acyclic():
        return [list(net.variables)]
    rank = {v: k for k, v in enumerate(net.variables)}
    rows, column = [], {}
    for generation in nx.topological_generations(g):
        def key(v):
            above = [column[p] for p in g.predecessors(v) if p in column]
            return (sum(above) / len(above) if above else rank[v], rank[v])
        members = sorted(generation, key=key)
        for start in range(0, len(members), _PER_ROW):
            chunk = members[start:start + _PER_ROW]
            rows.append(chunk)
            for k, v in enumerate(chunk):
                column[v] = k + (_PER_ROW - len(chunk)) / 2.0
    return rows


def natural_size(net):
    """(width, height) in inches of the drawing of ``net`` when no axes is given."""
    rows = _generations(net)
    width = max(len(r) for r in rows)
    return max(4.0, _COLUMN * max(width, 3)), max(2.5, _ROW * len(rows) + _TITLE)


def _segment_near_point(p0, p1, q, distance):
    import numpy as np

    a, b, q = np.asarray(p0, float), np.asarray(p1, float), np.asarray(q, float)
    d = b - a
    t = 0.0 if not d.any() else float(np.clip(np.dot(q - a, d) / np.dot(d, d), 0.0, 1.0))
    return float(np.linalg.norm(a + t * d - q)) < distance


def _layout(net, size=None):
    """Node positions in inches inside an axes of ``size`` (width, height); default :func:`natural_size`.

    Returns
    -------
    (networkx.DiGraph, dict)
        The dependency graph and ``{variable: (x, y)}``, roots on top.  A row
        whose node would sit on an edge between other rows moves half a column.
    """
    g = net.graph
    rows = _generations(net)
    width, height = size if size is not None else natural_size(net)
    height -= _TITLE if size is None else 0.0
    columns = max(max(len(r) for r in rows), 1)
    pitch_x, pitch_y = width / columns, height / len(rows)
    shift = [0.0] * len(rows)

    def place():
        pos = {}
        for k, members in enumerate(rows):
            offset = (columns - len(members)) / 2.0 + shift[k]
            for i, v in enumerate(members):
                pos[v] = ((offset + i + 0.5) * pitch_x, height - (k + 0.5) * pitch_y)
        return pos

    pos = place()
    for k, members in enumerate(rows):
        if len(members) == columns:
            continue
        crossed = any(_segment_near_point(pos[u], pos[w], pos[v], 1.3 * _RADIUS)
                      for v in members for u, w in g.edges if v not in (u, w))
        if crossed:
            shift[k] = 0.5 if k % 2 else -0.5
            pos = place()
    return g, pos


def _box(center, w, h):
    from matplotlib.transforms import Bbox

    return Bbox.from_bounds(center[0] - w / 2, center[1] - h / 2, w, h)


class _Obstacles:
    """What a CPT box must not overlap (boxes, as extents) and the arrows it should avoid (sampled)."""

    def __init__(self, limits, segments):
        import numpy as np

        self.limits = limits
        self.boxes = np.empty((0, 4))
        points = [np.linspace(p0, p1, max(2, int(np.hypot(*np.subtract(p1, p0)) / 0.04)))
                  for p0, p1 in segments]
        self.points = np.vstack(points) if points else np.empty((0, 2))

    def add(self, box):
        import numpy as np

        self.boxes = np.vstack([self.boxes, [box.x0, box.y0, box.x1, box.y1]])

    def overlaps(self, box) -> bool:
        """Whether ``box`` overlaps a box already taken or leaves the axes."""
        centre = ((box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2)
        return not self._free_mask([centre], box.width, box.height)[0]

    def _free_mask(self, centres, w, h):
        import numpy as np

        c = np.asarray(centres, float).reshape(-1, 2)
        x0, y0, x1, y1 = c[:, 0] - w / 2, c[:, 1] - h / 2, c[:, 0] + w / 2, c[:, 1] + h / 2
        lim = self.limits
        inside = (x0 >= lim.x0) & (y0 >= lim.y0) & (x1 <= lim.x1) & (y1 <= lim.y1)
        t = self.boxes
        hit = ((x0[:, None] < t[None, :, 2]) & (x1[:, None] > t[None, :, 0])
               & (y0[:, None] < t[None, :, 3]) & (y1[:, None] > t[None, :, 1]))
        return inside & ~hit.any(axis=1)

    def crossings(self, centres, w, h):
        """How many sampled arrow points fall in each candidate box."""
        import numpy as np

        c = np.asarray(centres, float).reshape(-1, 2)
        p = self.points
        if len(p) and len(c):                          # only the points near any candidate
            lo, hi = c.min(axis=0) - (w / 2, h / 2), c.max(axis=0) + (w / 2, h / 2)
            p = p[np.all((p >= lo) & (p <= hi), axis=1)]
        if not len(p) or not len(c):
            return np.zeros(len(c), dtype=int)
        return ((np.abs(p[None, :, 0] - c[:, None, 0]) <= w / 2)
                & (np.abs(p[None, :, 1] - c[:, None, 1]) <= h / 2)).sum(axis=1)

    def place(self, x, y, w, h, centres, within):
        """The free box nearest the node among ``centres`` that no arrow crosses, up to ``within``
        inches from the node; None when there is none."""
        import numpy as np

        c = np.asarray(centres, float).reshape(-1, 2)
        c = c[self._free_mask(c, w, h)]
        gap = np.hypot(np.maximum(np.abs(c[:, 0] - x) - w / 2, 0.0),
                       np.maximum(np.abs(c[:, 1] - y) - h / 2, 0.0))
        keep = gap <= within
        c, gap = c[keep], gap[keep]
        order = np.argsort(gap, kind="stable")
        for start in range(0, len(order), 128):        # nearest first: stop at the first clear one
            chunk = order[start:start + 128]
            clear = np.flatnonzero(self.crossings(c[chunk], w, h) == 0)
            if clear.size:
                return _box(c[chunk[clear[0]]], w, h)
        return None

    def least_crossed(self, centres, w, h):
        """The free box among the first 400 free ``centres`` crossed by the fewest arrow points."""
        import numpy as np

        c = np.asarray(centres, float).reshape(-1, 2)
        c = c[self._free_mask(c, w, h)][:400]
        if not len(c):
            return None
        return _box(c[int(np.argmin(self.crossings(c, w, h)))], w, h)


def _extent(text, renderer, pad_points):
    """Width and height, inches, of a text artist with its bbox padding."""
    bb = text.get_window_extent(renderer)
    dpi = text.figure.dpi
    pad = 2 * pad_points / 72.0
    return bb.width / dpi + pad, bb.height / dpi + pad


def _near(x, y, w, h):
    """Box centres touching a node, nearest first: right, left, below, above, then the corners."""
    r, g = _RADIUS, _GAP
    right, left = x + r + g + w / 2, x - r - g - w / 2
    below, above = y - r - g - h / 2, y + r + g + h / 2
    return [(right, y), (left, y), (x, below), (x, above),
            (right, y - h / 2 + r / 2), (right, y + h / 2 - r / 2),
            (left, y - h / 2 + r / 2), (left, y + h / 2 - r / 2),
            (right, below), (left, below), (right, above), (left, above)]


def _grid(x, y, w, h, limits, step):
    """Box centres covering the axes on a ``step`` grid, nearest the node first."""
    import numpy as np

    xs = np.arange(limits.x0 + w / 2, limits.x1 - w / 2 + 1e-9, step)
    ys = np.arange(limits.y0 + h / 2, limits.y1 - h / 2 + 1e-9, step)
    gx, gy = (a.ravel() for a in np.meshgrid(xs, ys))
    order = np.argsort((gx - x) ** 2 + (gy - y) ** 2, kind="stable")
    return np.column_stack([gx[order], gy[order]])


#: A CPT box whose nearest side is farther than this from its node (inches) carries the node's name.
_ADJACENT = 0.3


def _place_cpt(text, header, x, y, obstacles, renderer):
    """Put one CPT box where it overlaps nothing and no arrow crosses it, as near its node as possible.

    Beside the node first; else anywhere within 1.5 in, titled with the
    node's name; else the free place nearest the node crossed by the fewest
    arrows.  None when the axes have no free place at all.
    """
    import numpy as np

    w, h = _extent(text, renderer, 0.25 * _CPT_FONT)
    near = np.vstack([_near(x, y, w, h), _grid(x, y, w, h, obstacles.limits, 0.05)[:2000]])
    box = obstacles.place(x, y, w, h, near, _ADJACENT)
    if box is not None:
        return box
    text.set_text(header + "\n" + text.get_text())
    w, h = _extent(text, renderer, 0.25 * _CPT_FONT)
    every = _grid(x, y, w, h, obstacles.limits, 0.1)
    box = obstacles.place(x, y, w, h, every, 1.5)
    return box if box is not None else obstacles.least_crossed(every, w, h)


def _cpt_lines(var, rows, optimum, max_rows):
    rows = ([r for r in rows if _is_printed(r, optimum)]
            + [r for r in rows if not _is_printed(r, optimum)])
    lines = [(condition_text(r["if"]).replace(" ∧ ", ",").replace(" = ", "=") + ": "
              if r["if"] else "") + " ≻ ".join(str(v) for v in r["prefer"])
             for r in rows[:max_rows]]
    if len(rows) > max_rows:
        lines.append(f"… ({len(rows) - max_rows} more)")
    return lines or ["(no rows)"]


def _arrows(ax, segments, head=0.09):
    """Straight arrows from node rim to node rim: one line collection and one polygon collection.

    Much cheaper to render than one annotation per edge, which matters when
    the explorer redraws.
    """
    import numpy as np
    from matplotlib.collections import LineCollection, PolyCollection

    lines, heads = [], []
    for p0, p1 in segments:
        a, b = np.asarray(p0, float), np.asarray(p1, float)
        length = np.hypot(*(b - a))
        if length <= 2 * _RADIUS:
            continue
        u = (b - a) / length
        n = np.array([-u[1], u[0]])
        start, tip = a + _RADIUS * u, b - _RADIUS * u
        base = tip - head * u
        lines.append([start, base])
        heads.append([tip, base + 0.4 * head * n, base - 0.4 * head * n])
    ax.add_collection(LineCollection(lines, colors="0.25", linewidths=1.0, zorder=2))
    ax.add_collection(PolyCollection(heads, facecolors="0.25", edgecolors="0.25", linewidths=0.5,
                                     zorder=2))


def _axes_size(ax):
    fig = ax.figure
    box = ax.get_position()
    w, h = fig.get_size_inches()
    return box.width * w, box.height * h


@functools.lru_cache(maxsize=None)
def _inch_figure_class():
    from matplotlib.figure import Figure

    class InchFigure(Figure):
        """A figure whose drawing is laid out in inches: ``tight_layout`` leaves it as it is.

        Rescaling the axes after the CPT boxes were placed would make the
        boxes (sized in points) overlap what they were placed beside.
        """

        def tight_layout(self, *args, **kwargs):
            return None

    return InchFigure


def draw(net, ax=None, show_cpt=True, max_rows=4, edge_labels=None):
    """Draw ``net``'s dependency graph, CPTs as small tables beside the nodes (Fig. 6 style).

    Nodes sit in rows, one per topological generation (networkx), roots on
    top.  Each CPT box goes to the nearest place beside its node that overlaps
    no node, no edge label and no other box, preferring places no arrow
    crosses.  The axes' data units are inches.

    Parameters
    ----------
    net : CPNet
    ax : matplotlib.axes.Axes, optional
        Target axes, kept at its size; a new pyplot figure of
        :func:`natural_size` (plus a title band) when None.
    show_cpt : bool
        Print each CPT (condition: order) beside its node.
    max_rows : int
        At most this many CPT rows per node, then a line "… (k more)".  The
        row on the forward sweep to the optimum (the one Table 2 prints) comes
        first, so it is never the one cut.
    edge_labels : mapping, optional
        ``{(parent, child): text}`` written on the edges (e.g. g3 scores).

    Returns
    -------
    matplotlib.axes.Axes
        Artists carry gids ``node:<var>``, ``cpt:<var>``, ``edge-label:<u>-><v>``.

    Examples
    --------
    >>> from cpnet_lab.cpnet import CPNet
    >>> net = CPNet.from_dict({"domains": {"A": [0, 1], "B": [0, 1]},
    ...                        "parents": {"A": [], "B": ["A"]},
    ...                        "cpt": {"A": [{"if": {}, "prefer": [1, 0]}],
    ...                                "B": [{"if": {"A": 0}, "prefer": [0, 1]},
    ...                                      {"if": {"A": 1}, "prefer": [1, 0]}]}})
    >>> ax = draw(net, edge_labels={("A", "B"): "0.90"})
    >>> sorted(t.get_gid() for t in ax.texts if t.get_gid())
    ['cpt:A', 'cpt:B', 'edge-label:A->B']
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle
    from matplotlib.transforms import Bbox

    if isinstance(max_rows, bool) or not isinstance(max_rows, int) or max_rows < 1:
        raise CPNetError(f"max_rows must be an integer of at least 1, got {max_rows!r}")
    if ax is None:
        width, height = natural_size(net)
        fig = plt.figure(figsize=(width, height), FigureClass=_inch_figure_class())
        ax = fig.add_axes((0.0, 0.0, 1.0, 1.0 - _TITLE / height))
    width, height = _axes_size(ax)
    g, pos = _layout(net, (width, height))
    renderer = ax.figure.canvas.get_renderer()
    segments = [[pos[u], pos[v]] for u, v in g.edges]
    _arrows(ax, segments)
    obstacles = _Obstacles(Bbox.from_extents(_GAP, _GAP, width - _GAP, height - _GAP), segments)
    for p in pos.values():
        obstacles.add(_box(p, 2 * _RADIUS + _GAP, 2 * _RADIUS + _GAP))
    for (u, v), label in (edge_labels or {}).items():
        if (u, v) not in g.edges:
            raise CPNetError(f"edge label for {u!r} -> {v!r}: no such edge")
        text = ax.text(0, 0, str(label), ha="center", va="center", fontsize=_LABEL_FONT,
                       color="#7a3e00", zorder=5, gid=f"edge-label:{u}->{v}",
                       bbox=dict(boxstyle="round,pad=0.1", facecolor="white", edgecolor="none"))
        w, h = _extent(text, renderer, 0.1 * _LABEL_FONT)
        (x0, y0), (x1, y1) = pos[u], pos[v]
        spots = [(x0 + t * (x1 - x0), y0 + t * (y1 - y0)) for t in (0.5, 0.4, 0.6, 0.3, 0.7, 0.25, 0.75)]
        free = [c for c in spots if not obstacles.overlaps(_box(c, w, h))]
        centre = free[0] if free else spots[0]
        text.set_position(centre)
        obstacles.add(_box(centre, w + _GAP, h + _GAP))
    for var, (x, y) in pos.items():
        ax.add_patch(Circle((x, y), _RADIUS, facecolor="#dbe9f6", edgecolor="#1f4e79", lw=1.2,
                            zorder=3, gid=f"node:{var}"))
        ax.text(x, y, var, ha="center", va="center", fontsize=9, zorder=4)
    if show_cpt:
        d = net.to_dict()
        optimum = _drawn_optimum(net)
        texts = {}
        for var in net.variables:
            texts[var] = ax.text(0, 0, "\n".join(_cpt_lines(var, d["cpt"][var], optimum, max_rows)),
                                 ha="center", va="center", multialignment="left", fontsize=_CPT_FONT,
                                 family="DejaVu Sans", zorder=4, gid=f"cpt:{var}",
                                 bbox=dict(boxstyle="square,pad=0.25", facecolor="white",
                                           edgecolor="0.6", lw=0.6))
        size = {v: t.get_window_extent(renderer).size.prod() for v, t in texts.items()}
        for var in sorted(texts, key=lambda v: -size[v]):
            spot = _place_cpt(texts[var], f"[{var}]", *pos[var], obstacles, renderer)
            if spot is None:
                raise CPNetError(f"no room for the CPT of {var!r} in a {width:.1f} x {height:.1f} in "
                                 "drawing; give a larger axes or a smaller max_rows")
            texts[var].set_position(((spot.x0 + spot.x1) / 2, (spot.y0 + spot.y1) / 2))
            obstacles.add(Bbox.from_extents(spot.x0 - _GAP, spot.y0 - _GAP,
                                            spot.x1 + _GAP, spot.y1 + _GAP))
    ax.set_xlim(0.0, width)
    ax.set_ylim(0.0, height)
    ax.axis("off")
    if net.name:
        ax.set_title(net.name)
    return ax
