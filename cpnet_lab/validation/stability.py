"""Stability on the paper's ten trajectories: leave-one-out accuracy and bootstrap edges.

:func:`paper_data` is the reconstructed judged trajectories of Sec. 4 as arrays;
:func:`leave_one_out` scores each learner on the pairs of a held-out trajectory;
:func:`bootstrap_edge_frequencies` counts how often each edge is learned over bootstrap
resamples, and :func:`cpnet_lab.validation.plots.plot_edge_stability` draws those frequencies (notebook 08's
``fig_edge_stability``).
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.errors import InputError, LearningError
from cpnet_lab.learning import as_outcome
from cpnet_lab.reproduction import dataset
from cpnet_lab.reproduction.sources import DataSet, load_data
from cpnet_lab.rng import make_rng
from cpnet_lab.learning.arrays import Comparisons, _as_table, _binary_matrix, _integer, to_preference_database
from cpnet_lab.learning.registry import LEARNERS, fit_learner
from cpnet_lab.validation.scores import pairwise_accuracy

__all__ = ["paper_data", "leave_one_out", "bootstrap_edge_frequencies"]


def _ranked_comparisons(outcomes: np.ndarray, beats: np.ndarray, attributes, keep) -> Comparisons | None:
    """Every judged pair among rows ``keep``: ``beats[a, b]`` means ``a`` was preferred to ``b``."""
    better, worse = [], []
    for a in keep:
        for b in keep:
            if beats[a, b] and not np.array_equal(outcomes[a], outcomes[b]):
                better.append(outcomes[a])
                worse.append(outcomes[b])
    if not better:
        return None
    return Comparisons(np.array(better), np.array(worse), attributes)


def _beats(judgments, k: int) -> np.ndarray:
    """The (k, k) "row preferred to column" matrix of scores (k,) or index pairs (m, 2)."""
    if isinstance(judgments, (str, bytes)):
        raise InputError(f"judgments must be {k} scores or (better, worse) index pairs, got {judgments!r}")
    array = np.asarray(judgments)
    if array.dtype == bool or array.dtype.kind not in "iuf":
        raise InputError(f"judgments must be numbers: {k} scores or (better, worse) index pairs, "
                         f"got dtype {array.dtype}")
    if array.shape == (k,):
        scores = array.astype(float)
        if not np.isfinite(scores).all():
            raise InputError(f"scores must be {k} finite numbers, got {judgments!r}")
        return scores[:, None] > scores[None, :]
    if array.ndim == 2 and array.shape[1] == 2 and array.dtype.kind in "iu":
        if array.size and (array.min() < 0 or array.max() >= k):
            raise InputError(f"judgment pairs must index the {k} outcomes (0..{k - 1}), got {array.min()}..{array.max()}")
        beats = np.zeros((k, k), dtype=bool)
        beats[array[:, 0], array[:, 1]] = True
        return beats
    raise InputError(f"judgments must be {k} scores or an (m, 2) integer array of (better, worse) "
                     f"indices, got shape {array.shape}")


def _judged(outcomes, judgments, attributes):
    outcomes = np.asarray(outcomes)
    attributes = tuple(attributes)
    if outcomes.ndim != 2 or outcomes.shape[1] != len(attributes):
        raise InputError(f"outcomes must have shape (k, {len(attributes)}) for attributes "
                         f"{list(attributes)}, got {outcomes.shape}")
    beats = _beats(judgments, outcomes.shape[0])
    if np.unique(outcomes, axis=0).shape[0] != outcomes.shape[0]:
        raise InputError("outcomes must be distinct trajectories")
    return _binary_matrix(outcomes, len(attributes), "outcomes"), beats, attributes


def paper_data(data=None) -> dict:
    """The ten judged trajectories of Sec. 4 as arrays, and Alg. 2's recommended thresholds.

    A view over :func:`cpnet_lab.reproduction.sources.load_data`, the one way to
    the shipped reaches.

    Parameters
    ----------
    data : cpnet_lab.reproduction.sources.DataSet, optional
        Default ``load_data("dataset")``, the reconstructed data set.

    Returns
    -------
    dict
        ``outcomes`` (int8 array, shape (k, n)), ``judgments`` (int array,
        shape (m, 2): the (better, worse) indices into ``outcomes``),
        ``scores`` (shape (k,)), ``names``, ``attributes`` (``P1..Pn``) and
        ``alg2_options`` (``alpha1``, ``alpha2`` of :mod:`cpnet_lab.reproduction.dataset`).

    Raises
    ------
    InputError
        ``data`` is not a DataSet.

    Examples
    --------
    >>> paper = paper_data()
    >>> paper["outcomes"].shape, paper["judgments"].shape, paper["names"][0]
    ((10, 9), (45, 2), 'T4')
    """
    data = load_data("dataset") if data is None else data
    if not isinstance(data, DataSet):
        raise InputError(f"paper_data needs a DataSet from load_data, got {type(data).__name__}")
    attributes = tuple(data.database.attributes)
    names = list(data.names)
    outcomes = np.array([as_outcome(data.outcomes[n], len(attributes)) for n in names], dtype=np.int8)
    index = {n: i for i, n in enumerate(names)}
    judgments = np.array([(index[b], index[w]) for b, w in data.judgments], dtype=int).reshape(-1, 2)
    return {"outcomes": outcomes, "judgments": judgments, "scores": np.asarray(data.scores, dtype=float),
            "names": names, "attributes": attributes,
            "alg2_options": {"alpha1": float(dataset.ALPHA1), "alpha2": float(dataset.ALPHA2)}}


def leave_one_out(outcomes, judgments, attributes, learners=("alg2", "consistency"),
                  learner_options: dict | None = None, names=None):
    """Leave-one-trajectory-out accuracy of each learner on a scored set.

    For each trajectory ``t``: learn from every pair among the others, then
    score the learned net on the pairs that involve ``t``.

    Parameters
    ----------
    outcomes : array_like of 0/1, shape (k, n)
        Distinct encoded trajectories (the paper's ten).
    judgments : array_like, shape (k,) or (m, 2)
        Scores (higher is better; equal scores give no pair) or the judged
        pairs as (better, worse) row indices into ``outcomes`` (intransitive
        judgments allowed).
    attributes : sequence of str
        The ``n`` attribute names.
    learners, learner_options
        As for :func:`learning_curve`.
    names : sequence of str, optional
        Trajectory labels, default ``T1..Tk``.

    Returns
    -------
    pandas.DataFrame
        One row per (learner, left-out trajectory): ``learner``, ``left_out``,
        ``n_train``, ``n_test``, ``accuracy``.

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.validation import leave_one_out
    >>> outcomes = np.array([[1, 1, 0], [1, 0, 0], [0, 1, 1], [0, 0, 1]])
    >>> scores = [4.0, 3.0, 2.0, 1.0]
    >>> loo = leave_one_out(outcomes, scores, ("A", "B", "C"), learners=("consistency",))
    >>> list(loo["left_out"]), loo["accuracy"].tolist()
    (['T1', 'T2', 'T3', 'T4'], [1.0, 1.0, 1.0, 1.0])
    """
    import pandas as pd

    outcomes, beats, attributes = _judged(outcomes, judgments, attributes)
    k = outcomes.shape[0]
    names = list(names) if names is not None else [f"T{i + 1}" for i in range(k)]
    learner_options = dict(learner_options or {})
    rows = []
    for left in range(k):
        others = [i for i in range(k) if i != left]
        train = _ranked_comparisons(outcomes, beats, attributes, others)
        better = [outcomes[i] for i in others if beats[i, left]] + [outcomes[left] for i in others if beats[left, i]]
        worse = [outcomes[left] for i in others if beats[i, left]] + [outcomes[i] for i in others if beats[left, i]]
        if train is None or not better:
            continue
        test = Comparisons(np.array(better), np.array(worse), attributes)
        for name in learners:
            learned = fit_learner(name, to_preference_database(train), **learner_options.get(name, {})).cpnet_
            rows.append({"learner": name, "left_out": names[left], "n_train": len(train),
                         "n_test": len(test), "accuracy": pairwise_accuracy(learned, test)})
    return pd.DataFrame(rows, columns=["learner", "left_out", "n_train", "n_test", "accuracy"])


def bootstrap_edge_frequencies(outcomes, judgments, attributes, learner: str = "alg2",
                               n_resamples: int = 200, seed=None, learner_options: dict | None = None):
    """How often each edge is learned over bootstrap resamples of the trajectories.

    Each resample draws ``k`` trajectories with replacement; repeated draws
    of one trajectory add no pair, so a resample holds the judged pairs
    among its distinct trajectories.

    Parameters
    ----------
    outcomes, judgments, attributes
        As for :func:`leave_one_out`.
    learner : str
        Name in :data:`LEARNERS`.
    n_resamples : int
        Number of bootstrap resamples ``>= 1``.
    seed : int, numpy.random.Generator or None
    learner_options : dict, optional
        Options of that learner.

    Returns
    -------
    pandas.DataFrame
        Shape (n, n): entry ``[parent, child]`` is the fraction of usable
        resamples whose learned net has the edge ``parent -> child``;
        ``frame.attrs["n_used"]`` counts the usable resamples.

    Examples
    --------
    Four reaches ranked so that ``B`` copies ``A`` (``11 > 10 > 00 > 01``);
    a resample shows the dependency only when it keeps the telling pairs:

    >>> import numpy as np
    >>> outcomes = np.array([[1, 1], [1, 0], [0, 0], [0, 1]])
    >>> freq = bootstrap_edge_frequencies(outcomes, [4.0, 3.0, 2.0, 1.0], ("A", "B"),
    ...                                   learner="consistency", n_resamples=20, seed=0,
    ...                                   learner_options={"max_parents": 1})
    >>> freq.values.tolist(), freq.attrs["n_used"]          # rows: parent, columns: child
    ([[0.0, 0.15], [0.0, 0.0]], 20)
    """
    import pandas as pd

    outcomes, beats, attributes = _judged(outcomes, judgments, attributes)
    n_resamples = _integer(n_resamples, "n_resamples", 1)
    if learner not in LEARNERS:
        raise LearningError(f"unknown learner {learner!r}; choose from {sorted(LEARNERS)}")
    rng = make_rng(seed)
    k, n = outcomes.shape
    counts = np.zeros((n, n))
    used = 0
    for _ in range(n_resamples):
        keep = sorted(set(int(i) for i in rng.integers(0, k, size=k)))
        train = _ranked_comparisons(outcomes, beats, attributes, keep)
        if train is None:
            continue
        fitted = fit_learner(learner, to_preference_database(train), **dict(learner_options or {}))
        learned = _as_table(fitted.cpnet_, variables=attributes)
        for parent, child in learned.edges():
            counts[parent, child] += 1
        used += 1
    frame = pd.DataFrame(counts / max(used, 1), index=list(attributes), columns=list(attributes))
    frame.index.name = "parent"
    frame.columns.name = "child"
    frame.attrs["n_used"] = used
    return frame


