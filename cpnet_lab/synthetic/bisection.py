"""The planner's edge bisections with their tries batched: the same decisions, fewer array calls.

:func:`cpnet_lab.synthetic.plan.plan_reach` solves for each edge of a reach by bisection on an
integer detected frame (:func:`cpnet_lab.synthetic.plan._solve_monotone` and
:func:`~cpnet_lab.synthetic.plan._solve_centred`, one try at a time).  Each try costs a few
dozen small array operations, so the time goes into call overhead, not arithmetic.  Here the
tries are asked for in batches:

* a bisection of ``depth`` more rounds can only visit the ``2**depth - 1`` midpoints of the
  tree below its current interval; all of them are tried at once and the bisection then walks
  the tree with the same comparisons (the midpoints are computed by the same expression from
  the same bounds, so they are the same numbers);
* a bisection whose rounds have all gone the same way (the wanted frame lies beyond one end of
  the bracket, or near it) is likely to keep going that way: its remaining rounds along that
  line are one batch, and where it turns the trees take over again;
* the two end searches of :func:`solve_centred` run in lockstep, and its ``samples`` points are
  one batch for every threshold.

``batch(xs, thresholds)`` gives, per threshold, the frame of every ``x`` (None: the batch could
not tell, and ``one(x, threshold)`` is asked, only for a try the bisection actually reads).  The
results are those of the one-try-at-a-time bisection whenever ``batch`` and ``one`` agree with
its ``detect`` (tested).

Examples
--------
>>> steps = lambda x, threshold=None: int(x * 100)          # a monotone integer "detection"
>>> batch = lambda xs, thresholds: [[steps(x) for x in xs] for _ in thresholds]
>>> x, frame = solve_monotone(batch, steps, 37, 0.0, 1.0, increasing=True)
>>> frame, bool(0.37 <= x < 0.38)
(37, True)
"""

from __future__ import annotations

import numpy as np

__all__ = ["solve_monotone", "solve_centred"]


def _line(a: float, b: float, count: int, up: bool) -> list:
    """Midpoints of ``count`` bisection rounds below [a, b] that all keep the upper half (``up``) or the lower."""
    midpoints = []
    for _ in range(count):
        middle = 0.5 * (a + b)
        midpoints.append(middle)
        a, b = (middle, b) if up else (a, middle)
    return midpoints


def _tree(a: float, b: float, depth: int) -> list:
    """Midpoints of the bisection tree below [a, b], ``depth`` levels, heap order.

    Node ``i`` is the midpoint ``0.5 * (lo + hi)`` of its interval; its children (indices
    ``2 i + 1`` and ``2 i + 2``) bisect ``[lo, mid]`` and ``[mid, hi]``.
    """
    nodes, midpoints = [(a, b)], []
    for _ in range(depth):
        below = []
        for lo, hi in nodes:
            middle = 0.5 * (lo + hi)
            midpoints.append(middle)
            below += [(lo, middle), (middle, hi)]
        nodes = below
    return midpoints


class _Tries:
    """One batch of tries: frames per threshold, a missing one asked of ``one`` when read."""

    def __init__(self, batch, one, xs, thresholds):
        self.xs, self.thresholds, self.one = xs, thresholds, one
        self.frames = [list(row) for row in batch(xs, thresholds)]

    def frame(self, i: int, which: int = 0) -> int:
        found = self.frames[which][i]
        if found is None:
            found = self.frames[which][i] = self.one(self.xs[i], self.thresholds[which])
        return found


