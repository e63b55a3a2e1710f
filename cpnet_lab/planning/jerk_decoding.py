"""Minimum-jerk decoding: the smoothest reach whose Fig. 5 code is a given 9-bit outcome.

The paper never says how nine bits become a path.  Read as a CP-net preference
plus the standard model of human reaching (Flash & Hogan 1985), the decoding
of a code is the path from D0 to the target that minimises the integrated
squared jerk, at rest at both ends, over the reach duration T, subject to the
code: passing point P_i, at its equal-time instant ``t_i = i T / 10``, lies on
the side of its reference distance ``r_i = (i/10)|target|`` that bit i says,
at least ``margin`` from it:

* bit 1: ``u · P_i >= r_i + margin`` with ``u = target / |target|`` (linear;
  it implies ``|P_i| > r_i``, the encoding's rule);
* bit 0: ``|P_i| <= r_i - margin`` (a second-order cone).

Given the positions at the instants t_i, the minimum-jerk path through them is
the clamped quintic spline (C⁴ at the knots), so the cost is a quadratic form
of the nine passing points: a 27-variable convex problem.  It is solved with
proxsuite (dense ProxQP) and outer linearisation of the cones (each violated
cone adds the tangent plane at the current point and the QP is solved again;
Kelley's cutting planes).  An optional pull towards a mean shape trades
smoothness for resemblance.

Examples
--------
>>> import numpy as np
>>> result = decode_minimum_jerk("000001111", [0.0, 0.3, -0.38], duration=3.0)
>>> result.status, result.code, round(result.achieved_margin, 4)
('optimal', '000001111', 0.005)
>>> encode(result.points).tolist()
[0, 0, 0, 0, 0, 1, 1, 1, 1]
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import proxsuite

from cpnet_lab.arm.minimum_jerk import minimum_jerk_spline
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import PlanningError
from cpnet_lab.planning.decoding import DEFAULT_MARGIN, check_outcome
from cpnet_lab.planning.metrics import DEFAULT_DURATION, DEFAULT_RATE, SmoothPath, _check_duration_rate, smooth_path
from cpnet_lab.recordings.encoding import N_BITS, N_POINTS, encode

__all__ = ["DEFAULT_MARGIN", "MARGIN_GUARD", "MAX_CUTS", "SOLVERS", "JerkDecoding", "decode_minimum_jerk",
           "decode_all_codes", "jerk_objective", "ERRATA"]

#: Extra distance the solver keeps from ``reference ± margin``, m, so that solver tolerances never
#: bring a passing point inside the margin.
MARGIN_GUARD = 1e-9
#: Cutting-plane rounds per code before the code is reported as ``"not converged"``.
MAX_CUTS = 60
#: Largest cone violation accepted before the final radial projection, in units of |target|.
_CONE_TOL = 1e-9
_STATUSES = ("optimal", "infeasible", "not converged")


@dataclass(frozen=True)
class JerkDecoding:
    """The minimum-jerk path with one code, or why there is none.

    Attributes
    ----------
    code : str
        The outcome, 9 digits.
    status : str
        ``"optimal"``, ``"infeasible"`` (no path has the code at that margin) or
        ``"not converged"`` (cutting-plane budget :data:`MAX_CUTS` exhausted).
    reason : str
        Why, in one sentence ("" when optimal).
    points : numpy.ndarray, shape (11, 3)
        Start (D0), P1..P9 at the equal-time instants, target; m.  NaN unless optimal.
    path : SmoothPath or None
        The path sampled at ``rate`` (None unless optimal and sampled).
    duration : float
        s.
    margin : float
        Requested margin, m.
    achieved_margin : float
        Smallest |Q_i − r_i| of the decoded points, m (NaN unless optimal).
    objective : float
        Dimensionless squared jerk ``T⁵ / (2 D²) ∫|jerk|² dt`` with D = |target| (360 for the
        straight minimum-jerk reach), plus the shape term; NaN unless optimal.
    cuts : int
        Tangent planes added to the cones.
    """

    code: str
    status: str
    reason: str
    points: np.ndarray
    path: SmoothPath | None
    duration: float
    margin: float
    achieved_margin: float
    objective: float
    cuts: int

    @property
    def feasible(self) -> bool:
        """Whether a path with this code was found."""
        return self.status == "optimal"

    def smooth(self, rate: float = DEFAULT_RATE) -> SmoothPath:
        """The path sampled at ``rate`` Hz (:func:`~cpnet_lab.planning.metrics.smooth_path`)."""
        if not self.feasible:
            raise PlanningError(f"code {self.code} has no decoded path: {self.status} ({self.reason})")
        return smooth_path(self.points, duration=self.duration, rate=rate)


@lru_cache(maxsize=1)
def _jerk_gram() -> np.ndarray:
    """G (11, 11) with ∫₀¹ |y'''(τ)|² dτ = Y^T G Y for the clamped quintic spline through Y at τ_i = i/10.

    Exact: the jerk is piecewise quadratic, integrated by 3-point Gauss–Legendre per segment.
    """
    knots = np.linspace(0.0, 1.0, N_POINTS)
    basis = minimum_jerk_spline(knots, np.eye(N_POINTS))
    nodes, weights = np.polynomial.legendre.leggauss(3)
    h = knots[1] - knots[0]
    tau = (knots[:-1, None] + h * (nodes[None] + 1) / 2).ravel()
    w = np.tile(weights * h / 2, N_POINTS - 1)
    jerk = basis(tau, nu=3)                                  # (samples, 11): jerk of each basis spline
    gram = (jerk * w[:, None]).T @ jerk
    return 0.5 * (gram + gram.T)


def jerk_objective(points) -> float:
    """Dimensionless squared jerk ``T⁵ / (2 D²) ∫|jerk|² dt`` of the minimum-jerk path through 11 points.

    D = |target − start|.  360 for the straight minimum-jerk reach.  Independent of T: with
    ``t = T τ`` the factor T⁵ cancels the jerk's T⁻⁶ and dt = T dτ.

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm.minimum_jerk import minimum_jerk_progress
    >>> straight = minimum_jerk_progress(np.linspace(0, 1, 11))[:, None] * np.array([0.3, 0.0, 0.4])
    >>> round(jerk_objective(straight), 6)
    360.0
    """
    points = np.asarray(points, dtype=float)
    distance = float(np.linalg.norm(points[-1] - points[0]))
    y = (points - points[0]) / distance
    return float(0.5 * np.einsum("ic,ij,jc->", y, _jerk_gram(), y))


def _check_margin(margin):
    if isinstance(margin, bool) or not isinstance(margin, (int, float, np.integer, np.floating)) \
            or not np.isfinite(margin) or margin <= 0:
        raise PlanningError(f"margin must be a positive finite number of metres, got {margin!r}")
    return float(margin)


def _check_target(target):
    if isinstance(target, str):
        raise PlanningError(f"target must be a 3-vector of metres, got the string {target!r}")
    try:
        array = np.array(target, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PlanningError(f"target is not numeric: {target!r}") from exc
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise PlanningError(f"target must be a finite 3-vector (m, relative to D0), got {target!r}")
    if np.linalg.norm(array) <= 1e-9:
        raise PlanningError(f"target {array.tolist()} equals the start D0: the reference line is undefined")
    return array


def _check_shape(mean_shape, shape_weight, distance):
    if isinstance(shape_weight, bool) or not isinstance(shape_weight, (int, float, np.integer, np.floating)) \
            or not np.isfinite(shape_weight) or shape_weight < 0:
        raise PlanningError(f"shape_weight must be a non-negative finite number, got {shape_weight!r}")
    if shape_weight == 0:
        return np.zeros((N_BITS, 3))
    if mean_shape is None:
        raise PlanningError(f"shape_weight {shape_weight!r} > 0 needs a mean_shape (11, 3)")
    shape = np.array(mean_shape, dtype=float)
    if shape.shape != (N_POINTS, 3) or not np.all(np.isfinite(shape)):
        raise PlanningError(f"mean_shape must be a finite (11, 3) array of metres, got shape {shape.shape}")
    return shape[1:-1] / distance


@dataclass(frozen=True)
class _Problem:
    """The dimensionless QP data of one target: positions in units of D = |target|, time in units of T."""

    hessian: np.ndarray        # (27, 27), scaled to a largest entry of 1 (conditioning of ProxQP)
    linear: np.ndarray         # (27,), scaled alike
    constant: float            # unscaled constant of the objective
    scale: float               # objective = (½ zᵀHz + lᵀz) / scale + constant
    direction: np.ndarray      # u, (3,)
    reference: np.ndarray      # r_i / D = i / 10, (9,)
    margin: float              # (margin + guard) / D
    distance: float


def _problem(target, margin, mean_shape=None, shape_weight=0.0) -> _Problem:
    distance = float(np.linalg.norm(target))
    u = target / distance
    shape = _check_shape(mean_shape, shape_weight, distance)
    gram = _jerk_gram()
    inner, cross = gram[1:-1, 1:-1], gram[1:-1, -1]
    w = 2.0 * float(shape_weight) / N_BITS
    hessian = np.kron(inner, np.eye(3)) + w * np.eye(3 * N_BITS)
    linear = np.kron(cross, u) - w * shape.ravel()
    constant = 0.5 * gram[-1, -1] + 0.5 * w * float(np.sum(shape**2))
    scale = 1.0 / float(np.abs(hessian).max())
    return _Problem(hessian * scale, linear * scale, constant, scale, u, np.arange(1, N_BITS + 1) / (N_POINTS - 1),
                    (margin + MARGIN_GUARD) / distance, distance)


def _row(i, vector):
    row = np.zeros(3 * N_BITS)
    row[3 * i:3 * i + 3] = vector
    return row


def _infeasible_reason(bits, problem, margin):
    behind = [i for i in range(N_BITS) if bits[i] == 0 and problem.reference[i] - problem.margin < 0]
    if not behind:
        return ""
    i = behind[0]
    return (f"P{i + 1} has bit 0, so it must lie within {problem.reference[i] * problem.distance:.4g} m − margin "
            f"of D0, but margin {margin:g} m exceeds that reference distance")


def _solve(bits, problem):
    """Cutting-plane ProxQP solve; returns (passing points (9, 3) in units of D or None, cuts, failure reason)."""
    ones, zeros = np.flatnonzero(bits == 1), np.flatnonzero(bits == 0)
    u, r, m = problem.direction, problem.reference, problem.margin
    rows = [_row(i, u) for i in ones] + [_row(i, u) for i in zeros]        # first cut of each cone: along u
    lower = [r[i] + m for i in ones] + [-np.inf] * len(zeros)
    upper = [np.inf] * len(ones) + [r[i] - m for i in zeros]
    for cuts in range(MAX_CUTS + 1):
        qp = proxsuite.proxqp.dense.QP(3 * N_BITS, 0, len(rows))
        qp.settings.eps_abs = 1e-12          # on the scaled problem: about 1e-8 |target| in position
        qp.settings.eps_rel = 0.0
        qp.settings.eps_primal_inf = 1e-14   # the default 1e-4 flags near-parallel cuts as infeasible
        qp.settings.compute_preconditioner = False
        qp.settings.verbose = False
        qp.init(problem.hessian, problem.linear, None, None, np.array(rows), np.array(lower), np.array(upper))
        qp.solve()
        if qp.results.info.status != proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED:
            return None, cuts, f"ProxQP stopped with {qp.results.info.status.name} after {qp.results.info.iter} iterations"
        x = qp.results.x.reshape(N_BITS, 3).copy()
        norms = np.linalg.norm(x[zeros], axis=1)
        excess = norms - (r[zeros] - m)
        if not excess.size or excess.max() <= _CONE_TOL:
            return x, cuts, ""
        for i, norm, over in zip(zeros, norms, excess):
            if over > _CONE_TOL:
                rows.append(_row(i, x[i] / norm))
                lower.append(-np.inf)
                upper.append(r[i] - m)
    return None, MAX_CUTS, f"cone constraints still violated after MAX_CUTS = {MAX_CUTS} cutting planes"


def _solve_slsqp(bits, problem):
    """The same problem by scipy's SLSQP with the exact cones ``(r_i − m)² − |P_i|² >= 0`` (a cross-check)."""
    from scipy.optimize import minimize

    ones, zeros = np.flatnonzero(bits == 1), np.flatnonzero(bits == 0)
    u, r, m = problem.direction, problem.reference, problem.margin
    constraints = []
    if ones.size:
        rows = np.array([_row(i, u) for i in ones])
        bounds = r[ones] + m
        constraints.append({"type": "ineq", "fun": lambda z: rows @ z - bounds, "jac": lambda z: rows})
    if zeros.size:
        radii = r[zeros] - m

        def cones(z):
            return radii**2 - np.sum(z.reshape(N_BITS, 3)[zeros] ** 2, axis=1)

        def cone_jacobian(z):
            return np.array([_row(i, -2.0 * z[3 * i:3 * i + 3]) for i in zeros])

        constraints.append({"type": "ineq", "fun": cones, "jac": cone_jacobian})
    start = np.outer(r, u).ravel()
    result = minimize(lambda z: 0.5 * z @ problem.hessian @ z + problem.linear @ z, start,
                      jac=lambda z: problem.hessian @ z + problem.linear, constraints=constraints,
                      method="SLSQP", options={"ftol": 1e-14, "maxiter": 300})
    if not result.success:
        return None, 0, f"SLSQP stopped: {result.message}"
    return result.x.reshape(N_BITS, 3), 0, ""


_SOLVERS = {"proxsuite": _solve, "slsqp": _solve_slsqp}
#: Solvers of :func:`decode_minimum_jerk`: ProxQP with cutting planes (default) or scipy's SLSQP.
SOLVERS = tuple(_SOLVERS)


def _finish(bits, x, problem):
    """Move passing points onto their constraint sets exactly (a change below the solver tolerance)."""
    u, r, m = problem.direction, problem.reference, problem.margin
    for i in range(N_BITS):
        if bits[i] == 1:
            x[i] += max(0.0, r[i] + m - float(u @ x[i])) * u
        else:
            norm = float(np.linalg.norm(x[i]))
            if norm > r[i] - m:
                x[i] *= (r[i] - m) / norm
    return x


def _decode(bits, target, duration, margin, problem, rate, solver="proxsuite"):
    code = "".join(map(str, bits))
    nan_points = np.full((N_POINTS, 3), np.nan)
    reason = _infeasible_reason(bits, problem, margin)
    if reason:
        return JerkDecoding(code, "infeasible", reason, nan_points, None, duration, margin, np.nan, np.nan, 0)
    x, cuts, failure = _SOLVERS[solver](bits, problem)
    if failure:
        return JerkDecoding(code, "not converged", failure, nan_points, None, duration, margin, np.nan, np.nan, cuts)
    x = _finish(bits, x, problem)
    z = x.ravel()
    objective = float((0.5 * z @ problem.hessian @ z + problem.linear @ z) / problem.scale + problem.constant)
    points = np.vstack([np.zeros(3), x * problem.distance, target])
    gaps = np.linalg.norm(points[1:-1], axis=1) - np.arange(1, N_BITS + 1) / (N_POINTS - 1) * np.linalg.norm(target)
    achieved = float(np.abs(gaps).min())          # the Fig. 5 rule of cpnet_lab.recordings.encoding.encode
    if not np.array_equal((gaps > 0).astype(int), bits) or achieved < margin:
        return JerkDecoding(code, "not converged", f"the solution's code margin {achieved:.3g} m is below {margin:g} m",
                            nan_points, None, duration, margin, np.nan, np.nan, cuts)
    path = smooth_path(points, duration=duration, rate=rate) if rate is not None else None
    return JerkDecoding(code, "optimal", "", points, path, duration, margin, float(achieved), objective, cuts)


def _check_common(target, duration, margin, rate, solver):
    if solver not in _SOLVERS:
        raise PlanningError(f"solver must be one of {SOLVERS}, got {solver!r}")
    target = _check_target(target)
    margin = _check_margin(margin)
    _check_duration_rate(duration, DEFAULT_RATE if rate is None else rate)
    return target, float(duration), margin


def decode_minimum_jerk(outcome, target, duration: float = DEFAULT_DURATION, *, margin: float = DEFAULT_MARGIN,
                        rate: float = DEFAULT_RATE, mean_shape=None, shape_weight: float = 0.0,
                        solver: str = "proxsuite") -> JerkDecoding:
    """The minimum-jerk reach from D0 to ``target`` whose Fig. 5 code is ``outcome``.

    Minimises ``T⁵ / (2 D²) ∫|jerk|² dt + shape_weight · mean_i |P_i − M_i|² / D²``
    (D = |target|, M the mean shape) over paths at rest at both ends, with
    each passing point on its bit's side of its reference at least ``margin``
    away (module docstring).

    Parameters
    ----------
    outcome : str or array_like of 0/1, shape (9,)
        E.g. the CP-net optimum ``"000001111"``.
    target : array_like, shape (3,)
        m, relative to D0 (Kinect axes, as the recordings).
    duration : float, optional
        Reach duration T, s (e.g. the subject's median reach duration).
    margin : float, optional
        Least distance of a passing point from its reference distance, m (> 0).
    rate : float or None, optional
        Sampling rate of ``result.path``, Hz; None skips sampling.
    mean_shape : array_like, shape (11, 3), optional
        Shape to pull towards (e.g. the recordings' mean trajectory), m.
    shape_weight : float, optional
        Weight of the pull (0: smoothest path; 1e3 to 1e5: visibly towards the
        mean shape; the straight minimum-jerk reach scores 360 on the jerk term).
    solver : {"proxsuite", "slsqp"}, optional
        ProxQP (dense) with cutting planes on the cones, or scipy's SLSQP with
        the exact cones (about 30 times slower; kept as a cross-check).

    Returns
    -------
    JerkDecoding
        ``status == "optimal"``.

    Raises
    ------
    PlanningError
        Bad outcome, target at D0, duration or margin not positive, a code that
        is infeasible at that margin or not solved within :data:`MAX_CUTS`.

    Examples
    --------
    >>> result = decode_minimum_jerk("111111111", [0.0, 0.3, -0.38], duration=3.0, rate=100.0)
    >>> len(result.path.t), bool(result.objective > 360.0)
    (301, True)
    """
    bits = check_outcome(outcome)
    target, duration, margin = _check_common(target, duration, margin, rate, solver)
    problem = _problem(target, margin, mean_shape, shape_weight)
    result = _decode(bits, target, duration, margin, problem, rate, solver)
    if not result.feasible:
        raise PlanningError(f"code {result.code} at margin {margin:g} m: {result.status} — {result.reason}")
    return result


def decode_all_codes(target, duration: float = DEFAULT_DURATION, *, margin: float = DEFAULT_MARGIN,
                     rate: float | None = None, mean_shape=None, shape_weight: float = 0.0,
                     solver: str = "proxsuite") -> dict:
    """:func:`decode_minimum_jerk` for all 512 codes, with a per-code status instead of errors.

    Parameters
    ----------
    target, duration, margin, mean_shape, shape_weight, solver
        As :func:`decode_minimum_jerk`.
    rate : float or None, optional
        Sampling rate of each path, Hz; None (default) leaves ``path`` None
        (sample one later with :meth:`JerkDecoding.smooth`).

    Returns
    -------
    dict of str to JerkDecoding
        In binary order, ``"000000000"`` first.

    Examples
    --------
    >>> codes = decode_all_codes([0.0, 0.3, -0.38], 3.0)
    >>> len(codes), sum(c.feasible for c in codes.values())
    (512, 512)
    >>> codes = decode_all_codes([0.0, 0.3, -0.38], 3.0, margin=0.05)   # P1 behind needs margin < 4.8 cm
    >>> codes["000000000"].status, sum(c.feasible for c in codes.values())
    ('infeasible', 256)
    """
    target, duration, margin = _check_common(target, duration, margin, rate, solver)
    problem = _problem(target, margin, mean_shape, shape_weight)
    out = {}
    for bits in itertools.product((0, 1), repeat=N_BITS):
        result = _decode(np.array(bits), target, duration, margin, problem, rate, solver)
        out[result.code] = result
    return out


# --- Errata ----------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="planning-minimum-jerk-decoding",
        where="§4, Fig. 7 ('The trajectory is shown in Fig. 7'; the planned trajectory 'has high efficiency "
              "and comfort with human like movement characteristics')",
        kind="reconstruction",
        paper="No rule turns the optimum's nine bits into a path.",
        ours="decode_minimum_jerk: the path from D0 to the target minimising T⁵/(2D²)∫|jerk|²dt (Flash & "
             "Hogan 1985), at rest at both ends, over the median reach duration, with P_i at t_i = iT/10 "
             f"on its bit's side of (i/10)|target| by at least {1000 * DEFAULT_MARGIN:g} mm (bit 1 as u·P_i ≥ r_i + margin along "
             "the target direction u, bit 0 as |P_i| ≤ r_i − margin); optional pull towards the "
             "recordings' mean shape (weight 0 by default). Solved by proxsuite with cutting planes on "
             "the cones. With weight 0 the problem is symmetric about the line D0→target, so the "
             "decoded path is straight and the code only changes the speed along it.",
        why="The smoothest motion with the optimum's code is the decoding that best serves the claim "
            "of human-likeness; the rank-weighted mean of the recordings (planning-decode-rule) stays "
            "as the data-driven alternative.",
    ),
)
