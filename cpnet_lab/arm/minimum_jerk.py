"""Minimum jerk (Flash & Hogan 1985), written once: the point-to-point law and the via-point spline.

* :func:`minimum_jerk_progress` -- ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` and its
  derivatives, the fraction of a rest-to-rest reach done at normalised time ``tau``;
* :func:`minimum_jerk_spline` -- the minimum-jerk path through via-points at fixed
  times: the clamped quintic spline, C⁴ at the knots, with zero acceleration and a
  given (default zero) velocity at both ends.  With two knots at rest it is the
  point-to-point law.
* :func:`minimum_jerk_samples` -- the same spline sampled at given times for many knot
  sets at once (a batch), solved in quintic Hermite form: for callers that try thousands
  of candidate knot sets, where building one scipy spline each is the cost.

Examples
--------
>>> import numpy as np
>>> spline = minimum_jerk_spline([0.0, 2.0], [[0.0], [1.0]])
>>> bool(np.allclose(spline([0.5, 1.0])[:, 0], minimum_jerk_progress([0.25, 0.5])))
True
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.interpolate import make_interp_spline

from cpnet_lab.errors import InputError

__all__ = ["minimum_jerk_progress", "minimum_jerk_spline", "minimum_jerk_samples"]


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



def _hermite_matrices():
    """Constant matrices of the quintic Hermite form on s in [0, 1].

    ``COEFFICIENTS @ [p0, V0, A0, p1, V1, A1]`` are the monomial coefficients (s^0 ... s^5) of the
    quintic with those values, first and second derivatives (with respect to s) at s = 0 and 1;
    ``HIGHER @ [...]`` are its 3rd and 4th derivatives at s = 0 and s = 1.
    """
    powers = np.arange(6)

    def derivative_row(s, order):        # d^order/ds^order of s^k, k = 0..5, at s
        factor = np.array([np.prod(np.arange(k - order + 1, k + 1)) if k >= order else 0.0 for k in powers])
        return factor * np.where(powers >= order, float(s) ** np.maximum(powers - order, 0), 0.0)

    constraints = np.array([derivative_row(s, order) for s in (0.0, 1.0) for order in (0, 1, 2)])
    coefficients = np.linalg.inv(constraints)
    higher = np.array([derivative_row(s, order) for order in (3, 4) for s in (0.0, 1.0)]) @ coefficients
    return coefficients, higher


_COEFFICIENTS, _HIGHER = _hermite_matrices()


def minimum_jerk_samples(knot_times, knot_points, times, start_velocity=None, end_velocity=None) -> np.ndarray:
    """The minimum-jerk spline of :func:`minimum_jerk_spline` sampled at ``times``, for a batch of knot sets.

    The same piecewise quintic (C⁴ at the interior knots, the given velocity and zero
    acceleration at both ends), written per knot interval in quintic Hermite form: the
    velocities and accelerations at the interior knots solve the continuity of the 3rd and
    4th derivatives (one small dense system per knot set). Agrees with
    :func:`minimum_jerk_spline` to rounding (a few 1e-15 of the path's size); times before the
    first knot give the first point, after the last knot the last point.

    Parameters
    ----------
    knot_times : array_like, shape (m + 1,) or (b, m + 1)
        Strictly increasing times of each knot set, s.
    knot_points : array_like, shape (m + 1, d) or (b, m + 1, d)
        Positions at those times.
    times : array_like, shape (n,)
        Sample times, s (shared by the batch).
    start_velocity, end_velocity : array_like, shape (d,) or (b, d), optional
        Velocity at the first and last knot; default zero (at rest).

    Returns
    -------
    numpy.ndarray, shape (n, d) or (b, n, d)
        Positions at ``times``; batched if ``knot_times`` is.

    Raises
    ------
    InputError
        As :func:`minimum_jerk_spline`.

    Examples
    --------
    >>> samples = minimum_jerk_samples([0.0, 2.0], [[0.0], [1.0]], [0.5, 1.0, 3.0])
    >>> bool(np.allclose(samples[:, 0], [*minimum_jerk_progress([0.25, 0.5]), 1.0]))
    True
    >>> minimum_jerk_samples([[0.0, 1.0], [0.0, 2.0]], [[[0.0], [1.0]], [[0.0], [1.0]]], [1.0]).ravel().tolist()
    [1.0, 0.5]
    """
    t = np.asarray(knot_times, dtype=float)
    p = np.asarray(knot_points, dtype=float)
    batched = t.ndim == 2
    t, p = (t, p) if batched else (t[None], p[None])
    if t.ndim != 2 or p.ndim != 3 or p.shape[:2] != t.shape or t.shape[1] < 2:
        raise InputError(f"need knot_times (m+1,) or (b, m+1) and knot_points (m+1, d) or (b, m+1, d), got "
                         f"{np.shape(knot_times)}, {np.shape(knot_points)}")
    h = t[:, 1:] - t[:, :-1]                                           # (b, m)
    if not (np.isfinite(t).all() and (h > 0).all()):
        raise InputError(f"knot times must increase strictly, got {t.tolist()}")
    state = _knot_state(t, p, start_velocity, end_velocity)
    value = _sample(t, state, times)
    return value if batched else value[0]


def _scale(h):
    """Per interval, the factors taking [p0, v0, a0, p1, v1, a1] to s-units (s = (t - t_k) / h), (b, m, 6)."""
    h2 = h * h
    ones = np.ones_like(h)
    return np.stack([ones, h, h2, ones, h, h2], axis=-1)


def _continuity_system(t):
    """Continuity of the 3rd and 4th time derivatives at the interior knots, shape (b, 2 (m - 1), 3 (m + 1)).

    Row ``2 (j - 1)`` (jerk) and ``2 (j - 1) + 1`` (snap) of interior knot ``j`` act on the knot state
    (position, velocity, acceleration of every knot, in that order).
    """
    h = t[:, 1:] - t[:, :-1]
    b, m = h.shape
    scale = _scale(h)
    jerk = _HIGHER[None, None, :2] * (scale / (h * h * h)[..., None])[:, :, None]     # (b, m, 2, 6): s = 0, 1
    snap = _HIGHER[None, None, 2:] * (scale / (h * h * h * h)[..., None])[:, :, None]
    system = np.zeros((b, m - 1, 2, 3 * (m + 1)))
    rows, columns = _continuity(m)              # interior knot j: intervals j - 1 (left) and j (right)
    system[:, rows, 0, columns] += jerk[:, :-1, 1]
    system[:, rows, 0, columns + 3] -= jerk[:, 1:, 0]
    system[:, rows, 1, columns] += snap[:, :-1, 1]
    system[:, rows, 1, columns + 3] -= snap[:, 1:, 0]
    return system.reshape(b, 2 * m - 2, 3 * (m + 1))


def _knot_state(t, p, start_velocity=None, end_velocity=None):
    """Position, velocity and acceleration at every knot (rows 3k, 3k + 1, 3k + 2), shape (b, 3 (m + 1), d)."""
    b, knots, d = p.shape
    m = knots - 1
    state = np.zeros((b, 3 * knots, d))
    state[:, 0::3] = p
    for row, velocity in ((1, start_velocity), (3 * m + 1, end_velocity)):
        if velocity is not None:
            state[:, row] = velocity
    if m > 1:
        _, unknown, known = _layout(m)
        system = _continuity_system(t)
        state[:, unknown] = np.linalg.solve(system[:, :, unknown], -(system[:, :, known] @ state[:, known]))
    return state


def _sample(t, state, times):
    """The piecewise quintic of knot ``state`` at ``times`` (clamped to the knot span), shape (b, n, d)."""
    h = t[:, 1:] - t[:, :-1]
    b, m = h.shape
    windows, _, _ = _layout(m)
    monomials = _COEFFICIENTS @ (state[:, windows] * _scale(h)[..., None])           # (b, m, 6, d)
    sample = np.clip(np.asarray(times, dtype=float)[None, :], t[:, :1], t[:, -1:])     # (b, n)
    interval = np.minimum((sample[:, :, None] >= t[:, None, 1:]).sum(-1), m - 1)       # (b, n)
    rows = np.arange(b)[:, None]
    s = (sample - t[rows, interval]) / h[rows, interval]
    coefficient = monomials[rows, interval]                                           # (b, n, 6, d)
    value = coefficient[:, :, 5]
    for k in range(4, -1, -1):
        value = value * s[..., None] + coefficient[:, :, k]
    return value


@functools.lru_cache(maxsize=None)
def _layout(m: int):
    """Row indices of each interval's six data in the knot state, and the unknown / known rows."""
    windows = 3 * np.arange(m)[:, None] + np.arange(6)
    interior = 3 * np.arange(1, m)
    unknown = np.sort(np.concatenate([interior + 1, interior + 2]))
    known = np.setdiff1d(np.arange(3 * (m + 1)), unknown)
    return windows, unknown, known


@functools.lru_cache(maxsize=None)
def _continuity(m: int):
    """Index arrays (shape (m - 1, 6)) placing each interior knot's equations on its left interval's data."""
    rows = np.arange(m - 1)[:, None]
    return np.broadcast_to(rows, (m - 1, 6)), 3 * rows + np.arange(6)
