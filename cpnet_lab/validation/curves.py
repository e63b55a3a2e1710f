"""Learning curves: each learner against planted nets as the training set grows.

:func:`learning_curve` runs the experiment and returns one row per (learner, planted
net, size); :func:`plot_learning_curves` draws the medians with inter-quartile bands
(notebook 08's ``fig_learning_curves``).
"""

from __future__ import annotations

import time

import numpy as np

from cpnet_lab.errors import InputError, LearningError
from cpnet_lab.rng import spawn
from cpnet_lab.validation.learners import LEARNERS, learn
from cpnet_lab.validation.metrics import evaluate, pairwise_accuracy
from cpnet_lab.validation.planted import DESIGNS, _noise_fraction, flip_comparisons, planted_cpnet, \
    sample_comparisons
from cpnet_lab.validation.tables import _integer

__all__ = ["learning_curve", "plot_learning_curves"]


def learning_curve(sizes, n_nets: int = 20, n_variables: int = 9, max_parents: int = 2,
                   design: str = "ranking", noise: float = 0.0, learners=("alg2", "consistency"),
                   learner_options: dict | None = None, n_test: int = 300, seed=None):
    """Metrics of each learner against planted nets, as the training set grows.

    Parameters
    ----------
    sizes : sequence of int
        Training-set sizes in comparisons (see :func:`sample_comparisons`;
        the ranking design rounds up to a whole ranking).
    n_nets : int
        Planted nets per size (the same nets for every size and learner).
    n_variables, max_parents : int
        Passed to :func:`planted_cpnet`.
    design : {"ranking", "swap"}
        How training and held-out comparisons are drawn.
    noise : float
        Fraction of flipped training comparisons; the held-out set is clean.
    learners : sequence of str
        Names in :data:`LEARNERS`.
    learner_options : dict, optional
        ``{learner name: {option: value}}``.
    n_test : int
        Held-out comparisons per planted net (same design).
    seed : int, numpy.random.Generator or None

    Returns
    -------
    pandas.DataFrame
        One row per (learner, net, size): ``learner``, ``design``, ``noise``,
        ``size``, ``n_comparisons``, ``net``, the :func:`evaluate` metrics,
        ``oracle_accuracy`` (the planted net's own accuracy on the held-out
        set: below 1 for rankings, whose incomparable pairs the linear
        extension orders one way and the ordering query maybe the other) and
        ``seconds`` (learning time).

    Examples
    --------
    >>> from cpnet_lab.validation import learning_curve
    >>> frame = learning_curve([10, 40], n_nets=2, n_variables=5, design="swap",
    ...                        learners=("consistency",), n_test=20, seed=0)
    >>> frame.shape[0], sorted(set(frame["n_comparisons"]))
    (4, [10, 40])
    >>> bool(frame["cpt_agreement"].between(0, 1).all())
    True
    """
    import pandas as pd

    sizes = [_integer(s, f"sizes[{i}]", 1) for i, s in enumerate(sizes)]
    if not sizes:
        raise InputError("sizes must hold at least one training-set size")
    n_nets = _integer(n_nets, "n_nets", 1)
    noise = _noise_fraction(noise)
    if design not in DESIGNS:
        raise InputError(f"design must be one of {DESIGNS}, got {design!r}")
    unknown = [name for name in learners if name not in LEARNERS]
    if unknown:
        raise LearningError(f"unknown learner(s) {unknown}; choose from {sorted(LEARNERS)}")
    learner_options = dict(learner_options or {})
    rows = []
    for net_index, rng in enumerate(spawn(seed, n_nets)):
        planted = planted_cpnet(n_variables, max_parents, seed=rng)
        weights = planted.utility_weights(rng)
        test = sample_comparisons(planted, design, n_test, seed=rng, weights=weights)
        oracle = pairwise_accuracy(planted, test)
        for size in sizes:
            train = sample_comparisons(planted, design, size, seed=rng, weights=weights)
            train = flip_comparisons(train, noise, seed=rng)
            for name in learners:
                start = time.perf_counter()
                learned = learn(name, train, **learner_options.get(name, {}))
                seconds = time.perf_counter() - start
                metrics = evaluate(planted, learned, test)
                rows.append({"learner": name, "design": design, "noise": noise, "size": size,
                             "n_comparisons": len(train), "net": net_index, **metrics,
                             "oracle_accuracy": oracle, "seconds": seconds})
    return pd.DataFrame(rows)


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

