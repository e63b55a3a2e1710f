"""Closed-form (Pieper) inverse kinematics of the KUKA KR210, vectorised over waypoints.

The KR210's last three axes meet in one point, the wrist centre, so its IK
splits (Pieper 1968): the wrist centre ``p - R t_tool`` fixes q1..q3 (a
planar two-link problem after the base rotation q1), and the orientation
``R_3^6 = R_0^3(q1..q3)^T R R_tool^T`` fixes q4..q6 (a z-x-z Euler
decomposition).  Each waypoint has up to eight solutions:

====  ========  =====  ======
code  shoulder  elbow  wrist
====  ========  =====  ======
0     front     up     noflip
1     front     up     flip
2     front     down   noflip
3     front     down   flip
4     back      up     noflip
5     back      up     flip
6     back      down   noflip
7     back      down   flip
====  ========  =====  ======

All eight are computed for every waypoint at once (NumPy, no Python loop per
waypoint).  Along a path the branch nearest, in joint space, to the previous
waypoint's solution is kept (for the first waypoint: nearest ``q_prev``); the
greedy choice is a chain of maps on the eight branches, composed by a
parallel prefix scan.  Joints whose range spans more than a turn (q1, q4, q6)
are then unwrapped along the path so they move continuously.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cpnet_lab._checks import as_float_array
from cpnet_lab.arm.arms import KR210
from cpnet_lab.arm.dh import DHTable, _has_bool, tip_poses
from cpnet_lab.arm.ik import IKResult
from cpnet_lab.errors import KinematicsError

__all__ = ["KR210IKResult", "kr210_ik", "kr210_ik_branches", "solve_ik_kr210", "BRANCH_NAMES", "STATUSES"]

#: Branch names by code: ``4 * back + 2 * elbow_down + wrist_flip``.
BRANCH_NAMES = tuple(f"{s}/{e}/{w}" for s in ("front", "back") for e in ("up", "down") for w in ("noflip", "flip"))
#: Values of :attr:`KR210IKResult.status`.
STATUSES = ("ok", "unreachable", "out_of_limits")

_TWO_PI = 2.0 * np.pi
#: Twists alpha_{i-1} of a KR210-type chain (modified D–H), rad.
_ALPHAS = (0.0, -np.pi / 2, 0.0, -np.pi / 2, np.pi / 2, -np.pi / 2)
#: Below this, sin(q5) (wrist) or the wrist centre's distance to the q1 axis (shoulder) counts as zero.
_SINGULAR = 1e-10
#: Slack on |cos(elbow)| <= 1 (rounding at the workspace boundary).
_REACH_SLACK = 1e-12
#: Slack on the joint limits, rad: near the wrist singularity q4 and q6 carry rounding errors of
#: about 1e-16 / sin(q5); a value within the slack of a limit is set onto it.
_LIMIT_SLACK = 1e-9


@dataclass(frozen=True)
class KR210IKResult:
    """Per-waypoint result of :func:`kr210_ik`.

    Attributes
    ----------
    q : numpy.ndarray, shape (N, 6)
        Joint angles, rad, within the joint limits; NaN rows where
        ``reachable`` is False.
    reachable : numpy.ndarray of bool, shape (N,)
        True where a solution within the joint limits was found.
    status : numpy.ndarray of str, shape (N,)
        ``"ok"``, ``"unreachable"`` (the wrist centre is out of the arm's
        reach) or ``"out_of_limits"`` (solutions exist, none within the
        joint limits).
    branch : numpy.ndarray of int, shape (N,)
        Code of the chosen branch (see :data:`BRANCH_NAMES`), -1 where not
        reachable.
    n_solutions : numpy.ndarray of int, shape (N,)
        Number of branches within the joint limits (0..8).
    singular : numpy.ndarray of bool, shape (N,)
        Wrist (sin q5 = 0: only q4 + q6 is determined, q4 is held from the
        previous waypoint) or shoulder (wrist centre on the q1 axis: q1 is
        held) singularity.
    wrapped : numpy.ndarray of bool, shape (N,)
        Waypoints where a multi-turn joint (q1, q4, q6) had to jump by 2 pi
        to stay within its limits.
    position_error : numpy.ndarray, shape (N,)
        Distance between the forward kinematics of ``q`` and the target, m
        (NaN where not reachable or ``check=False``).
    orientation_error : numpy.ndarray, shape (N,)
        Angle between reached and target orientation, rad (NaN likewise).
    """

    q: np.ndarray
    reachable: np.ndarray
    status: np.ndarray
    branch: np.ndarray
    n_solutions: np.ndarray
    singular: np.ndarray
    wrapped: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray

    @property
    def n(self) -> int:
        """Number of waypoints."""
        return int(self.q.shape[0])

    @property
    def all_reachable(self) -> bool:
        """True when every waypoint has a solution within the limits."""
        return bool(np.all(self.reachable))

    @property
    def unreachable(self) -> np.ndarray:
        """Indices of the waypoints without a solution, shape (k,)."""
        return np.flatnonzero(~self.reachable)

    @property
    def branch_names(self) -> np.ndarray:
        """Name of each waypoint's branch (``"front/up/noflip"`` ...), ``""`` where not reachable."""
        names = np.array(BRANCH_NAMES + ("",))
        return names[np.where(self.branch >= 0, self.branch, len(BRANCH_NAMES))]

    @property
    def branch_switches(self) -> np.ndarray:
        """Indices k where the branch differs from waypoint k-1's (both reachable), shape (k,)."""
        b = self.branch
        both = (b[1:] >= 0) & (b[:-1] >= 0)
        return np.flatnonzero(both & (b[1:] != b[:-1])) + 1

    def summary(self) -> dict:
        """Counts per status, branch switches, singular waypoints and worst errors (m, rad)."""
        finite = self.reachable & np.isfinite(self.position_error)
        return {
            "n": self.n,
            **{status: int(np.sum(self.status == status)) for status in STATUSES},
            "branch_switches": int(self.branch_switches.size),
            "singular": int(self.singular.sum()),
            "wrapped": int(self.wrapped.sum()),
            "max_position_error": float(self.position_error[finite].max()) if finite.any() else float("nan"),
            "max_orientation_error": float(self.orientation_error[finite].max()) if finite.any() else float("nan"),
        }


