"""Learning curves: each learner against planted nets as the training set grows.

:func:`learning_curve` runs the experiment and returns one row per (learner, planted
net, size); :func:`cpnet_lab.validation.plots.plot_learning_curves` draws the medians
with inter-quartile bands (notebook 08's ``fig_learning_curves``).
"""

from __future__ import annotations

import time

import numpy as np

from cpnet_lab.errors import InputError, LearningError
from cpnet_lab.rng import spawn
from cpnet_lab.learning.arrays import _integer, to_preference_database
from cpnet_lab.learning.registry import LEARNERS, fit_learner
from cpnet_lab.validation.scores import evaluate, pairwise_accuracy
from cpnet_lab.validation.planted import DESIGNS, _noise_fraction, flip_comparisons, planted_cpnet, \
    sample_comparisons

__all__ = ["PAPER_SIZE", "learning_curve", "curve_verdict"]

#: Training comparisons of the paper (10 trajectories, all pairs).
PAPER_SIZE = 45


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
            database = to_preference_database(train)
            for name in learners:
                start = time.perf_counter()
                learned = fit_learner(name, database, **learner_options.get(name, {})).cpnet_
                seconds = time.perf_counter() - start
                metrics = evaluate(planted, learned, test)
                rows.append({"learner": name, "design": design, "noise": noise, "size": size,
                             "n_comparisons": len(train), "net": net_index, **metrics,
                             "oracle_accuracy": oracle, "seconds": seconds})
    return pd.DataFrame(rows)


# (quantity, learner, metric, design or None for both, size: "all", "paper" or "largest")
_VERDICT = (
    ("edge precision, any design, noise and size", "alg2", "precision", None, "all"),
    ("edge recall, any design, noise and size", "alg2", "recall", None, "all"),
    ("held-out accuracy, any design, noise and size", "alg2", "accuracy", None, "all"),
    ("Hamming distance of the optimum, any design, noise and size", "alg2", "optimum_hamming", None, "all"),
    ("held-out accuracy, swaps, largest size", "alg2_vote", "accuracy", "swap", "largest"),
    ("held-out accuracy, rankings, largest size", "alg2_vote", "accuracy", "ranking", "largest"),
    ("Hamming distance of the optimum, swaps, largest size", "alg2_vote", "optimum_hamming", "swap", "largest"),
    ("SHD, swaps, largest size", "consistency", "shd", "swap", "largest"),
    ("SHD, rankings, any size", "consistency", "shd", "ranking", "all"),
    ("edge recall, rankings, any size", "consistency", "recall", "ranking", "all"),
    ("edge recall, rankings, paper's size", "alg2", "recall", "ranking", "paper"),
    ("edge recall, rankings, paper's size", "consistency", "recall", "ranking", "paper"),
    ("edge precision, rankings, paper's size", "alg2", "precision", "ranking", "paper"),
    ("edge precision, rankings, paper's size", "consistency", "precision", "ranking", "paper"),
)


def curve_verdict(frame, n_variables: int = 9):
    """The quantities a verdict on the learning curves quotes, as ranges of means over the planted nets.

    Each quantity is the mean over planted nets of one metric of one learner,
    taken per (design, noise, size) cell; ``low`` and ``high`` are the
    smallest and largest such mean over the cells the quantity covers (any
    size, the size closest to :data:`PAPER_SIZE`, or the largest size; one
    design or both; every noise level).  Two reference rows give what a
    random optimum would score (``n_variables / 2`` differing values) and the
    largest possible SHD (``n_variables (n_variables - 1) / 2`` pairs).
    Quantities of learners or designs absent from ``frame`` are left out.

    Parameters
    ----------
    frame : pandas.DataFrame
        Rows of :func:`learning_curve` (several designs, noises and learners
        may be concatenated).
    n_variables : int
        Variables of the planted nets.

    Returns
    -------
    pandas.DataFrame
        Columns ``learner``, ``quantity``, ``cells`` (how many cells the range
        covers), ``low``, ``high``.

    Examples
    --------
    >>> import pandas as pd
    >>> frame = pd.DataFrame({"learner": "alg2", "design": "swap", "noise": 0.0, "size": [10, 10, 45, 45],
    ...                       "net": [0, 1, 0, 1], "precision": [0.1, 0.3, 0.0, 0.2], "recall": 0.5,
    ...                       "accuracy": 0.5, "optimum_hamming": 4.0, "shd": 3})
    >>> verdict = curve_verdict(frame)
    >>> first = verdict.iloc[0]
    >>> print(f"{first.quantity}: {first.low:g} to {first.high:g} over {first.cells} cells")
    edge precision, any design, noise and size: 0.1 to 0.2 over 2 cells
    """
    import pandas as pd

    n_variables = _integer(n_variables, "n_variables", 1)
    missing = {"learner", "design", "noise", "size"} - set(frame.columns)
    if missing:
        raise InputError(f"learning-curve frame has no column(s) {sorted(missing)}")
    sizes = np.array(sorted(set(frame["size"])))
    if not len(sizes):
        raise InputError("learning-curve frame has no rows")
    chosen = {"all": None, "largest": sizes[-1], "paper": sizes[np.argmin(np.abs(sizes - PAPER_SIZE))]}
    rows = []
    for quantity, learner, metric, design, size in _VERDICT:
        part = frame[frame["learner"] == learner]
        if design is not None:
            part = part[part["design"] == design]
        if chosen[size] is not None:
            part = part[part["size"] == chosen[size]]
            quantity = quantity.replace("paper's size", f"size {chosen[size]}").replace(
                "largest size", f"size {chosen[size]}")
        if part.empty:
            continue
        if metric not in part.columns:
            raise InputError(f"learning-curve frame has no column {metric!r}")
        means = part.groupby(["design", "noise", "size"])[metric].mean()
        rows.append({"learner": learner, "quantity": quantity, "cells": len(means),
                     "low": float(means.min()), "high": float(means.max())})
    rows.append({"learner": "(random optimum)", "quantity": "Hamming distance of the optimum", "cells": 0,
                 "low": n_variables / 2, "high": n_variables / 2})
    rows.append({"learner": "(any)", "quantity": "largest possible SHD", "cells": 0,
                 "low": float(n_variables * (n_variables - 1) // 2),
                 "high": float(n_variables * (n_variables - 1) // 2)})
    return pd.DataFrame(rows, columns=["learner", "quantity", "cells", "low", "high"])


