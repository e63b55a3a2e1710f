"""Figures of the learner: the g3 matrix of Alg. 2 and the learned CP-net (Fig. 6 style)."""

from __future__ import annotations

import numpy as np

from cpnet_lab.learning.learner import Learned, build_cpnet
from cpnet_lab.learning.structure import Structure

__all__ = ["plot_g3_heatmap", "plot_cpnet"]


def plot_g3_heatmap(structure: Structure, ax=None, annotate: bool = True):
    """The g3 matrix of Alg. 2 as a heat map, drawn edges outlined.

    Parameters
    ----------
    structure : cpnet_lab.learning.structure.Structure
        ``structure.g3[m, n] = g3(Pm, Pn)``: rows Pm (the attribute whose
        preference varies), columns Pn (the condition).
    ax : matplotlib.axes.Axes, optional
    annotate : bool
        Write each value in its cell.

    Returns
    -------
    matplotlib.figure.Figure
        Grey cells: undefined (Pm not comparable, no factor in Pn, or the
        diagonal).  Black outline: a kept edge; red dashed: an edge removed
        for a cycle.  The colour bar marks the edge threshold.
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    names = list(structure.attributes)
    index = {a: i for i, a in enumerate(names)}
    values = np.ma.masked_invalid(structure.g3)
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 5.4))
    else:
        fig = ax.figure
    cmap = plt.get_cmap("viridis").with_extremes(bad="#e6e6e6")
    image = ax.imshow(values, cmap=cmap, vmin=0.5, vmax=1.0)
    bar = fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)
    bar.set_label("g3(Pm, Pn)")
    bar.ax.axhline(float(structure.edge_threshold), color="red", lw=1.5)
    if annotate:
        for (i, j), v in np.ndenumerate(structure.g3):
            if np.isfinite(v):
                ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=7,
                        color="white" if v < 0.75 else "black")
    direction = structure.options.direction

    def cell(parent, child):
        return (index[child], index[parent]) if direction == "condition_is_parent" else \
            (index[parent], index[child])

    for parent, child in structure.edges:
        i, j = cell(parent, child)
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="black", lw=2))
    for drop in structure.dropped:
        i, j = cell(drop["parent"], drop["child"])
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", lw=1.5,
                               ls="--"))
    ax.set_xticks(range(len(names)), names)
    ax.set_yticks(range(len(names)), names)
    ax.set_xlabel("Pn (condition)")
    ax.set_ylabel("Pm (preference varies)")
    ax.set_title(f"g3 at α1 = {float(structure.alpha1):g}, α2 = {float(structure.alpha2):g} "
                 f"(edge if g3 {'>' if structure.options.strict else '≥'} "
                 f"{float(structure.edge_threshold):g})", fontsize=9)
    fig.tight_layout()
    return fig


def plot_cpnet(learned: Learned, title: str | None = None, max_rows: int = 8):
    """Fig. 6: the learned network with its CPT rows beside the nodes.

    Parameters
    ----------
    learned : cpnet_lab.learning.learner.Learned
    title : str, optional
        Default: the thresholds and the optimum.
    max_rows : int
        CPT rows shown per node (flagged rows are not in the CPT); the default
        8 shows every row of a node with three binary parents (Fig. 6's P6).

    Returns
    -------
    matplotlib.figure.Figure
    """
    net = build_cpnet(learned)
    ax = net.draw(max_rows=max_rows)
    s = learned.structure
    ax.set_title(title if title is not None else
                 f"α1 = {float(s.alpha1):g}, α2 = {float(s.alpha2):g}: optimum {learned.optimum_string}",
                 fontsize=10)
    ax.figure.tight_layout()
    return ax.figure