def _check_table(dh_table) -> dict:
    """The geometry of a KR210-type table (spherical wrist, the KR210's twists), or a named error."""
    if not isinstance(dh_table, DHTable):
        raise KinematicsError(f"kr210_ik: dh_table must be a DHTable, got {type(dh_table).__name__}")
    joints = dh_table.joints
    if len(joints) != 6:
        raise KinematicsError(f"kr210_ik: dh_table {dh_table.name!r} has {len(joints)} joints; "
                              "the closed form needs 6")
    alphas = np.array([j.alpha_prev for j in joints])
    zeros = {"a_prev of q1": joints[0].a_prev, "d of q2": joints[1].d, "d of q3": joints[2].d,
             "a_prev of q5": joints[4].a_prev, "d of q5": joints[4].d, "a_prev of q6": joints[5].a_prev,
             "d of q6": joints[5].d}
    bad = [name for name, value in zeros.items() if abs(value) > 1e-12]
    if np.abs(alphas - _ALPHAS).max() > 1e-12 or bad:
        raise KinematicsError(
            f"kr210_ik: dh_table {dh_table.name!r} is not a KR210-type chain (twists {_ALPHAS} rad and a "
            f"spherical wrist are needed; nonzero: {bad}, twists {alphas.round(6).tolist()}); use solve_ik")
    geometry = {"d1": joints[0].d, "a1": joints[1].a_prev, "a2": joints[2].a_prev, "a3": joints[3].a_prev,
                "d4": joints[3].d, "offset": np.array([j.theta_offset for j in joints])}
    if abs(geometry["a2"]) < 1e-12 or np.hypot(geometry["a3"], geometry["d4"]) < 1e-12:
        raise KinematicsError(f"kr210_ik: dh_table {dh_table.name!r} has a zero-length upper arm or forearm")
    return geometry


def _check_rigid(matrix: np.ndarray, name: str) -> None:
    """Raise unless every (N, 3, 3) block is a rotation matrix (orthonormal within 1e-6, det +1)."""
    x, y, z = matrix[:, :, 0], matrix[:, :, 1], matrix[:, :, 2]
    dot = lambda a, b: np.einsum("ni,ni->n", a, b)                               # noqa: E731
    ortho = np.max(np.abs([dot(x, x) - 1.0, dot(y, y) - 1.0, dot(z, z) - 1.0, dot(x, y), dot(x, z), dot(y, z)]),
                   axis=0)
    det = ((x[:, 1] * y[:, 2] - x[:, 2] * y[:, 1]) * z[:, 0] + (x[:, 2] * y[:, 0] - x[:, 0] * y[:, 2]) * z[:, 1]
           + (x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0]) * z[:, 2])
    bad = np.flatnonzero((ortho > 1e-6) | (det < 0))
    if bad.size:
        raise KinematicsError(f"kr210_ik: {name} at waypoint(s) {bad[:10].tolist()}"
                              f"{' ...' if bad.size > 10 else ''} are not rotation matrices "
                              "(orthonormal with determinant +1)")


