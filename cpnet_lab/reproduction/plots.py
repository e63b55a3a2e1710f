"""Figures of the reproduction stage: the (α1, α2) phase map and Table 2, paper vs learned.

Every function returns a :class:`matplotlib.figure.Figure`; matplotlib is imported
inside them, so importing this module stays cheap.
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.reproduction.compare import PHASE_CLASSES, PhaseMap

__all__ = ["plot_alpha_phase_map", "plot_table2"]


_PHASE_COLOURS = ("#2ca02c", "#98df8a", "#ffbb78", "#d9d9d9", "#9ecae1")


def plot_alpha_phase_map(phase: PhaseMap, marker: tuple[float, float] | None = None):
    """Two panels: the class of the learned structure and its number of edges over (α1, α2).

    Parameters
    ----------
    phase : PhaseMap
    marker : (float, float), optional
        An (alpha1, alpha2) to mark, e.g. the reproduction's thresholds.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    a1, a2 = phase.alpha1, phase.alpha2
    extent = (a2[0], a2[-1], a1[0], a1[-1])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    cmap = ListedColormap(_PHASE_COLOURS)
    norm = BoundaryNorm(np.arange(len(PHASE_CLASSES) + 1) - 0.5, len(PHASE_CLASSES))
    axes[0].imshow(phase.classes, origin="lower", extent=extent, aspect="auto", cmap=cmap,
                   norm=norm, interpolation="nearest")
    axes[0].legend(handles=[Patch(color=c, label=n) for c, n in zip(_PHASE_COLOURS, PHASE_CLASSES)],
                   loc="upper left", fontsize=7, framealpha=0.9)
    axes[0].set_title("learned structure vs Fig. 6", fontsize=10)
    image = axes[1].imshow(phase.n_edges, origin="lower", extent=extent, aspect="auto",
                           cmap="magma_r", interpolation="nearest")
    fig.colorbar(image, ax=axes[1], label="number of edges")
    axes[1].set_title("edges learned", fontsize=10)
    for ax in axes:
        ax.set_xlabel("α2 (factor and edge threshold)")
        ax.set_ylabel("α1 (comparability threshold)")
        if marker is not None:
            ax.plot(marker[1], marker[0], marker="*", color="red", ms=12, mec="black")
    fig.tight_layout()
    return fig


def plot_table2(comparison, title: str = "Table 2: paper vs learned"):
    """Draw a :func:`table2_comparison` as a table figure, mismatches in red.

    Parameters
    ----------
    comparison : pandas.DataFrame
        From :func:`table2_comparison`.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    columns = ["Condition", "paper", "learned"]
    cells = comparison[columns].values.tolist()
    fig, ax = plt.subplots(figsize=(7.5, 0.35 * len(cells) + 0.9))
    ax.axis("off")
    table = ax.table(cellText=cells, colLabels=["Condition", "Preference (paper)",
                                                "Preference (learned)"],
                     loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.3)
    for k, match in enumerate(comparison["match"].tolist(), start=1):
        colour = "#e5f5e0" if match else "#fcbba1"
        table[k, 2].set_facecolor(colour)
    for j in range(len(columns)):
        table[0, j].set_facecolor("#dbe9f6")
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig
