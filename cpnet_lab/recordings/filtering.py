"""Trajectory noise filters of §2.3: the eq. (6) mean filter and a median filter.

The paper calls its filter "a nonlinear signal processing technology based on
the order statistical theory" — a description of the *median* filter — but
then writes eq. (6), an arithmetic *mean* over a neighbourhood::

    g(x, y) = sum f(i, j) / num(f),   f(i, j) in Omega.

Both are offered; the formula (mean) is the default (see :data:`ERRATA`).
For a wrist trajectory the "point" is one frame, and its neighbourhood Omega of
fixed radius ``r`` is the ``2 r + 1`` frames centred on it, shrunk at the two
ends of the sequence so that ``num(f)`` counts the frames actually present.

All functions take positions of shape ``(n,)`` or ``(n, 3)`` (metres, one row
per frame), return a new array of the same shape and never modify their input.
"""

from __future__ import annotations

import inspect

import numpy as np
from scipy import ndimage

from cpnet_lab.errata import Erratum
from cpnet_lab._checks import as_count, as_float_array
from cpnet_lab.errors import InputError

__all__ = ["FILTERS", "mean_filter", "median_filter", "apply_filter", "ERRATA"]

#: Names accepted by :func:`apply_filter`.
FILTERS = ("mean", "median", "none")


