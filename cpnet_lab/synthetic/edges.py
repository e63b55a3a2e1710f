"""The planner's edge bisection, fast: a candidate path as one of its edges moves, and the chain's detection on it.

:func:`cpnet_lab.synthetic.plan.plan_reach` times the onset and the offset of a reach by bisection:
thousands of tries, each a whole minimum-jerk path whose detected start or end frame decides the
next step.  Between the tries of one bisection only one edge moves (the onset's duration or
time, or the offset's), the via points and the other edge stay, so this module precomputes what
does not move:

* a submovement edge (a two-knot quintic whose duration is solved for) is the closed-form
  quintic of its duration, and the rest of the path is fixed;
* a brisk edge (a knot of the body spline shifted in time) changes the body spline only through
  the two equations at its neighbouring knot: the other equations are eliminated once, leaving a
  2 x 2 system per try, and the body's samples on the fixed knot intervals are a fixed array plus
  a rank-two correction.

The smoothed speed is the chain's :func:`~cpnet_lab.recordings.segmentation.wrist_speed` as one
matrix (its mean filter and differencing are linear), and the detection its threshold rule.  All
of it agrees with the frame-level computation to rounding (tested); the planner uses it only for
the integer frames that steer the bisection and builds every path it keeps exactly.

Examples
--------
>>> import numpy as np
>>> times = np.arange(10) / 30
>>> operator = speed_operator(times, 1)
>>> line = np.outer(times, [0.3, 0.0, 0.4])          # 0.5 m/s in a straight line
>>> np.linalg.norm(operator @ line, axis=1).round(6).tolist()      # the filter's window shrinks at the ends
[0.25, 0.375, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.375, 0.25]
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.arm.minimum_jerk import (_COEFFICIENTS, _HIGHER, _continuity_system, _knot_state, _layout,
                                        _sample, minimum_jerk_samples)
from cpnet_lab.recordings.filtering import mean_filter

__all__ = ["speed_operator", "detect_edges", "detect_edges_many", "inside_speed", "EdgeFamily", "EdgeSpeeds"]

_POWERS = np.arange(6)


def speed_operator(times, smoothing_radius: int) -> np.ndarray:
    """The chain's smoothed velocity as a matrix: ``operator @ positions`` is ``gradient(mean_filter(positions))``.

    Parameters
    ----------
    times : array_like, shape (n,)
        Frame times, s.
    smoothing_radius : int
        Radius of the chain's mean filter before differencing (frames).

    Returns
    -------
    numpy.ndarray, shape (n, n)
        Velocity (m/s) of each frame from positions (m); its row norms over ``@ positions`` are
        the chain's wrist speed (rotations and offsets of the frame do not change them).

    Examples
    --------
    >>> speed_operator(np.arange(4) / 2, 0) @ np.arange(4.0)
    array([2., 2., 2., 2.])
    """
    t = np.asarray(times, dtype=float)
    return np.gradient(mean_filter(np.eye(t.shape[0]), smoothing_radius), t - t[0], axis=0)


def detect_edges(speed, threshold: float, fraction: float, min_frames: int):
    """The chain's threshold rule on a speed trace: first and last frame of the moving runs, or None.

    Frames faster than ``max(threshold, fraction * peak)`` move; runs of at least ``min_frames``
    moving frames count; the reach spans the first such run's start to the last one's end
    (:func:`~cpnet_lab.recordings.segmentation.segment_reach` with ``reach="span"``).

    Parameters
    ----------
    speed : numpy.ndarray, shape (n,)
        Smoothed speed, m/s.
    threshold : float
        Speed threshold, m/s.
    fraction : float
        Fraction of the peak speed that also counts as a threshold.
    min_frames : int
        Shortest run that counts as motion.

    Returns
    -------
    tuple of int or None
        ``(start, end)`` frame indices, or None if no run is long enough.

    Examples
    --------
    >>> detect_edges(np.array([0, 0.1, 0.2, 0.2, 0.1, 0]), 0.05, 0.05, 3)
    (1, 4)
    >>> detect_edges(np.array([0, 0.1, 0.0, 0.2, 0.1, 0]), 0.05, 0.05, 3) is None
    True
    """
    moving = speed > max(threshold, fraction * float(speed.max()))
    counts = np.concatenate([[0], np.cumsum(moving)])
    full = np.flatnonzero(counts[min_frames:] - counts[:-min_frames] == min_frames)
    if full.size == 0:
        return None
    return int(full[0]), int(full[-1]) + min_frames - 1


def detect_edges_many(speeds, threshold: float, fraction: float, min_frames: int) -> list:
    """:func:`detect_edges` of every row of ``speeds`` (shape (k, n)): a list of ``(start, end)`` or None.

    Examples
    --------
    >>> detect_edges_many(np.array([[0, 0.1, 0.2, 0.2, 0.1, 0], [0, 0.1, 0.0, 0.2, 0.1, 0]]), 0.05, 0.05, 3)
    [(1, 4), None]
    """
    speeds = np.asarray(speeds, dtype=float)
    moving = speeds > np.maximum(threshold, fraction * np.maximum.reduce(speeds, axis=1))[:, None]
    full = moving[:, min_frames - 1:].copy()              # full[:, i]: frames i .. i + min_frames - 1 all move
    for shift in range(min_frames - 1):
        full &= moving[:, shift:moving.shape[1] - min_frames + 1 + shift]
    found = np.logical_or.reduce(full, axis=1).tolist()
    first = full.argmax(axis=1).tolist()
    last = (full.shape[1] + min_frames - 2 - full[:, ::-1].argmax(axis=1)).tolist()
    return [(a, b) if ok else None for ok, a, b in zip(found, first, last)]


def _two_knot(ta, tb, pa, va, pb, vb):
    """Monomial coefficients (6, d) in s = (t - ta) / (tb - ta) of the rest-accelerated two-knot quintic."""
    h = tb - ta
    zero = np.zeros_like(pa)
    return _COEFFICIENTS @ np.stack([pa, h * va, zero, pb, h * vb, zero])


def _evaluate(coefficients, s):
    """Quintic of monomial ``coefficients`` (6, d) at ``s`` (k,), shape (k, d)."""
    return (s[:, None] ** _POWERS) @ coefficients


def _times(matrix, stack):
    """``matrix @ stack[i]`` for every i: ``matrix`` (a, b), ``stack`` (k, b, d), shape (k, a, d); one product."""
    k, b, d = stack.shape
    return (matrix @ stack.transpose(1, 0, 2).reshape(b, k * d)).reshape(-1, k, d).transpose(1, 0, 2)


def _unit(s):
    """``s`` clipped to [0, 1], in place."""
    return np.minimum(np.maximum(s, 0.0, out=s), 1.0, out=s)


def _horner(coefficients, s):
    """Quintics of monomial ``coefficients`` (k, 6, d), or (6, d) for all, at ``s`` (k, m), shape (k, m, d)."""
    powers = np.empty(s.shape + (6,))
    powers[..., 0] = 1.0
    powers[..., 1:] = s[..., None]
    return np.cumprod(powers, axis=-1) @ coefficients


def inside_speed(operator, d0, path, reach: float) -> np.ndarray:
    """Smoothed speed (m/s, shape (n,)) of the wrist ``d0 + path`` pulled back inside ``reach`` (m).

    What :func:`cpnet_lab.synthetic.plan._inside_reach` and the chain's wrist speed make of it
    (to rounding), as ``operator`` (:func:`speed_operator`) times the wrist.

    Examples
    --------
    >>> times = np.arange(6) / 30
    >>> path = np.outer(times, [0.0, 0.0, 0.6])
    >>> inside_speed(speed_operator(times, 0), np.zeros(3), path, 1.0).round(6).tolist()
    [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]
    >>> inside_speed(speed_operator(times, 0), np.zeros(3), path, 0.05).round(6).tolist()   # held at 5 cm
    [0.6, 0.6, 0.45, 0.15, 0.0, 0.0]
    """
    velocity = operator @ _inside(d0 + path, reach)
    return np.sqrt(np.einsum("ij,ij->i", velocity, velocity))


def _inside(wrist, reach: float):
    """``wrist`` (n, 3) with its rows beyond ``reach`` (m) scaled back onto the sphere, in place."""
    squared = np.einsum("ij,ij->i", wrist, wrist)
    outside = squared > reach * reach
    if outside.any():
        wrist[outside] *= reach / np.sqrt(squared[outside])[:, None]
    return wrist


class _MovingFirst:
    """The minimum-jerk spline through fixed knots 1..m whose first knot time moves (data fixed).

    ``samples(t0)`` equals ``minimum_jerk_samples`` with ``knot_times[0] = t0`` at the frames from
    ``t0`` on (earlier frames are left unspecified).
    """

    def __init__(self, knot_times, knot_points, start_velocity, end_velocity, times, setups=None):
        t = np.asarray(knot_times, dtype=float)[None]
        p = np.asarray(knot_points, dtype=float)[None]
        m = p.shape[1] - 1
        self.times, self.t1 = times, float(t[0, 1])
        self.p0, self.v0, self.p1 = p[0, 0], np.asarray(start_velocity, dtype=float), p[0, 1]
        state = np.zeros((3 * (m + 1), p.shape[2]))          # the known rows: positions, end velocities
        state[0::3] = p[0]
        state[1], state[3 * m + 1] = start_velocity, end_velocity
        key = (t.tobytes(), times.tobytes())
        setups = {} if setups is None else setups
        if key not in setups:
            setups[key] = self._setup(t, m, times)
        unknown, known_system, lhs, coupling, self.reduced, self.response = setups[key]
        rhs = -(known_system @ state[~unknown])
        if m > 2:
            offset = np.linalg.solve(lhs[2:, 2:], rhs[2:])
            self.free = rhs[:2] - lhs[:2, 2:] @ offset
        else:
            offset, self.free = np.zeros((0, p.shape[2])), rhs[:2]
        # the body on the fixed intervals: the knot-1 velocity and acceleration u1 = 0 plus unit responses
        base = state.copy()
        base[unknown] = np.concatenate([np.zeros((2, p.shape[2])), offset])
        self.base = _sample(t, base[None], times)[0]
        # per try: jerk and snap rows of interval 0's end (times 1/h0^3, 1/h0^4), and its quintic
        # C @ [p0, h0 v0, 0, p1, h0 v1, h0^2 a1] = fixed + h0 * moving + C[:, 4:] @ (h0, h0^2) * u1
        self.end_rows = _HIGHER[[1, 3]]
        self.known_points = np.stack([self.p0, self.v0, self.p1])
        self.fixed = np.outer(_COEFFICIENTS[:, 0], self.p0) + np.outer(_COEFFICIENTS[:, 3], self.p1)
        self.moving = np.outer(_COEFFICIENTS[:, 1], self.v0)
        self.bounds = np.array([0.0, self.t1])
        self.known_part = np.outer(self.end_rows[:, 0], self.p0) + np.outer(self.end_rows[:, 3], self.p1)
        self.velocity_part = np.outer(self.end_rows[:, 1], self.v0)
        self.last = int(np.searchsorted(self.times, self.t1))          # frames before knot 1
        # with g = 1 / h0: (a, b, c, d) = reduced + (e04 g^2, e05 g, e14 g^3, e15 g^2) and the right-hand
        # sides free - (g^3, g^4) * known_part - (g^2, g^3) * velocity_part: rows of g, g^2, g^3, g^4
        e = self.end_rows
        self.system_offset = np.concatenate([self.reduced.ravel(), self.free[0], self.free[1]])
        self.system_powers = np.zeros((4, 10))
        self.system_powers[1, 0], self.system_powers[0, 1] = e[0, 4], e[0, 5]
        self.system_powers[2, 2], self.system_powers[1, 3] = e[1, 4], e[1, 5]
        self.system_powers[2, 4:7], self.system_powers[1, 4:7] = -self.known_part[0], -self.velocity_part[0]
        self.system_powers[3, 7:], self.system_powers[2, 7:] = -self.known_part[1], -self.velocity_part[1]
        self.adjugate_order, self.adjugate_signs = [3, 1, 2, 0], np.array([[1.0, -1.0], [-1.0, 1.0]])

    @staticmethod
    def _setup(t, m, times):
        """What depends on the knot times only: (unknown rows as a mask, the known rows' part of the system,
        the unknowns' part, the coupling of the other unknowns to u1, the reduced 2 x 2 part, u1's response)."""
        _, unknown, known = _layout(m)
        system = _continuity_system(t)[0]
        h1 = float(t[0, 2] - t[0, 1])
        scale = np.array([1.0, h1, h1 * h1, 1.0, h1, h1 * h1])
        system[:2] = 0.0                                   # the knot-1 rows without their interval-0 part
        system[0, 3:9] = -_HIGHER[0] * scale / h1 ** 3
        system[1, 3:9] = -_HIGHER[2] * scale / h1 ** 4
        lhs = system[:, unknown]
        if m > 2:
            coupling = np.linalg.solve(lhs[2:, 2:], lhs[2:, :2])
            reduced = lhs[:2, :2] - lhs[:2, 2:] @ coupling
        else:
            coupling, reduced = np.zeros((0, 2)), lhs[:2, :2]
        units = np.zeros((3 * (m + 1), 2))
        units[unknown] = np.concatenate([np.eye(2), -coupling])
        mask = np.zeros(3 * (m + 1), dtype=bool)
        mask[unknown] = True
        return mask, system[:, known], lhs, coupling, reduced, _sample(t, units[None], times)[0]

    def head_many(self, t0):
        """For first knot times ``t0`` (k,): ``(u1, head)``, the knot-1 velocity and acceleration (k, 2, d)
        and the spline at the :attr:`last` frames before knot 1 (k, last, d; specified from ``t0`` on).

        :meth:`samples`' 2 x 2 system, written out: its entries and right-hand sides are polynomials in
        ``1 / h0`` (:attr:`system_powers`), all evaluated as one product."""
        h = self.t1 - t0
        powers = np.empty((len(h), 4))
        powers[:] = (1.0 / h)[:, None]
        entries = self.system_offset + np.cumprod(powers, axis=1) @ self.system_powers
        # the inverse of [[a, b], [c, d]] times det, and the right-hand sides, as arrays (k, 2, 2), (k, 2, 3)
        adjugate = entries[:, self.adjugate_order].reshape(-1, 2, 2) * self.adjugate_signs
        det = (entries[:, 0] * entries[:, 3] - entries[:, 1] * entries[:, 2])[:, None, None]
        u1 = adjugate @ entries[:, 4:].reshape(-1, 2, 3) / det           # velocity, acceleration at knot 1
        scales = np.empty((len(h), 2, 1))
        scales[:, 0, 0] = h
        scales[:, 1, 0] = h * h
        coefficients = self.fixed + h[:, None, None] * self.moving + _COEFFICIENTS[:, 4:] @ (scales * u1)
        return u1, _horner(coefficients, (self.times[:self.last] - t0[:, None]) / h[:, None])

    def samples(self, t0: float) -> np.ndarray:
        h0 = self.t1 - t0
        h2 = h0 * h0
        scale = np.array([[1.0 / (h2 * h0)], [1.0 / (h2 * h2)]]) * np.array([1.0, h0, h2, 1.0, h0, h2])
        rows = self.end_rows * scale                                  # (2, 6) over (p0, v0, a0, p1, v1, a1)
        (a, b), (c, d) = (self.reduced + rows[:, 4:]).tolist()
        rhs = self.free - rows[:, [0, 1, 3]] @ self.known_points
        u1 = np.array([[d, -b], [-c, a]]) @ rhs / (a * d - b * c)    # velocity, acceleration at knot 1
        path = self.base + self.response @ u1
        self.bounds[0] = t0
        first, last = np.searchsorted(self.times, self.bounds)
        coefficients = self.fixed + h0 * self.moving + (_COEFFICIENTS[:, 4:] * [h0, h2]) @ u1
        path[first:last] = _evaluate(coefficients, (self.times[first:last] - t0) / h0)
        return path


class _MovingLast:
    """:class:`_MovingFirst` in reversed time: the spline's last knot time moves."""

    def __init__(self, knot_times, knot_points, start_velocity, end_velocity, times, setups=None):
        self.reversed = _MovingFirst(-np.asarray(knot_times, dtype=float)[::-1], np.asarray(knot_points)[::-1],
                                     -np.asarray(end_velocity, dtype=float), -np.asarray(start_velocity, dtype=float),
                                     -times[::-1], setups)

        self.last = self.reversed.last                                # frames after the next-to-last knot
        self.base, self.response = self.reversed.base[::-1], self.reversed.response[::-1]

    def head_many(self, t_last):
        """:meth:`_MovingFirst.head_many` in forward time: the spline at the last :attr:`last` frames."""
        u1, head = self.reversed.head_many(-t_last)
        return u1, head[:, ::-1]

    def samples(self, t_last: float) -> np.ndarray:
        return self.reversed.samples(-t_last)[::-1]


