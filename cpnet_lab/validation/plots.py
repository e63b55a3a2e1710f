"""Figures of the validation stage: learning curves, bootstrap edge stability, robustness maps.

Every function returns a :class:`matplotlib.figure.Figure`; matplotlib is imported
inside them, so importing this module stays cheap.
"""

from __future__ import annotations

import numpy as np

from typing import TYPE_CHECKING

from cpnet_lab.errors import InputError

if TYPE_CHECKING:
    from cpnet_lab.validation.robustness import RobustnessStudy

__all__ = ["plot_learning_curves", "plot_edge_stability", "plot_robustness"]


def plot_edge_stability(frequencies: dict):
    """Heat maps of bootstrap edge frequencies, one panel per learner.

    Parameters
    ----------
    frequencies : dict of str -> pandas.DataFrame
        Outputs of :func:`bootstrap_edge_frequencies` by learner name.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    if not frequencies:
        raise InputError("plot_edge_stability needs at least one frequency table")
    fig, axes = plt.subplots(1, len(frequencies), figsize=(4.4 * len(frequencies) + 0.8, 4.0),
                             squeeze=False, constrained_layout=True)
    image = None
    for ax, (name, table) in zip(axes[0], frequencies.items()):
        image = ax.imshow(table.to_numpy(), vmin=0.0, vmax=1.0, cmap="viridis")
        ax.set_xticks(range(table.shape[1]), list(table.columns), fontsize=8)
        ax.set_yticks(range(table.shape[0]), list(table.index), fontsize=8)
        ax.set_xlabel("child")
        ax.set_ylabel("parent")
        ax.set_title(f"{name} ({table.attrs.get('n_used', '?')} resamples)", fontsize=9)
        for (i, j), value in np.ndenumerate(table.to_numpy()):
            if value >= 0.05:
                ax.text(j, i, f"{value:.2f}", ha="center", va="center", fontsize=6,
                        color="black" if value > 0.6 else "white")
    fig.colorbar(image, ax=axes[0].tolist(), shrink=0.8, label="edge frequency")
    return fig


def plot_robustness(study: RobustnessStudy):
    """Heat maps over (alpha1, alpha2): share of subjects with Fig. 6's structure, and with everything.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True)
    step1 = study.alpha1[1] - study.alpha1[0] if len(study.alpha1) > 1 else 1.0
    step2 = study.alpha2[1] - study.alpha2[0] if len(study.alpha2) > 1 else 1.0
    extent = (study.alpha1[0] - step1 / 2, study.alpha1[-1] + step1 / 2,
              study.alpha2[0] - step2 / 2, study.alpha2[-1] + step2 / 2)
    panels = ((study.mean_mismatches, "mean edges by which Alg. 2 misses Fig. 6",
               f"edges (mean of {study.n_subjects} subjects)", "magma_r", None),
              (study.frequency, "share with Fig. 6, Table 2 and 000001111 exactly\n"
               f"(max {study.frequency.max():.3f})", "share of subjects", "viridis", 1.0))
    for ax, (values, title, label, cmap, top) in zip(axes, panels):
        image = ax.imshow(values.T, origin="lower", aspect="auto", cmap=cmap, vmin=0, vmax=top,
                          extent=extent)
        ax.plot(*study.shipped, marker="*", color="red", markersize=12, linestyle="none",
                label="shipped data set's (α1, α2)")
        ax.set_xlabel("α1")
        ax.set_title(title, fontsize=10)
        fig.colorbar(image, ax=ax, label=label)
    axes[0].set_ylabel("α2")
    axes[0].legend(loc="lower right", fontsize=8)
    return fig


_METRIC_LABELS = {
    "shd": "structural Hamming distance",
    "recall": "edge recall",
    "precision": "edge precision",
    "cpt_agreement": "CPT agreement",
    "accuracy": "held-out pairwise accuracy",
    "optimum_hamming": "Hamming distance of optimum",
}


def plot_learning_curves(frame, metrics=("shd", "cpt_agreement", "accuracy", "optimum_hamming")):
    """Plot learning curves: one row per design, one column per metric.

    Parameters
    ----------
    frame : pandas.DataFrame
        Rows of :func:`learning_curve` (several designs, noises and learners
        may be concatenated).
    metrics : sequence of str
        Columns to plot.

    Returns
    -------
    matplotlib.figure.Figure
        Median over planted nets against the number of comparisons, with the
        inter-quartile band; colour = learner, line style = noise level.
    """
    import matplotlib.pyplot as plt

    missing = [m for m in metrics if m not in frame.columns]
    if missing:
        raise InputError(f"learning-curve frame has no column(s) {missing}")
    designs = list(dict.fromkeys(frame["design"]))
    learners = list(dict.fromkeys(frame["learner"]))
    noises = sorted(set(frame["noise"]))
    styles = ["-", "--", ":", "-."]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(len(designs), len(metrics), figsize=(3.6 * len(metrics), 3.0 * len(designs)),
                             squeeze=False, constrained_layout=True)
    for r, design in enumerate(designs):
        for c, metric in enumerate(metrics):
            ax = axes[r, c]
            for li, learner in enumerate(learners):
                for ni, noise in enumerate(noises):
                    part = frame[(frame["design"] == design) & (frame["learner"] == learner)
                                 & (frame["noise"] == noise)]
                    if part.empty:
                        continue
                    grouped = part.groupby("n_comparisons")[metric]
                    x = np.array(grouped.median().index, dtype=float)
                    ax.plot(x, grouped.median().to_numpy(), styles[ni % len(styles)],
                            color=colours[li % len(colours)], label=f"{learner}, noise {noise:g}")
                    ax.fill_between(x, grouped.quantile(0.25).to_numpy(), grouped.quantile(0.75).to_numpy(),
                                    color=colours[li % len(colours)], alpha=0.12, linewidth=0)
            ax.set_xscale("log")
            ax.set_title(f"{design}: {_METRIC_LABELS.get(metric, metric)}", fontsize=9)
            ax.set_xlabel("training comparisons")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    return fig
