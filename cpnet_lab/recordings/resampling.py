"""Resampling a reach to the paper's 11 points (§2.3).

"We put the new data set D of each trajectory uniform 11 points. It contains a
starting point, a target point and nine passing points."  The paper does not
say uniform in *what*; uniform in time is the default and uniform in arc length
an option (see :data:`ERRATA`).  Either way row 0 is the first sample of the
reach and the last row its last sample; rows in between are linear
interpolations of the samples.
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab._checks import as_count, as_float_array
from cpnet_lab.errors import InputError

__all__ = ["N_POINTS", "RESAMPLING", "resample", "resample_times", "ERRATA"]

#: Points per trajectory: start, nine passing points, target.
N_POINTS = 11
#: Names accepted by :func:`resample`.
RESAMPLING = ("time", "arc_length")


def _check(times, positions, n_points):
    t = as_float_array(times, "times", shape=(None,))
    p = as_float_array(positions, "positions", shape=(None, None))
    if p.shape[0] != t.shape[0]:
        raise InputError(f"need times of shape (n,) and positions of shape (n, d), got {t.shape} and {p.shape}")
    n_points = as_count(n_points, "n_points", minimum=2)
    if t.shape[0] < n_points:
        raise InputError(f"{t.shape[0]} samples are too few to resample to {n_points} points; "
                         f"the reach needs at least {n_points} tracked frames")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(p))):
        raise InputError("times or positions contain NaN or inf; drop untracked frames first")
    if np.any(np.diff(t) <= 0):
        k = int(np.argmax(np.diff(t) <= 0))
        raise InputError(f"times must increase strictly; times[{k}] = {t[k]} and times[{k + 1}] = {t[k + 1]}")
    return t, p


def resample_times(times, n_points: int = N_POINTS) -> np.ndarray:
    """The ``n_points`` instants uniform in time between ``times[0]`` and ``times[-1]``.

    Parameters
    ----------
    times : array_like, shape (n,)
        Sample times of the reach, seconds, ``n >= 2``; only the first and
        last are used.
    n_points : int, optional
        Number of instants, ``>= 2`` (default 11: start, P1..P9, target).

    Returns
    -------
    numpy.ndarray, shape (n_points,)
        Evenly spaced times, seconds, from ``times[0]`` to ``times[-1]``.

    Raises
    ------
    InputError
        ``times`` not numeric, not 1-D, shorter than two or not finite at the
        ends; ``n_points`` not an integer >= 2.
    """
    t = as_float_array(times, "times", shape=(None,))
    if t.shape[0] < 2:
        raise InputError(f"times needs at least two samples, got shape {t.shape}")
    n_points = as_count(n_points, "n_points", minimum=2)
    if not (np.isfinite(t[0]) and np.isfinite(t[-1])):
        raise InputError(f"times must start and end with finite values, got {t[0]} and {t[-1]}")
    return np.linspace(t[0], t[-1], n_points)


def resample(times, positions, n_points: int = N_POINTS, method: str = "time") -> np.ndarray:
    """Resample a reach to ``n_points`` points (default 11: start, P1..P9, target).

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing sample times, seconds.
    positions : array_like, shape (n, d)
        Positions at those times, metres.
    n_points : int, optional
        Number of output points, default 11.
    method : {"time", "arc_length"}
        ``"time"``: instants uniform in time (default); ``"arc_length"``: points
        uniform in cumulative chord length along the samples.

    Returns
    -------
    numpy.ndarray, shape (n_points, d)
        Row 0 = first sample, last row = last sample.

    Raises
    ------
    InputError
        Fewer samples than ``n_points``, non-increasing times, NaN, a path of
        zero length with ``method="arc_length"`` or an unknown method.

    Examples
    --------
    A wrist that speeds up: time-uniform points crowd at the start, arc-length points are even.

    >>> t = np.linspace(0.0, 1.0, 21)
    >>> p = np.column_stack([t ** 2, np.zeros(21)])
    >>> resample(t, p, n_points=5)[:, 0].round(4).tolist()
    [0.0, 0.0625, 0.25, 0.5625, 1.0]
    >>> resample(t, p, n_points=5, method="arc_length")[:, 0].round(4).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    t, p = _check(times, positions, n_points)
    if method == "time":
        grid, axis = resample_times(t, n_points), t
    elif method == "arc_length":
        axis = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
        if axis[-1] <= 0:
            raise InputError("the reach has zero path length; arc-length resampling is undefined")
        grid = np.linspace(0.0, axis[-1], n_points)
        keep = np.concatenate([[True], np.diff(axis) > 0])
        axis, p = axis[keep], p[keep]
    else:
        raise InputError(f"unknown resampling method {method!r}; choose one of {RESAMPLING}")
    out = np.column_stack([np.interp(grid, axis, p[:, k]) for k in range(p.shape[1])])
    out[0], out[-1] = p[0], p[-1]
    return out


# --- errata --------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="resampling-uniform-11",
        where="§2.3, 'uniform 11 points'",
        kind="interpretation",
        paper="'We put the new data set D of each trajectory uniform 11 points' (start, nine passing "
              "points, target).",
        ours="Default: 11 instants uniform in time between the reach's start and end (method='time'), "
             "positions linearly interpolated between tracked frames. Option method='arc_length': 11 "
             "points uniform in cumulative path length.",
        why="With the protocol's fixed 3–4 s reach, time-uniform points make the Fig. 5 bits describe "
            "how far the wrist has got at each tenth of the movement, which is what distinguishes "
            "T1 (late) from T2 (early) in Fig. 4. Arc-length points on a straight path at any speed "
            "would all lie on the reference, so the paper's codes could not arise from speed alone.",
    ),
)