def _check_inputs(positions, rotations, q_prev, tool, dh_table):
    """Validated (positions (N, 3), rotations (N, 3, 3), q_prev (6,), tool (4, 4))."""
    for name, value in (("positions", positions), ("rotations", rotations), ("tool", tool)):
        if _has_bool(value):
            raise KinematicsError(f"kr210_ik: {name} must be numbers, not booleans")
    positions = as_float_array(positions, "kr210_ik: positions", shape=[(3,), (None, 3)], error=KinematicsError)
    rotations = as_float_array(rotations, "kr210_ik: rotations", shape=[(3, 3), (None, 3, 3)],
                               error=KinematicsError)
    positions, rotations = positions.reshape(-1, 3), rotations.reshape(-1, 3, 3)
    if positions.shape[0] != rotations.shape[0]:
        raise KinematicsError(f"kr210_ik: positions has {positions.shape[0]} waypoints but rotations has "
                              f"{rotations.shape[0]}")
    if positions.shape[0] == 0:
        raise KinematicsError("kr210_ik: positions is empty (N = 0 waypoints)")
    for name, array in (("positions", positions), ("rotations", rotations)):
        bad = np.flatnonzero(~np.isfinite(array.reshape(len(array), -1)).all(axis=1))
        if bad.size:
            raise KinematicsError(f"kr210_ik: {name} contain NaN or infinity at waypoint(s) {bad[:10].tolist()}")
    _check_rigid(rotations, "rotations")
    if q_prev is None:
        q_prev = np.zeros(6)
    else:
        if isinstance(q_prev, (bool, np.bool_)):
            raise KinematicsError(f"kr210_ik: q_prev must be 6 joint angles (rad), got {q_prev!r}")
        q_prev = as_float_array(q_prev, "kr210_ik: q_prev", shape=(6,), error=KinematicsError)
        if not np.all(np.isfinite(q_prev)):
            raise KinematicsError(f"kr210_ik: q_prev contains NaN or infinity: {q_prev.tolist()}")
    tool = dh_table.tool if tool is None else as_float_array(tool, "kr210_ik: tool", shape=(4, 4),
                                                             error=KinematicsError)
    if not np.all(np.isfinite(tool)) or np.abs(tool[3] - [0, 0, 0, 1]).max() > 1e-9:
        raise KinematicsError("kr210_ik: tool must be a finite 4x4 rigid transform with bottom row [0, 0, 0, 1]")
    _check_rigid(tool[None, :3, :3], "tool")
    return positions, rotations, q_prev, tool


def _hold_where(values: np.ndarray, hold: np.ndarray, first: np.ndarray) -> np.ndarray:
    """Replace ``values[k]`` where ``hold[k]`` by the last unheld value before it (``first`` if none); axis 0."""
    if not hold.any():
        return values
    n = values.shape[0]
    index = np.where(hold, -1, np.arange(n).reshape((n,) + (1,) * (hold.ndim - 1)))
    index = np.maximum.accumulate(index, axis=0)
    held = np.take_along_axis(values, np.maximum(index, 0), axis=0)
    return np.where(index < 0, first, held)


def _wrap(angle):
    """Angle difference mapped into [-pi, pi]."""
    return angle - _TWO_PI * np.round(angle / _TWO_PI)


def _norm2(x, y):
    """sqrt(x² + y²) (numpy.hypot is several times slower and the values here are far from overflow)."""
    return np.sqrt(x * x + y * y)


def _held_angle(theta, cos, sin, hold, first):
    """Hold ``theta`` where ``hold`` (see :func:`_hold_where`), with its cosine and sine recomputed there."""
    if not hold.any():
        return theta, cos, sin
    theta = _hold_where(theta, hold, first)
    return theta, np.where(hold, np.cos(theta), cos), np.where(hold, np.sin(theta), sin)


