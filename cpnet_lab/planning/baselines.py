"""The planners the paper's introduction criticises: K nearest neighbours and the best sample (§1)."""

from __future__ import annotations

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import PlanningError
from cpnet_lab.planning.decoding import check_trajectory_set

__all__ = ["knn_baseline", "best_ranked_baseline", "knn_neighbours", "ERRATA"]


def knn_neighbours(array, query, k):
    """Target distances of all recordings and the indices of the k nearest (stable order)."""
    distances = np.linalg.norm(array[:, -1] - query, axis=1)
    return distances, np.argsort(distances, kind="stable")[:k]


def knn_baseline(trajectories, query_target=None, k: int = 3, weighting: str = "uniform") -> np.ndarray:
    """The K-nearest-neighbour planner the paper's introduction criticises.

    The k recordings whose targets are nearest ``query_target`` are averaged
    point by point.

    Parameters
    ----------
    trajectories : array_like, shape (K, 11, 3)
    query_target : array_like, shape (3,), optional
        Default: the mean recorded target.
    k : int, optional
        Neighbours, 1 <= k <= K.
    weighting : {"uniform", "distance"}, optional
        Equal weights or inverse target distance.

    Returns
    -------
    numpy.ndarray, shape (11, 3)
        Starts at D0 (the average of D0-relative starts is re-zeroed).

    Examples
    --------
    >>> import numpy as np
    >>> line = np.linspace(0, 1, 11)[:, None] * np.array([0.0, 0.3, -0.38])
    >>> knn_baseline([line, 1.1 * line, 0.8 * line], k=2)[-1].round(3).tolist()   # mean of line and 1.1 line
    [0.0, 0.315, -0.399]
    """
    array, _ = check_trajectory_set(trajectories)
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= array.shape[0]:
        raise PlanningError(f"k must be an integer in [1, {array.shape[0]}], got {k!r}")
    if weighting not in ("uniform", "distance"):
        raise PlanningError(f"weighting must be 'uniform' or 'distance', got {weighting!r}")
    query = array[:, -1].mean(axis=0) if query_target is None else np.asarray(query_target, dtype=float)
    if query.shape != (3,) or not np.all(np.isfinite(query)):
        raise PlanningError(f"query_target must be a finite 3-vector, got {query_target!r}")
    distances, nearest = knn_neighbours(array, query, k)
    w = np.ones(k) if weighting == "uniform" else 1.0 / np.maximum(distances[nearest], 1e-6)
    out = np.tensordot(w / w.sum(), array[nearest], axes=1)
    out[0] = 0.0
    return out


def best_ranked_baseline(trajectories, ranks) -> np.ndarray:
    """The best-ranked recording (first on ties), shape (11, 3)."""
    array, rank_array = check_trajectory_set(trajectories, ranks)
    return array[int(np.argmin(rank_array))].copy()


# --- Errata ----------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="planning-knn-baseline",
        where="§1 (ANN and K-nearest-neighbour planners 'cannot obtain the optimal trajectory which not "
              "been sampled')",
        kind="reconstruction",
        paper="The K-nearest-neighbour planner is criticised but not specified.",
        ours="knn_baseline: the k recorded trajectories whose targets are nearest the query target, "
             "averaged point by point (optionally inverse-distance weighted); best_ranked_baseline: the "
             "rank-1 recording.",
        why="The usual KNN planner from demonstrations (interpolating the demonstrations nearest the "
            "task query); with one target it averages demonstrations without regard to comfort.",
    ),
)