def solve_monotone(batch, one, want_frame: int, low: float, high: float, increasing: bool, rounds: int = 20,
                   depth: int = 3):
    """Bisection for ``x`` in [low, high] whose detected frame is ``want_frame``, tries batched.

    The result of :func:`cpnet_lab.synthetic.plan._solve_monotone` with
    ``detect(x) = one(x, None)``, whenever ``batch`` agrees with ``one``.

    Parameters
    ----------
    batch : callable
        ``batch(xs, thresholds)``: per threshold, a list of the frame (int) or None of every ``x``.
    one : callable
        ``one(x, threshold)``: the frame of one ``x`` (asked where ``batch`` gave None).
    want_frame : int
        The frame sought.
    low, high : float
        Bracket of ``x``.
    increasing : bool
        Whether the frame grows with ``x`` (else it falls).
    rounds : int
        Most bisection rounds.
    depth : int
        Rounds tried per batch (``2**depth - 1`` tries).

    Returns
    -------
    tuple
        ``(x, frame)`` of the closest try (the first hit of ``want_frame``).

    Examples
    --------
    >>> falling = lambda x, threshold=None: 100 - int(x * 100)
    >>> batch = lambda xs, thresholds: [[falling(x) for x in xs] for _ in thresholds]
    >>> solve_monotone(batch, falling, 60, 0.0, 1.0, increasing=False)[1]
    60
    """
    best, done, first, turned = None, 0, None, False
    while done < rounds:
        straight = first is not None and not turned        # every round so far went the same way
        levels = rounds - done if straight else min(depth, rounds - done)
        points = _line(low, high, levels, first) if straight else _tree(low, high, levels)
        tries, i = _Tries(batch, one, points, (None,)), 0
        for level in range(levels):
            x, frame = points[i], tries.frame(i)
            done += 1
            if best is None or abs(frame - want_frame) < abs(best[1] - want_frame):
                best = (x, frame)
            if frame == want_frame:
                return best
            up = (frame < want_frame) == increasing
            if up:
                low, i = x, 2 * i + 2
            else:
                high, i = x, 2 * i + 1
            first = up if first is None else first
            turned = turned or up != first
            if straight:
                if turned:                                   # the line is left: trees from here on
                    break
                i = level + 1
    return best


def solve_centred(batch, one, want_frame: int, low: float, high: float, increasing: bool, band=(),
                  rounds: int = 8, samples: int = 9, depth: int = 3, end_depth: int = 2):
    """:func:`solve_monotone`, then the ``x`` that keeps the detection steadiest, tries batched.

    The result of :func:`cpnet_lab.synthetic.plan._solve_centred` with ``detect = one``,
    whenever ``batch`` agrees with ``one``: the interval of ``x`` that hits ``want_frame`` is
    found by two ``rounds``-round bisections from the hit outwards (run in lockstep), and of
    ``samples`` points across it the one whose detections at the thresholds of ``band`` miss
    ``want_frame`` by the fewest frames in total is taken (the one nearest the middle among
    equals).

    Parameters
    ----------
    batch, one, want_frame, low, high, increasing, depth
        As for :func:`solve_monotone`.
    end_depth : int
        Rounds of the end searches per batch (``2 (2**end_depth - 1)`` tries).
    band : sequence of float
        Further thresholds (m/s) the steadiness is judged at.
    rounds : int
        Rounds of each end search.
    samples : int
        Points tried across the interval.

    Returns
    -------
    tuple
        ``(x, frame)``.

    Examples
    --------
    >>> def detect(x, threshold=None):       # a wider threshold band shifts the frame near the ends
    ...     shift = 0 if threshold is None or 0.3 < x < 0.35 else 1
    ...     return int(x * 10) + shift
    >>> batch = lambda xs, thresholds: [[detect(x, c) for x in xs] for c in thresholds]
    >>> x, frame = solve_centred(batch, detect, 3, 0.0, 1.0, increasing=True, band=(0.04,))
    >>> frame, bool(0.3 < x < 0.35)
    (3, True)
    """
    x, frame = solve_monotone(batch, one, want_frame, low, high, increasing, depth=depth)
    if frame != want_frame:
        return x, frame
    ends, done = [[x, low], [x, high]], 0          # (inside, outside) of each end
    while done < rounds:
        levels = min(end_depth, rounds - done)
        trees = [_tree(inside, outside, levels) for inside, outside in ends]
        tries = _Tries(batch, one, trees[0] + trees[1], (None,))
        for side, tree in enumerate(trees):
            i = 0
            for _ in range(levels):
                middle = tree[i]
                if tries.frame(side * len(tree) + i) == want_frame:
                    ends[side][0], i = middle, 2 * i + 2
                else:
                    ends[side][1], i = middle, 2 * i + 1
        done += levels
    first, last = ends[0][0], ends[1][0]
    centre = 0.5 * (first + last)
    points = np.linspace(first, last, samples)
    tries = _Tries(batch, one, list(points), (None, *band))
    cost = [(sum(abs(tries.frame(i, 1 + j) - want_frame) for j in range(len(band))), abs(v - centre), v)
            for i, v in enumerate(points)]
    chosen = min(range(samples), key=cost.__getitem__)
    best = cost[chosen][2]
    return (best, want_frame) if tries.frame(chosen, 0) == want_frame else (x, frame)