def _arm(wrist, geometry, q_ref):
    """q1..q3 of the four (shoulder, elbow) branches from the wrist centres ``wrist`` (N, 3).

    Returns ``(theta, cos, sin)`` of q1 (N, 2) and of q2, q3 (N, 2, 2), the
    reach mask (N, 2) and the shoulder-singular mask (N,) (wrist centre on
    the q1 axis, where q1 is held from the previous waypoint).
    """
    d1, a1, a2, a3, d4 = (geometry[k] for k in ("d1", "a1", "a2", "a3", "d4"))
    # q1: the base rotation that brings the wrist centre into the arm's plane, facing it or turned away.
    radius = _norm2(wrist[:, 0], wrist[:, 1])
    on_axis = radius < _SINGULAR
    safe = np.where(on_axis, 1.0, radius)
    theta1, c1, s1 = _held_angle(np.arctan2(wrist[:, 1], wrist[:, 0]), wrist[:, 0] / safe, wrist[:, 1] / safe,
                                 on_axis, q_ref[0] + geometry["offset"][0])
    sign = np.array([1.0, -1.0])                                               # front, back
    theta1 = np.stack([theta1, theta1 + np.pi], axis=1)                        # (N, 2)
    c1, s1 = c1[:, None] * sign, s1[:, None] * sign
    # q3: the elbow angle of the triangle joint 2 - elbow - wrist centre (law of cosines), up or down.
    rho = radius[:, None] * sign - a1                                          # along x1, from joint 2
    height = (d1 - wrist[:, 2])[:, None]                                       # (N, 1)
    forearm = np.sqrt(a3 * a3 + d4 * d4)
    cos_phi, sin_phi = a3 / forearm, d4 / forearm
    cos_elbow = (rho**2 + height**2 - a2**2 - forearm**2) / (2.0 * a2 * forearm)
    reach = np.abs(cos_elbow) <= 1.0 + _REACH_SLACK                             # (N, 2)
    ce = np.clip(cos_elbow, -1.0, 1.0)[:, :, None]
    se = np.sqrt(1.0 - ce * ce) * sign                                         # (N, 2, 2): up, down
    theta3 = np.arccos(ce) * sign - np.arctan2(sin_phi, cos_phi)
    c3, s3 = ce * cos_phi + se * sin_phi, se * cos_phi - ce * sin_phi
    # q2: rotate the arm's (x, y) in frame 2 onto the wrist centre's (rho, height).
    x = a2 + a3 * c3 - d4 * s3
    y = a3 * s3 + d4 * c3
    r, h = rho[:, :, None], height[:, :, None]
    big_x, big_y = x * r + y * h, x * h - y * r
    scale = np.maximum(_norm2(big_x, big_y), 1e-300)
    joints = ((theta1, c1, s1), (np.arctan2(big_y, big_x), big_x / scale, big_y / scale), (theta3, c3, s3))
    return joints, reach, on_axis


def _wrist(r6, shoulder, arm23, geometry, q_ref):
    """q4..q6 (before the wrist flip) of the four (shoulder, elbow) branches, each ``(theta, cos, sin)`` (N, 2, 2).

    A z-x-z decomposition of ``R_3^6 = R_0^3^T R_6`` with
    ``R_0^3 = Rz(theta1) Rx(-pi/2) Rz(theta2 + theta3)``; ``shoulder`` is
    (cos, sin) of q1 (N, 2), ``arm23`` (cos, sin) of q2 + q3 (N, 2, 2).  Also
    returns the wrist-singular mask (sin q5 = 0, where q4 is held).
    """
    (c1, s1), (c23, s23) = shoulder, arm23

    # Entry (i, k) of R_3^6: column i of R_0^3 dotted with column k of R_6; u(k): column k turned by -q1.
    def u(k):
        return (c1 * r6[:, None, 0, k] + s1 * r6[:, None, 1, k])[:, :, None]

    def row0(k):
        return c23 * u(k) - s23 * r6[:, None, None, 2, k]

    def row1(k):
        return -s23 * u(k) - c23 * r6[:, None, None, 2, k]

    r02, r10, r11, c5 = row0(2), row1(0), row1(1), row1(2)
    r22 = np.broadcast_to((-s1 * r6[:, None, 0, 2] + c1 * r6[:, None, 1, 2])[:, :, None], c23.shape)
    s5 = _norm2(r02, r22)
    singular = s5 < _SINGULAR
    safe5 = np.where(singular, 1.0, s5)
    theta4, c4, s4 = _held_angle(np.arctan2(r22, -r02), -r02 / safe5, r22 / safe5, singular,
                                 q_ref[3] + geometry["offset"][3])
    theta6, c6, s6 = np.arctan2(-r11, r10), r10 / safe5, -r11 / safe5
    if singular.any():
        # Only q4 + q6 (q5 = 0) or q6 - q4 (q5 = pi) is determined: q4 is held, q6 follows.
        r00, r01 = row0(0), row0(1)
        theta6 = np.where(singular, np.where(c5 > 0, np.arctan2(-r01, r00) - theta4,
                                             np.arctan2(r01, -r00) + theta4), theta6)
        c6, s6 = np.where(singular, np.cos(theta6), c6), np.where(singular, np.sin(theta6), s6)
    return ((theta4, c4, s4), (np.arctan2(s5, c5), c5, s5), (theta6, c6, s6)), singular


