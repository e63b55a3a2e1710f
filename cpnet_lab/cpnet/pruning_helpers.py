"""Small pure helpers of the dominance search: path weights of the flip potentials, forward
pruning of one variable's values, and union-find."""

from __future__ import annotations

import numpy as np

__all__ = ["path_weights", "find", "binary_kept", "closure"]


def path_weights(children, sizes):
    """``paths[X, Y]``: sum over directed paths X -> ... -> Y of the product of ``|D(C)| - 1`` over
    the path's nodes after X (1 on the diagonal); and which columns fit int64 exactly.

    With these weights, ``phi_Y(o) = sum_X paths[X, Y] * pos_X(o)`` drops by at least 1 when ``Y``
    flips and never rises when another variable flips: the penalty of Li et al. (their weight
    is the row sum) split into one potential per variable.

    Parameters
    ----------
    children : sequence of sequence of int
        Children of each variable; variables are in topological order.
    sizes : sequence of int
        Domain sizes.

    Returns
    -------
    paths : numpy.ndarray of int64, shape (m, m)
    exact : numpy.ndarray of bool, shape (m,)

    Examples
    --------
    >>> paths, exact = path_weights([[1, 2], [2], []], [2, 2, 2])
    >>> paths.tolist(), exact.tolist()
    ([[1, 1, 2], [0, 1, 1], [0, 0, 1]], [True, True, True])
    """
    m = len(sizes)
    exact_rows = np.eye(m, dtype=np.int64)
    approx = np.eye(m)                          # float copy to detect int64 overflow
    for x in range(m - 1, -1, -1):              # local order is topological: children come later
        for c in children[x]:
            exact_rows[x] += (sizes[c] - 1) * exact_rows[c]
            approx[x] += (sizes[c] - 1) * approx[c]
    exact = approx.max(axis=0, initial=0) * m * max(sizes) < 2.0 ** 52
    return np.where(exact, exact_rows, 0), exact


def find(root, i):
    while root[i] != i:
        root[i] = root[root[i]]
        i = root[i]
    return i


def binary_kept(s, t, best, improving):
    """Forward pruning of a binary variable: kept values from ``s`` to ``t`` when the kept
    rows prefer the values in ``best``; None if ``t`` is out of reach."""
    up = (1 - s) in best if improving else s in best          # can leave s
    back = t in best if improving else (1 - t) in best        # can enter t from the other value
    if s != t:
        return {0, 1} if up else None
    return {0, 1} if up and back else {s}


def closure(seed, keys, rows, pos, better):
    """Values reachable from ``seed`` by improving (``better``) or worsening steps under the rows ``keys``."""
    found = set(seed)
    grew = True
    while grew:
        grew = False
        for k in keys:
            order, rank = rows[k], pos[k]
            if better:
                cut = max(rank[v] for v in found)
                new = order[:cut]
            else:
                cut = min(rank[v] for v in found)
                new = order[cut + 1:]
            before = len(found)
            found.update(new)
            grew |= len(found) != before
    return found