class EdgeFamily:
    """The planned path (shoulder frame, relative to D0) as one edge moves, the rest fixed.

    Mirrors the path of :func:`cpnet_lab.synthetic.plan._plan_edges` (its ``build_path``):
    the onset piece up to the onset knot, the offset piece from the offset knot, the body spline
    between.  ``side`` names the edge that moves ("onset" or "offset"), ``other`` is the fixed
    edge's solved-for value.

    Parameters
    ----------
    side : {"onset", "offset"}
        The moving edge.
    profile : tuple
        ``(onset, offset)`` edge profile of the planner.
    other : float
        The fixed edge's value (onset or offset shift or duration, s).
    via : numpy.ndarray, shape (9, 3)
        Passing points relative to D0, m.
    instants : numpy.ndarray, shape (9,)
        Their times, s.
    start_t, end_t : float
        Planned detected start and end, s.
    directions : numpy.ndarray, shape (9, 3)
        Unit directions of the passing points.
    goal : numpy.ndarray, shape (3,)
        Target relative to D0, m.
    times : numpy.ndarray, shape (n,)
        Frame times, s.
    setups : dict, optional
        Cache of the moving body spline's set-up, which depends on its knot times only (the same
        ones recur whenever the fixed edge takes a value again), and of a fixed body's samples
        (the same for both edges of one set of via points); shared by the families of a plan.
    """

    def __init__(self, side, profile, other, via, instants, start_t, end_t, directions, goal, times, setups=None):
        onset, offset = profile
        self.side, self.times = side, times
        self.sub_on, self.sub_off = onset[0] == "submovement", offset[0] == "submovement"
        if self.sub_on:
            v_start = onset[1] * (via[1] - via[0]) / (instants[1] - instants[0])
            self.on_piece = (np.zeros(3), np.zeros(3), via[0], v_start)
            body_t, body_p = list(instants), list(via)
        else:
            edge_speed, self.lead = onset[1], onset[2]
            v_start = edge_speed * directions[0]
            p_start = 0.5 * self.lead * v_start
            self.on_coefficients = _two_knot(0.0, self.lead, np.zeros(3), np.zeros(3), p_start, v_start)
            body_t, body_p = [None, *instants], [p_start, *via]
        if self.sub_off:
            v_end = offset[1] * (via[-1] - via[-2]) / (instants[-1] - instants[-2])
            self.off_piece = (via[-1], v_end, goal, np.zeros(3))
        else:
            edge_speed, self.lag = offset[1], offset[2]
            approach = (goal - via[-1]) / max(float(np.linalg.norm(goal - via[-1])), 1e-9)
            v_end = edge_speed * approach
            p_end = goal - 0.5 * self.lag * v_end
            self.off_coefficients = _two_knot(0.0, self.lag, p_end, v_end, goal, np.zeros(3))
            body_t, body_p = [*body_t, None], [*body_p, p_end]
        self.goal, self.start_t, self.end_t, self.instants = goal, start_t, end_t, instants
        # the fixed edge's knot time and piece
        if side == "onset":
            if not self.sub_off:
                body_t[-1] = end_t + other
            self.fixed_piece = self._offset_samples(other)
        else:
            if not self.sub_on:
                body_t[0] = start_t + other
            self.fixed_piece = self._onset_samples(other)
        moving_body = (side == "onset" and not self.sub_on) or (side == "offset" and not self.sub_off)
        if moving_body:
            placeholder = list(body_t)
            if side == "onset":
                placeholder[0] = instants[0] - 0.1
                self.body = _MovingFirst(placeholder, np.vstack(body_p), v_start, v_end, times, setups)
            else:
                placeholder[-1] = instants[-1] + 0.1
                self.body = _MovingLast(placeholder, np.vstack(body_p), v_start, v_end, times, setups)
        else:
            self.body = None
            body_t, body_p = np.array(body_t, dtype=float), np.vstack(body_p)
            key = tuple(np.asarray(v, dtype=float).tobytes() for v in (body_t, body_p, v_start, v_end, times))
            setups = {} if setups is None else setups
            if key not in setups:              # the onset's and the offset's families of one set of via points
                setups[key] = minimum_jerk_samples(body_t, body_p, times, v_start, v_end)
                setups[key].flags.writeable = False
            self.body_samples = setups[key]

    def _onset_samples(self, x):
        """(onset knot time, onset piece at the frames up to it)."""
        if self.sub_on:
            t_start = self.instants[0]
            pa, va, pb, vb = self.on_piece
            coefficients, begin, duration = _two_knot(t_start - x, t_start, pa, va, pb, vb), t_start - x, x
        else:
            t_start = self.start_t + x
            coefficients, begin, duration = self.on_coefficients, t_start - self.lead, self.lead
        count = int(np.searchsorted(self.times, t_start, side="right"))      # frames with times <= t_start
        s = np.clip((self.times[:count] - begin) / duration, 0.0, 1.0)
        return t_start, _evaluate(coefficients, s)

    def _offset_samples(self, x):
        """(offset knot time, offset piece at the frames from it on)."""
        if self.sub_off:
            t_end = self.instants[-1]
            pa, va, pb, vb = self.off_piece
            coefficients, duration = _two_knot(t_end, t_end + x, pa, va, pb, vb), x
        else:
            t_end = self.end_t + x
            coefficients, duration = self.off_coefficients, self.lag
        first = int(np.searchsorted(self.times, t_end, side="left"))          # frames with times >= t_end
        s = np.clip((self.times[first:] - t_end) / duration, 0.0, 1.0)
        return t_end, _evaluate(coefficients, s)

    def path(self, x: float) -> np.ndarray:
        """The path relative to D0 (m, shape (n, 3)) with the moving edge at ``x``; a new array."""
        if self.side == "onset":
            (t_start, onset), (t_end, offset) = self._onset_samples(x), self.fixed_piece
            body = self.body.samples(t_start) if self.body is not None else self.body_samples
        else:
            (t_start, onset), (t_end, offset) = self.fixed_piece, self._offset_samples(x)
            body = self.body.samples(t_end) if self.body is not None else self.body_samples
        path = body.copy() if self.body is None else body
        n = len(self.times)
        path[n - len(offset):] = offset
        path[:len(onset)] = onset
        return path