def _candidates(wrist, r6, geometry, q_ref):
    """All eight branches of every waypoint, as D–H angles (offsets included).

    The branches form a grid (N, shoulder, elbow, wrist): the code is
    ``4 s + 2 e + w``, and a joint's values have size 1 along the axes it
    does not depend on (q1 is (N, 2, 1, 1), q2 and q3 (N, 2, 2, 1)).
    Returns ``joints`` (per joint: angle, cosine, sine on that grid),
    ``reach`` (N, 2, 1, 1) and ``singular`` (N, 2, 2, 1).  The wrist flip is
    ``(q4 + pi, -q5, q6 + pi)``.  Cosines and sines come from the geometry
    (ratios of lengths), not from trigonometric calls on the angles.
    """
    (q1, q2, q3), reach, on_axis = _arm(wrist, geometry, q_ref)
    c23, s23 = q2[1] * q3[1] - q2[2] * q3[2], q2[2] * q3[1] + q2[1] * q3[2]
    (q4, q5, q6), wrist_singular = _wrist(r6, q1[1:], (c23, s23), geometry, q_ref)
    turn, sign = np.array([0.0, np.pi]), np.array([1.0, -1.0])                  # along the wrist axis
    joints = [tuple(v[:, :, None, None] for v in q1), tuple(v[..., None] for v in q2),
              tuple(v[..., None] for v in q3),
              (q4[0][..., None] + turn, q4[1][..., None] * sign, q4[2][..., None] * sign),
              (q5[0][..., None] * sign, q5[1][..., None], q5[2][..., None] * sign),
              (q6[0][..., None] + turn, q6[1][..., None] * sign, q6[2][..., None] * sign)]
    return joints, reach[:, :, None, None], (on_axis[:, None, None] | wrist_singular)[..., None]


def _spread(values: np.ndarray) -> np.ndarray:
    """Values on the branch grid (N, S, E, W), each axis of size 1 or 2, as (N, 8) by branch code."""
    return np.broadcast_to(values, values.shape[:1] + (2, 2, 2)).reshape(values.shape[0], 8)


def _at(values: np.ndarray, codes) -> np.ndarray:
    """Values (M, S, E, W) of branch ``codes`` (an int or (M,) ints) at each of the M waypoints, shape (M,)."""
    codes = np.asarray(codes)
    index = [(codes >> 2) & 1, (codes >> 1) & 1, codes & 1]
    index = tuple(i if size == 2 else 0 for i, size in zip(index, values.shape[1:]))
    if codes.ndim == 0:
        return values[(slice(None),) + tuple(int(i) for i in index)]          # one branch: a view
    return values[(np.arange(values.shape[0]),) + index]


def _limits(dh_table):
    """(lower, upper, multi_turn): limits (6,) rad and which joints span a full turn or more."""
    lower, upper = dh_table.lower, dh_table.upper
    return lower, upper, (upper - lower) >= _TWO_PI


def _representative(q, lower, upper):
    """The value of ``q + 2 pi k`` at or just above ``lower``, and whether it is within the limits (single-turn joint)."""
    turns = (q - lower) / _TWO_PI
    rep = lower + _TWO_PI * (turns - np.floor(turns))                 # lower + (q - lower) mod 2 pi
    rep = np.where(rep > upper + _LIMIT_SLACK, rep - _TWO_PI, rep)    # a value a rounding error below lower
    ok = (rep >= lower - _LIMIT_SLACK) & (rep <= upper + _LIMIT_SLACK)
    return np.where(ok, np.clip(rep, lower, upper), rep), ok


def _distance(joints, reference, rows) -> np.ndarray:
    """Squared joint-space distance (len(rows), 8) from ``reference`` to every branch at waypoints ``rows``.

    Single-turn joints contribute dq²; multi-turn joints the chordal
    ``|(cos, sin) - (cos, sin)_ref|² = 2 - 2 cos(dq)`` (dq² to fourth order,
    and no unwrapping needed).  ``reference`` holds per joint an angle, or a
    (cos, sin) pair, each a scalar or shaped (len(rows), 1, 1, 1).
    """
    total = 0.0
    for (q, cos, sin, multi), ref in zip(joints, reference):
        total = total + ((cos[rows] - ref[0]) ** 2 + (sin[rows] - ref[1]) ** 2 if multi else (q[rows] - ref) ** 2)
    return _spread(total)


def _reference(joints, code, rows, q=None):
    """The ``reference`` of :func:`_distance` for branch ``code`` at waypoints ``rows``, or for a configuration ``q``."""
    if q is not None:
        return [(np.cos(q[j]), np.sin(q[j])) if multi else q[j] for j, (_, _, _, multi) in enumerate(joints)]
    column = lambda values: _at(values[rows], code)[:, None, None, None]       # noqa: E731
    return [(column(cos), column(sin)) if multi else column(q) for q, cos, sin, multi in joints]


