"""Minimum jerk (Flash & Hogan 1985), written once: the point-to-point law and the via-point spline.

* :func:`minimum_jerk_progress` -- ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` and its
  derivatives, the fraction of a rest-to-rest reach done at normalised time ``tau``;
* :func:`minimum_jerk_spline` -- the minimum-jerk path through via-points at fixed
  times: the clamped quintic spline, C⁴ at the knots, with zero acceleration and a
  given (default zero) velocity at both ends.  With two knots at rest it is the
  point-to-point law.

Examples
--------
>>> import numpy as np
>>> spline = minimum_jerk_spline([0.0, 2.0], [[0.0], [1.0]])
>>> bool(np.allclose(spline([0.5, 1.0])[:, 0], minimum_jerk_progress([0.25, 0.5])))
True
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import make_interp_spline

from cpnet_lab.errors import InputError

__all__ = ["minimum_jerk_progress", "minimum_jerk_spline"]


def minimum_jerk_progress(tau, derivative: int = 0) -> np.ndarray:
    """The minimum-jerk law ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` or one of its derivatives.

    Parameters
    ----------
    tau : array_like
        Normalised time in [0, 1].
    derivative : {0, 1, 2, 3}, optional
        Order of the derivative with respect to ``tau`` (divide by ``T**derivative``
        for a reach of duration ``T``).

    Returns
    -------
    numpy.ndarray
        Same shape as ``tau``; for ``derivative=0`` the fraction of the way, in [0, 1].

    Examples
    --------
    >>> minimum_jerk_progress([0.0, 0.5, 1.0]).tolist()
    [0.0, 0.5, 1.0]
    >>> float(minimum_jerk_progress(0.5, derivative=1))       # peak speed 1.875 x the mean
    1.875
    """
    tau = np.asarray(tau, dtype=float)
    if derivative == 0:
        return tau ** 3 * (10 - 15 * tau + 6 * tau ** 2)
    if derivative == 1:
        return 30 * tau ** 2 * (1 - tau) ** 2
    if derivative == 2:
        return 60 * tau - 180 * tau ** 2 + 120 * tau ** 3
    if derivative == 3:
        return 60 - 360 * tau + 360 * tau ** 2
    raise InputError(f"derivative must be 0, 1, 2 or 3, got {derivative!r}")


def minimum_jerk_spline(knot_times, knot_points, start_velocity=None, end_velocity=None):
    """The minimum-jerk path through points at fixed times (a clamped quintic spline).

    Minimising the integrated squared jerk with the positions fixed at the knot
    times, the velocity given and the acceleration zero at the first and last
    knot, gives a piecewise quintic continuous up to the 4th derivative at the
    interior knots: the degree-5 interpolating spline with those end conditions.

    Parameters
    ----------
    knot_times : array_like, shape (m + 1,)
        Strictly increasing times, s (or any unit).
    knot_points : array_like, shape (m + 1, d)
        Positions at those times.
    start_velocity, end_velocity : array_like, shape (d,), optional
        Velocity at the first and last knot; default zero (at rest).

    Returns
    -------
    scipy.interpolate.BSpline
        ``spline(t, nu=k)`` is the ``k``-th derivative, shape ``(len(t), d)``.

    Raises
    ------
    InputError
        Mismatched shapes, fewer than two knots, or times that do not increase.

    Examples
    --------
    >>> spline = minimum_jerk_spline([0.0, 1.0, 2.0], [[0.0], [0.4], [1.0]])
    >>> [round(float(v), 6) for v in spline([0.0, 1.0, 2.0], nu=1)[:, 0]][::2]
    [0.0, 0.0]
    """
    t = np.asarray(knot_times, dtype=float)
    p = np.asarray(knot_points, dtype=float)
    if t.ndim != 1 or p.ndim != 2 or p.shape[0] != t.shape[0] or t.shape[0] < 2:
        raise InputError(f"need knot_times (m+1,) and knot_points (m+1, d), got {t.shape}, {p.shape}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError(f"knot times must increase strictly, got {t.tolist()}")
    zero = np.zeros(p.shape[1])
    ends = [zero if v is None else np.asarray(v, dtype=float).reshape(p.shape[1])
            for v in (start_velocity, end_velocity)]
    return make_interp_spline(t, p, k=5, bc_type=([(1, ends[0]), (2, zero)], [(1, ends[1]), (2, zero)]))