class EdgeSpeeds:
    """The smoothed speeds of an :class:`EdgeFamily`'s paths for many edge values at once.

    ``speeds(xs)[i]`` is :func:`inside_speed` of ``family.path(xs[i])`` (to rounding, tested).
    Only the frames of the moving edge piece (the *window*; for a brisk edge also the body's
    first or last interval) are evaluated per try, and pulled back inside the reach sphere; the
    other edge's piece is fixed; the body between is fixed (a submovement edge) or its fixed
    samples plus a rank-two correction in the knot's velocity and acceleration (a brisk edge).
    The chain's velocity is linear in the wrist, so it is a precomputed part plus the window's
    few rows (plus the correction, and the pull-back of body frames beyond the reach sphere).

    Parameters
    ----------
    family : EdgeFamily
        The moving-edge paths.
    operator : numpy.ndarray, shape (n, n)
        :func:`speed_operator` of the frame times.
    d0 : numpy.ndarray, shape (3,)
        Rest wrist (the paths are relative to it), m.
    reach : float
        Radius of the reach sphere, m.
    rows : dict, optional
        Cache of the operator rows a window touches, shared by the families of one operator.
    """

    def __init__(self, family, operator, d0, reach: float, rows=None):
        self.family, self.operator, self.d0, self.reach = family, operator, d0, reach
        times, n, onset, body = family.times, len(family.times), family.side == "onset", family.body
        rows = {} if rows is None else rows
        if body is not None:
            count = body.last
        elif onset:
            count = int(np.searchsorted(times, family.instants[0], side="right"))
        else:
            count = n - int(np.searchsorted(times, family.instants[-1], side="left"))
        self.window = slice(0, count) if onset else slice(n - count, n)
        self.window_times = times[self.window]
        if body is None:                      # all but the window is fixed
            wrist = _inside(d0 + family.path(0.3 if family.sub_on or family.sub_off else 0.0), reach)
        else:                                 # the other edge's piece is fixed, the body moves with u1
            _, piece = family.fixed_piece
            constant = slice(n - len(piece), n) if onset else slice(0, len(piece))
            inner = np.ones(n, dtype=bool)
            inner[constant] = inner[self.window] = False
            self.inner = np.flatnonzero(inner)
            wrist = d0 + body.base
            wrist[constant] = _inside(d0 + piece, reach)
            response = body.response * inner[:, None]
            self.body_path = wrist[self.inner]
            # u1's part of the velocity (all frames) and of the body frames, as one product
            self.responses = np.concatenate([operator @ response, response[self.inner]])
        wrist[self.window] = 0.0
        self.velocity = operator @ wrist
        key = (self.window.start, self.window.stop)
        if key not in rows:
            touched = np.flatnonzero(np.any(operator[:, self.window] != 0.0, axis=1))
            rows[key] = slice(int(touched[0]), int(touched[-1]) + 1)
        self.rows = rows[key]
        self.window_operator = operator[self.rows, self.window]
        # submovement edge pieces: C @ [pa, h va, 0, pb, h vb, 0] = fixed + h * moving
        if family.sub_on if onset else family.sub_off:
            pa, va, pb, vb = family.on_piece if onset else family.off_piece
            self.piece_fixed = np.outer(_COEFFICIENTS[:, 0], pa) + np.outer(_COEFFICIENTS[:, 3], pb)
            self.piece_moving = np.outer(_COEFFICIENTS[:, 1], va) + np.outer(_COEFFICIENTS[:, 4], vb)

    def _heads(self, x):
        """(u1 (k, 2, 3) or None, the paths at the window frames (k, w, 3)) for edge values ``x`` (k,)."""
        family, t = self.family, self.window_times
        if family.side == "onset":
            if family.sub_on:
                begin, duration, t_start = family.instants[0] - x, x, family.instants[0]
                h = t_start - begin
                piece = _horner(self.piece_fixed + h[:, None, None] * self.piece_moving,
                                _unit((t - begin[:, None]) / duration[:, None]))
                return None, piece                            # the window is the onset piece
            t_start = family.start_t + x
            piece = _horner(family.on_coefficients, _unit((t - (t_start - family.lead)[:, None]) / family.lead))
            u1, head = family.body.head_many(t_start)
            return u1, np.where((t <= t_start[:, None])[..., None], piece, head)
        if family.sub_off:
            t_end = family.instants[-1]
            h = (t_end + x) - t_end
            piece = _horner(self.piece_fixed + h[:, None, None] * self.piece_moving,
                            _unit((t - t_end) / x[:, None]))
            return None, piece
        t_end = family.end_t + x
        piece = _horner(family.off_coefficients, _unit((t - t_end[:, None]) / family.lag))
        u1, head = family.body.head_many(t_end)
        return u1, np.where((t >= t_end[:, None])[..., None], piece, head)

    def speeds(self, xs) -> np.ndarray:
        """Smoothed speeds (m/s, shape (k, n)) of the wrist with the moving edge at each of ``xs`` (k,)."""
        x = np.asarray(xs, dtype=float)
        u1, head = self._heads(x)
        wrist = self.d0 + head
        squared = np.einsum("kij,kij->ki", wrist, wrist)
        outside = squared > self.reach * self.reach
        if outside.any():
            wrist = np.where(outside[..., None], wrist * (self.reach / np.sqrt(squared))[..., None], wrist)
        if u1 is None:
            velocity = np.repeat(self.velocity[None], len(x), axis=0)
        else:
            corrections = _times(self.responses, u1)
            n = len(self.velocity)
            velocity = self.velocity + corrections[:, :n]
        velocity[:, self.rows] += _times(self.window_operator, wrist)
        if u1 is not None:                    # body frames beyond the reach sphere: their pull-back's velocity
            body = self.body_path + corrections[:, n:]
            squared = np.einsum("kij,kij->ki", body, body)
            outside = squared > self.reach * self.reach
            if outside.any():
                frames = np.flatnonzero(outside.any(axis=0))
                body, squared, outside = body[:, frames], squared[:, frames], outside[:, frames, None]
                pulled = np.where(outside, body * (self.reach / np.sqrt(squared))[..., None] - body, 0.0)
                velocity += _times(self.operator[:, self.inner[frames]], pulled)
        return np.sqrt(np.einsum("kij,kij->ki", velocity, velocity))