def _choose_branches(joints, valid, q_prev):
    """Greedy nearest-previous branch of each waypoint, shape (M,), in the metric of :func:`_distance`.

    Waypoint 0 takes the valid branch nearest ``q_prev``.  When every
    waypoint's nearest valid branch to the previous one's is the same branch
    (a path on one branch, checked with (M-1, 8) distances) that is the
    answer.  Otherwise ``step[k, b]``, the branch chosen at waypoint k when
    waypoint k-1 took branch b, is computed for all 8 x 8 pairs, and the
    branch at k is ``step[k] o ... o step[1] (c0)``, the maps composed by a
    parallel prefix scan in ceil(log2 M) rounds of gathers.
    """
    m = valid.shape[0]
    c0 = int(np.argmin(np.where(valid[0], _distance(joints, _reference(joints, None, None, q_prev), slice(0, 1))[0],
                                np.inf)))
    if m == 1:
        return np.array([c0])
    near = _distance(joints, _reference(joints, c0, slice(None, -1)), slice(1, None))
    if np.all(np.argmin(np.where(valid[1:], near, np.inf), axis=1) == c0):
        return np.full(m, c0)
    # |a - b|² = |a|² + |b|² - 2 a.b over an embedding f (M, k, 8); |a|² is constant along an argmin row.
    f = np.stack([_spread(part) for q, cos, sin, multi in joints for part in ((cos, sin) if multi else (q,))], axis=1)
    norms = np.einsum("mkb,mkb->mb", f, f)
    cost = norms[1:, None, :] - 2.0 * np.matmul(np.swapaxes(f[:-1], 1, 2), f[1:])   # (M-1, 8 from, 8 to)
    maps = np.empty((m, 8), dtype=np.intp)
    maps[0] = np.arange(8)
    maps[1:] = np.argmin(np.where(valid[1:, None, :], cost, np.inf), axis=2)
    shift = 1
    while shift < m:
        maps[shift:] = np.take_along_axis(maps[shift:], maps[:-shift], axis=1)   # right side is built first
        shift *= 2
    return maps[:, c0]


def _unwrap_into_limits(q, q_prev, lower, upper, multi_turn):
    """Make multi-turn joints continuous from ``q_prev``, then move any value beyond a limit by 2 pi into it.

    Returns (q (M, 6), wrapped (M,) bool).
    """
    q = q.copy()
    turns = np.flatnonzero(multi_turn)
    if turns.size == 0:
        return q, np.zeros(q.shape[0], dtype=bool)
    steps = _wrap(np.diff(np.vstack([q_prev[turns], q[:, turns]]), axis=0))
    path = q_prev[turns] + np.cumsum(steps, axis=0)
    lo, hi = lower[turns], upper[turns]
    fixed = np.where(path > hi + _LIMIT_SLACK, hi - np.mod(hi - path, _TWO_PI), path)
    fixed = np.where(fixed < lo - _LIMIT_SLACK, lo + np.mod(fixed - lo, _TWO_PI), fixed)
    fixed = np.clip(fixed, lo, hi)                 # a rounding error beyond a limit is the limit
    q[:, turns] = fixed
    return q, np.any(np.abs(fixed - path) > 1.0, axis=1)


def _residuals(dh_table, tool, q, positions, rotations):
    """Position (m) and orientation (rad) error of the forward kinematics of ``q`` with ``tool``."""
    reached_rotation, reached_position = tip_poses(dh_table, q, tool)
    position = np.sqrt(np.einsum("ni,ni->n", reached_position - positions, reached_position - positions))
    # 2 arcsin(|R_a - R_b|_F / sqrt 8) is the rotation angle, accurate near zero (arccos of the trace is not).
    gap = (reached_rotation - rotations).reshape(len(q), 9)
    return position, 2.0 * np.arcsin(np.minimum(np.sqrt(np.einsum("ni,ni->n", gap, gap) / 8.0), 1.0))


def _all_branches(positions, rotations, q_prev, tool, dh_table, geometry):
    """Every branch of every waypoint on the grid of :func:`_candidates`.

    Returns ``joints`` (per joint: ``(q, cos, sin, multi_turn)``, q in rad
    with single-turn joints at their in-limit representative; cos and sin
    only for multi-turn joints), ``reach`` and ``valid`` (reach and within
    the limits), each (N, 8), and ``singular`` (N, 8).
    """
    lower, upper, multi_turn = _limits(dh_table)
    r6 = rotations @ tool[:3, :3].T
    wrist = positions - np.einsum("nij,j->ni", r6, tool[:3, 3])
    candidates, reach, singular = _candidates(wrist, r6, geometry, q_prev)
    joints, valid = [], reach
    for j, ((theta, cos, sin), offset) in enumerate(zip(candidates, geometry["offset"])):
        q = theta - offset if offset else theta
        if multi_turn[j]:
            if offset:                                               # (cos, sin) of q = theta - offset
                co, so = np.cos(offset), np.sin(offset)
                cos, sin = cos * co + sin * so, sin * co - cos * so
            joints.append((q, cos, sin, True))
        else:
            q, ok = _representative(q, lower[j], upper[j])
            valid = valid & ok
            joints.append((q, None, None, False))
    return joints, _spread(reach), _spread(valid), _spread(singular)