def _as_positions(positions, name: str = "positions") -> np.ndarray:
    array = as_float_array(positions, name, shape=[(None,), (None, None)])
    if array.shape[0] == 0:
        raise InputError(f"{name} must have shape (n,) or (n, d) with n >= 1, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        bad = np.argwhere(~np.isfinite(array))[0]
        raise InputError(f"{name} contains NaN or inf (first at index {tuple(int(i) for i in bad)}); "
                         "drop untracked frames before filtering")
    return array


def _check_radius(radius) -> int:
    return as_count(radius, "filter radius (frames)")


def _window_counts(n: int, radius: int) -> np.ndarray:
    """num(f) of eq. (6): frames present in each frame's window of 2 radius + 1, shape (n,)."""
    index = np.arange(n)
    return (np.minimum(index, radius) + np.minimum(n - 1 - index, radius) + 1).astype(float)


def mean_filter(positions, radius: int = 3, include_center: bool = True) -> np.ndarray:
    """Eq. (6): replace each frame by the mean of its neighbourhood of fixed radius.

    Parameters
    ----------
    positions : array_like, shape (n,) or (n, d)
        Samples in time order (e.g. wrist positions in metres, d = 3).
    radius : int, optional
        Neighbourhood radius in frames; the window holds ``2 radius + 1``
        frames, fewer at the two ends. ``radius = 0`` returns a copy.
    include_center : bool, optional
        Count the frame itself in its neighbourhood (default). ``False`` is the
        literal reading "other points in this neighbourhood"; for a frame with
        no other point (n = 1) the frame is kept.

    Returns
    -------
    numpy.ndarray
        Filtered samples, same shape as ``positions``, float.

    Raises
    ------
    InputError
        For a negative or non-integer radius, NaN/inf samples or an empty array.

    Examples
    --------
    The window shrinks at the ends, so the first frame averages two samples:

    >>> mean_filter([0.0, 3.0, 6.0, 30.0], radius=1)
    array([ 1.5,  3. , 13. , 18. ])
    """
    array = _as_positions(positions)
    radius = _check_radius(radius)
    if not isinstance(include_center, (bool, np.bool_)):
        raise InputError(f"include_center must be True or False, got {include_center!r}")
    flat = array.reshape(array.shape[0], -1)
    sums = ndimage.correlate1d(flat, np.ones(2 * radius + 1), axis=0, mode="constant", cval=0.0)
    counts = np.broadcast_to(_window_counts(flat.shape[0], radius)[:, None], flat.shape).copy()
    if not include_center:
        sums = sums - flat
        counts = counts - 1.0
        alone = counts == 0
        sums[alone] = flat[alone]
        counts[alone] = 1.0
    return (sums / counts).reshape(array.shape)


def median_filter(positions, radius: int = 3) -> np.ndarray:
    """Order-statistics filter: component-wise median over the same neighbourhood as eq. (6).

    :func:`scipy.ndimage.median_filter` does the interior; the ``radius`` frames at each end, where
    the eq. (6) window shrinks (no scipy boundary mode shrinks it), take the median of the frames present.

    Parameters
    ----------
    positions : array_like, shape (n,) or (n, d)
        Samples in time order (metres).
    radius : int, optional
        Neighbourhood radius in frames (window ``2 radius + 1``, shrunk at the ends).

    Returns
    -------
    numpy.ndarray
        Filtered samples, same shape as ``positions``.

    Examples
    --------
    A one-frame spike disappears; the end frames use their shrunk windows:

    >>> median_filter([0.0, 0.0, 9.0, 0.0, 1.0], radius=1)
    array([0. , 0. , 0. , 1. , 0.5])
    """
    array = _as_positions(positions)
    radius = _check_radius(radius)
    if radius == 0:
        return array.copy()
    flat = array.reshape(array.shape[0], -1)
    n = flat.shape[0]
    out = ndimage.median_filter(flat, size=(2 * radius + 1, 1), mode="nearest")
    for k in [*range(min(radius, n)), *range(max(n - radius, radius), n)]:
        out[k] = np.median(flat[max(k - radius, 0):k + radius + 1], axis=0)
    return out.reshape(array.shape)


def apply_filter(positions, method: str = "mean", radius: int = 3) -> np.ndarray:
    """Filter positions with the named method.

    Parameters
    ----------
    positions : array_like, shape (n,) or (n, d)
        Samples in time order (metres).
    method : {"mean", "median", "none"}
        ``"mean"`` is eq. (6) (the default), ``"median"`` the order-statistics
        filter of the paper's text, ``"none"`` returns a copy.
    radius : int, optional
        Neighbourhood radius in frames.

    Returns
    -------
    numpy.ndarray
        Filtered copy of ``positions``.
    """
    if method == "mean":
        return mean_filter(positions, radius)
    if method == "median":
        return median_filter(positions, radius)
    if method == "none":
        _check_radius(radius)
        return _as_positions(positions).copy()
    raise InputError(f"unknown filter {method!r}; choose one of {FILTERS}")


# --- errata --------------------------------------------------------------------------------------

_RADIUS = inspect.signature(apply_filter).parameters["radius"].default

ERRATA = (
    Erratum(
        key="filtering-eq6-mean-vs-median",
        where="§2.3, eq. (6) and the sentence before it",
        kind="erratum",
        paper="'The mean filtering is a nonlinear signal processing technology based on the order "
              "statistical theory' — then eq. (6) is an arithmetic mean over the neighbourhood.",
        ours="Default filter = eq. (6), the arithmetic mean (filter='mean'); the order-statistics "
             "filter the text describes is available as filter='median' (component-wise median).",
        why="A mean filter is linear and not an order-statistics filter; the text describes a median "
            "filter. The formula is the only unambiguous definition, so it is the default.",
    ),
    Erratum(
        key="filtering-eq6-neighbourhood",
        where="§2.3, eq. (6): 'Omega represents the neighbourhood of fixed radius'",
        kind="interpretation",
        paper="Omega is 'the point g(x, y)'s neighbourhood of fixed radius'; f(i, j) are 'the "
              "coordinates of other points in this neighbourhood' (image notation).",
        ours="For a time series the neighbourhood is the 2r+1 consecutive tracked frames centred on "
             f"the frame (radius r in frames, default {_RADIUS} ≈ {_RADIUS / 30:.1f} s each side at 30 Hz), "
             "the centre frame "
             "included, shrunk at the two ends so num(f) counts the frames present. Filtering is "
             "applied per coordinate.",
        why="The formula is written for images; the frame index is the sequence's analogue of the "
            "pixel grid. 'Other points' read literally would exclude the centre, which no standard "
            "mean filter does (include_center=False gives that reading).",
    ),
)