def kr210_ik(positions, rotations, q_prev=None, *, tool=None, dh_table: DHTable = KR210,
             check: bool = True) -> KR210IKResult:
    """Closed-form inverse kinematics of the KR210 along a path of full-pose waypoints.

    Parameters
    ----------
    positions : array_like, shape (N, 3) or (3,)
        End-effector positions, m, in the robot's base frame.
    rotations : array_like, shape (N, 3, 3) or (3, 3)
        End-effector orientations (rotation matrices, columns the frame's
        axes in the base frame).  For poses ``T`` of shape (N, 4, 4) pass
        ``T[:, :3, 3], T[:, :3, :3]``.
    q_prev : array_like, shape (6,), optional
        Configuration, rad, the first waypoint's branch is chosen nearest to
        (e.g. where the robot is now).  Default: zeros (the home pose).
    tool : array_like, shape (4, 4), optional
        Transform from the last joint frame to the end-effector frame.
        Default: ``dh_table.tool`` (the KR210's gripper, 0.303 m along z).
    dh_table : DHTable, optional
        A chain with the KR210's structure (its twists and a spherical
        wrist; lengths, offsets and limits may differ).  Default
        :data:`~cpnet_lab.arm.arms.KR210`.
    check : bool, optional
        Compute ``position_error`` / ``orientation_error`` by forward
        kinematics (NaN when False).

    Returns
    -------
    KR210IKResult
        ``q`` (N, 6) rad within the joint limits (NaN rows where not
        reachable), ``reachable`` (N,), ``status`` (N,), ``branch`` (N,),
        ``n_solutions``, ``singular``, ``wrapped`` (N,), ``position_error``
        (N,) m and ``orientation_error`` (N,) rad.  Unreachable and
        out-of-limits waypoints are reported there, never raised.

    Raises
    ------
    KinematicsError
        Wrong shapes, strings, NaN/inf (the message names the input and the
        waypoints), rotations that are not rotation matrices, ``q_prev`` not
        six finite angles, or a table that is not of the KR210's type.

    Notes
    -----
    "Nearest" is the squared joint-space distance, with single-turn joints
    (q2, q3, q5) as angles and multi-turn joints (q1, q4, q6: ranges of a
    turn or more) by the chordal ``2 - 2 cos(dq)`` (dq² to fourth order).
    At the wrist singularity (q5 = 0) only q4 + q6 is determined and q4 is
    held from the previous waypoint; with the wrist centre on the q1 axis,
    q1 is held.  Multi-turn joints move continuously along the path and
    jump by 2 pi only where they would leave their limits (``wrapped``).

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210, forward_kinematics, kr210_ik
    >>> q = np.array([[0.3, 0.2, -0.4, 0.5, 0.8, -0.6], [0.32, 0.21, -0.41, 0.52, 0.79, -0.58]])
    >>> pose = forward_kinematics(KR210, q).end_effector
    >>> result = kr210_ik(pose[:, :3, 3], pose[:, :3, :3], q_prev=q[0])
    >>> bool(np.allclose(result.q, q)), result.status.tolist(), result.branch_names.tolist()
    (True, ['ok', 'ok'], ['front/up/noflip', 'front/up/noflip'])
    >>> bool(result.position_error.max() < 1e-12)
    True
    >>> kr210_ik([10.0, 0.0, 1.0], np.eye(3)).status.tolist()
    ['unreachable']
    """
    if not isinstance(check, (bool, np.bool_)):
        raise KinematicsError(f"kr210_ik: check must be True or False, got {check!r}")
    geometry = _check_table(dh_table)
    positions, rotations, q_prev, tool = _check_inputs(positions, rotations, q_prev, tool, dh_table)
    n = positions.shape[0]
    joints, reach, valid, singular = _all_branches(positions, rotations, q_prev, tool, dh_table, geometry)
    n_solutions = valid.sum(axis=1)
    rows = np.flatnonzero(n_solutions > 0)
    q, branch, wrapped = np.full((n, 6), np.nan), np.full(n, -1), np.zeros(n, dtype=bool)
    position_error, orientation_error = np.full(n, np.nan), np.full(n, np.nan)
    if rows.size:
        rows = slice(None) if rows.size == n else rows          # every waypoint solved: views, not copies
        q[rows], branch[rows], wrapped[rows] = _follow_path(joints, valid[rows], rows, q_prev, dh_table)
        if check:
            position_error[rows], orientation_error[rows] = _residuals(dh_table, tool, q[rows], positions[rows],
                                                                       rotations[rows])
    return KR210IKResult(
        q=q, reachable=n_solutions > 0,
        status=np.where(n_solutions > 0, "ok", np.where(reach.any(axis=1), "out_of_limits", "unreachable")),
        branch=branch, n_solutions=n_solutions,
        singular=singular[np.arange(n), np.maximum(branch, 0)] & (branch >= 0), wrapped=wrapped,
        position_error=position_error, orientation_error=orientation_error)


def _follow_path(joints, valid, rows, q_prev, dh_table):
    """Configurations (M, 6), branch codes (M,) and wrap flags (M,) of the solvable waypoints ``rows``."""
    lower, upper, multi_turn = _limits(dh_table)
    solved = [(values[rows], None if c is None else c[rows], None if v is None else v[rows], multi)
              for values, c, v, multi in joints]
    chosen = _choose_branches(solved, valid, q_prev)
    picked = np.stack([_at(values, chosen) for values, _, _, _ in solved], axis=1)
    q, wrapped = _unwrap_into_limits(picked, q_prev, lower, upper, multi_turn)
    return q, chosen, wrapped


def kr210_ik_branches(positions, rotations, *, tool=None, dh_table: DHTable = KR210) -> tuple:
    """Every closed-form solution of each pose: the eight branches side by side.

    Parameters
    ----------
    positions, rotations, tool, dh_table
        As :func:`kr210_ik`.

    Returns
    -------
    q : numpy.ndarray, shape (N, 8, 6)
        Joint angles of branch code b (see :data:`BRANCH_NAMES`), rad;
        multi-turn joints at the representative nearest zero within the
        limits.  NaN where the branch does not reach the pose.
    reach : numpy.ndarray of bool, shape (N, 8)
        The branch reaches the pose (the wrist centre is within reach).
    within_limits : numpy.ndarray of bool, shape (N, 8)
        The branch reaches the pose with every joint within its limits.

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210, forward_kinematics, kr210_ik_branches
    >>> pose = forward_kinematics(KR210, [0.3, 0.2, -0.4, 0.5, 0.8, -0.6]).end_effector
    >>> q, reach, ok = kr210_ik_branches(pose[:3, 3], pose[:3, :3])
    >>> q.shape, int(ok.sum())
    ((1, 8, 6), 2)
    >>> bool(np.abs(forward_kinematics(KR210, q[0][ok[0]]).end_effector - pose).max() < 1e-12)
    True
    """
    geometry = _check_table(dh_table)
    positions, rotations, q_prev, tool = _check_inputs(positions, rotations, None, tool, dh_table)
    lower, upper, multi_turn = _limits(dh_table)
    joints, reach, valid, _ = _all_branches(positions, rotations, q_prev, tool, dh_table, geometry)
    q = np.stack([_spread(values) for values, _, _, _ in joints], axis=-1)
    turns = q[..., multi_turn]
    wrapped = _wrap(turns)
    lo, hi = lower[multi_turn], upper[multi_turn]
    wrapped = np.where(wrapped > hi, wrapped - _TWO_PI, np.where(wrapped < lo, wrapped + _TWO_PI, wrapped))
    q[..., multi_turn] = wrapped
    q[~reach] = np.nan
    return q, reach, valid


def solve_ik_kr210(dh_table: DHTable, targets, q0=None, *, tol: float = 1e-9) -> IKResult:
    """:func:`kr210_ik` with the call and result of :func:`~cpnet_lab.arm.solve_ik`.

    A drop-in path solver for replays that take ``solver(dh_table, targets, q0=...)``.

    Parameters
    ----------
    dh_table : DHTable
        The KR210 table (or a table with the same spherical-wrist geometry).
    targets : array_like, shape (N, 4, 4) or (4, 4)
        End-effector poses in the base frame, m.
    q0 : array_like, shape (6,), optional
        Configuration the first waypoint's branch is chosen nearest to, rad.
    tol : float, optional
        Position error, m, below which a waypoint counts as converged.

    Returns
    -------
    IKResult
        ``iterations`` is 0 and ``restarted`` False for every waypoint.

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210, forward_kinematics
    >>> pose = forward_kinematics(KR210, np.array([0.1, 0.2, -0.1, 0.3, 0.4, 0.5]))
    >>> result = solve_ik_kr210(KR210, pose.end_effector[None])
    >>> bool(result.all_converged), bool(result.position_error.max() < 1e-9)
    (True, True)
    """
    poses = np.asarray(targets, dtype=float) if not isinstance(targets, DHTable) else None
    if poses is None or poses.shape[-2:] != (4, 4) or poses.ndim not in (2, 3):
        raise KinematicsError("solve_ik_kr210 needs full poses of shape (N, 4, 4) or (4, 4), got "
                              f"{getattr(poses, 'shape', type(targets).__name__)}")
    poses = poses.reshape(-1, 4, 4)
    result = kr210_ik(poses[:, :3, 3], poses[:, :3, :3], q_prev=q0, dh_table=dh_table)
    position_error = np.where(result.reachable, result.position_error, np.inf)
    q = np.where(result.reachable[:, None], result.q, np.nan)
    n = len(poses)
    return IKResult(q=q, converged=result.reachable & (position_error <= tol), position_error=position_error,
                    orientation_error=np.where(result.reachable, result.orientation_error, np.inf),
                    iterations=np.zeros(n, dtype=int), restarted=np.zeros(n, dtype=bool),
                    frame=dh_table.end_effector)
