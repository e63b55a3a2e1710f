"""Damped-least-squares inverse kinematics along a path of waypoints, for any D–H chain.

:func:`solve_ik` iterates on Pinocchio, :func:`solve_ik_numpy` the same
iteration in plain NumPy on :func:`~cpnet_lab.arm.dh.forward_kinematics` (an
independent cross-check and the benchmark baseline).  Both report, per
waypoint, whether it was reached (:class:`IKResult`); nothing loops forever.
For the KR210 the closed form :func:`~cpnet_lab.arm.closed_form.kr210_ik` is
exact and much faster; these solvers stay the general ones (the human arm,
any table) and can refine its answer.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from cpnet_lab.arm.dh import DHTable, _has_bool, forward_kinematics, geometric_jacobian
from cpnet_lab.arm.model import build_model
from cpnet_lab._checks import as_float_array
from cpnet_lab.errors import JointLimitError, KinematicsError
from cpnet_lab.rng import make_rng

__all__ = ["IKResult", "solve_ik", "solve_ik_numpy"]


_WARM_STARTS = ("extrapolate", "previous", "none")


@dataclass(frozen=True)
class IKResult:
    """Per-waypoint result of :func:`solve_ik` / :func:`solve_ik_numpy`.

    Attributes
    ----------
    q : numpy.ndarray, shape (N, nq)
        Joint angles, rad, within the joint limits; for a waypoint that did
        not converge, the best configuration found.
    converged : numpy.ndarray of bool, shape (N,)
        Whether the waypoint was reached within the tolerances.  A False entry
        marks an unreachable (or not found) waypoint; nothing is raised.
    position_error : numpy.ndarray, shape (N,)
        Distance between the reached and the target position, m.
    orientation_error : numpy.ndarray, shape (N,)
        Angle of the rotation between reached and target orientation, rad;
        NaN for position-only targets.
    iterations : numpy.ndarray of int, shape (N,)
        Newton (DLS) iterations spent on the waypoint, all attempts included.
    restarted : numpy.ndarray of bool, shape (N,)
        Whether the waypoint needed a random restart (its warm start failed);
        the configuration may then jump to another IK branch.
    frame : str
        Name of the frame that was driven to the targets.
    """

    q: np.ndarray
    converged: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    iterations: np.ndarray
    restarted: np.ndarray
    frame: str

    @property
    def n(self) -> int:
        """Number of waypoints."""
        return int(self.q.shape[0])

    @property
    def all_converged(self) -> bool:
        """True when every waypoint converged."""
        return bool(np.all(self.converged))

    @property
    def unreachable(self) -> np.ndarray:
        """Indices of the waypoints that did not converge, shape (k,)."""
        return np.flatnonzero(~self.converged)

    def summary(self) -> dict:
        """Counts and worst errors: ``n``, ``converged``, ``max_position_error`` (m),
        ``max_orientation_error`` (rad, NaN if position-only), ``mean_iterations``."""
        ok = self.converged
        return {
            "n": self.n,
            "converged": int(ok.sum()),
            "max_position_error": float(self.position_error.max()) if self.n else 0.0,
            "max_orientation_error": (float(np.nanmax(self.orientation_error))
                                      if self.n and not np.all(np.isnan(self.orientation_error)) else float("nan")),
            "mean_iterations": float(self.iterations.mean()) if self.n else 0.0,
        }


def _as_model_and_frame(model, frame):
    """Resolve ``model`` (pinocchio.Model or DHTable) and ``frame`` (name, id or None)."""
    import pinocchio as pin

    if isinstance(model, DHTable):
        if frame is None:
            frame = model.end_effector
        model = build_model(model)
    elif not isinstance(model, pin.Model):
        raise KinematicsError(f"solve_ik needs a pinocchio.Model or a DHTable, got {type(model).__name__}")
    if frame is None:
        ops = [i for i, f in enumerate(model.frames) if f.type == pin.FrameType.OP_FRAME]
        if not ops:
            raise KinematicsError(f"model {model.name!r} has no operational frame; pass frame= (name or id)")
        frame_id = ops[-1]
    elif isinstance(frame, str):
        if not model.existFrame(frame):
            raise KinematicsError(f"model {model.name!r} has no frame named {frame!r}")
        frame_id = model.getFrameId(frame)
    elif isinstance(frame, (int, np.integer)) and not isinstance(frame, bool):
        if not 0 <= int(frame) < model.nframes:
            raise KinematicsError(f"frame id {frame} is out of range for model {model.name!r} "
                                  f"({model.nframes} frames)")
        frame_id = int(frame)
    else:
        raise KinematicsError(f"frame must be a frame name, a frame id or None, got {frame!r}")
    for j in range(1, model.njoints):
        if model.joints[j].nq != 1 or model.joints[j].nv != 1:
            raise KinematicsError(f"solve_ik handles 1-DOF joints only; joint {model.names[j]!r} "
                                  f"of {model.name!r} has nq={model.joints[j].nq}")
    return model, frame_id


def _parse_targets(targets):
    """Return (array, full_pose): (N, 3) positions or (N, 4, 4) poses, validated and copied."""
    import pinocchio as pin

    if isinstance(targets, pin.SE3):
        targets = [targets]
    if _has_bool(targets):
        raise KinematicsError("IK targets must be positions (m) or poses, not booleans")
    if isinstance(targets, (list, tuple)) and targets and all(isinstance(t, pin.SE3) for t in targets):
        array = np.array([t.homogeneous for t in targets], dtype=float)
    else:
        try:
            array = np.array(targets, dtype=float)  # a copy: the caller's targets are never touched
        except (TypeError, ValueError) as exc:
            raise KinematicsError(f"IK targets are not numeric ({exc})") from exc
    if array.shape == (3,) or array.shape == (4, 4):
        array = array[None]
    if array.ndim == 2 and array.shape[1] == 3:
        full_pose = False
    elif array.ndim == 3 and array.shape[1:] == (4, 4):
        full_pose = True
    else:
        raise KinematicsError(
            f"IK targets must be positions of shape (N, 3) or poses of shape (N, 4, 4) (or a list of "
            f"pinocchio.SE3), got shape {array.shape}")
    if array.shape[0] == 0:
        raise KinematicsError("IK targets are empty (N = 0 waypoints)")
    bad = ~np.all(np.isfinite(array.reshape(array.shape[0], -1)), axis=1)
    if np.any(bad):
        idx = np.flatnonzero(bad)
        raise KinematicsError(f"IK targets contain NaN or infinity at waypoint(s) {idx[:10].tolist()}"
                              + (" ..." if idx.size > 10 else ""))
    if full_pose:
        bottom = np.abs(array[:, 3, :] - np.array([0.0, 0.0, 0.0, 1.0])).max(axis=1)
        rot = array[:, :3, :3]
        ortho = np.abs(np.einsum("nji,njk->nik", rot, rot) - np.eye(3)).max(axis=(1, 2))
        det = np.linalg.det(rot)
        bad = (bottom > 1e-9) | (ortho > 1e-6) | (det < 0)
        if np.any(bad):
            raise KinematicsError(
                f"IK target pose(s) {np.flatnonzero(bad)[:10].tolist()} are not rigid transforms "
                "(bottom row must be [0, 0, 0, 1] and the 3x3 block a rotation matrix)")
    return array, full_pose


def _check_q0(q0, lower, upper, nq, name):
    if q0 is None:
        return None
    if _has_bool(q0):
        raise KinematicsError(f"q0 must be {nq} joint angles (rad), not booleans; got {q0!r}")
    q0 = as_float_array(q0, "q0", shape=(nq,), error=KinematicsError)
    if not np.all(np.isfinite(q0)):
        raise KinematicsError("q0 contains NaN or infinity")
    out = np.flatnonzero((q0 < lower - 1e-12) | (q0 > upper + 1e-12))
    if out.size:
        j = out[0]
        raise JointLimitError(f"q0[{j}] = {q0[j]:.6g} rad is outside the joint limits "
                              f"[{lower[j]:.6g}, {upper[j]:.6g}] rad of {name!r}")
    return q0


def _check_ik_options(max_iterations, tol, damping, max_step, restarts, warm_start):
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, (int, np.integer)) or max_iterations < 1:
        raise KinematicsError(f"max_iterations must be a positive integer, got {max_iterations!r}")
    for label, value in (("tol", tol), ("damping", damping), ("max_step", max_step)):
        if isinstance(value, (bool, np.bool_)) or not (
                isinstance(value, (int, float, np.floating, np.integer)) and np.isfinite(value) and value > 0):
            raise KinematicsError(f"{label} must be a positive finite number, got {value!r}")
    if isinstance(restarts, bool) or not isinstance(restarts, (int, np.integer)) or restarts < 0:
        raise KinematicsError(f"restarts must be a non-negative integer, got {restarts!r}")
    if warm_start not in _WARM_STARTS:
        raise KinematicsError(f"warm_start must be one of {_WARM_STARTS}, got {warm_start!r}")


def _default_q0(lower, upper):
    """Mid-range configuration (finite-limit joints), 0 for joints with infinite limits."""
    mid = np.where(np.isfinite(lower) & np.isfinite(upper), 0.5 * (lower + upper), 0.0)
    return np.clip(mid, lower, upper)


def _warm_guess(k, q, converged, warm_start, start, lower, upper):
    if k == 0 or warm_start == "none":
        return start.copy()
    if warm_start == "extrapolate" and k >= 2 and converged[k - 1] and converged[k - 2]:
        return np.clip(2.0 * q[k - 1] - q[k - 2], lower, upper)
    return q[k - 1].copy()


def _run_path(targets, full_pose, q0, lower, upper, attempt, max_iterations, restarts, warm_start, seed):
    """Shared waypoint loop: warm start, attempt, random restarts; returns the arrays of IKResult."""
    n, nq = targets.shape[0], lower.size
    q = np.empty((n, nq))
    converged = np.zeros(n, dtype=bool)
    pos_err = np.empty(n)
    rot_err = np.full(n, np.nan)
    iterations = np.zeros(n, dtype=int)
    restarted = np.zeros(n, dtype=bool)
    start = _default_q0(lower, upper) if q0 is None else q0
    rng = None
    for k in range(n):
        guess = _warm_guess(k, q, converged, warm_start, start, lower, upper)
        qk, ok, ep, er, it = attempt(k, guess, max_iterations)
        total = it
        tries = 0
        while not ok and tries < restarts:
            if rng is None:
                rng = make_rng(seed)
            lo = np.where(np.isfinite(lower), lower, -np.pi)
            hi = np.where(np.isfinite(upper), upper, np.pi)
            q_try, ok_try, ep_try, er_try, it_try = attempt(k, rng.uniform(lo, hi), max_iterations)
            total += it_try
            tries += 1
            restarted[k] = True
            if ok_try or ep_try < ep:
                qk, ok, ep, er = q_try, ok_try, ep_try, er_try
        q[k], converged[k], pos_err[k], iterations[k] = qk, ok, ep, total
        if full_pose:
            rot_err[k] = er
    return q, converged, pos_err, rot_err, iterations, restarted


def _iterate(q, cap, evaluate, jacobian, step):
    """Newton iterations of one waypoint from ``q``: (q, converged, position error, rotation error, iterations).

    ``evaluate(q)`` gives ``(error vector, position error m, rotation error
    rad or NaN, converged)``, ``jacobian(q)`` the matching Jacobian and
    ``step(q, jac, err)`` the next configuration (None when stalled).  At most
    ``cap`` steps; without convergence the best configuration seen is
    returned.
    """
    q = q.copy()
    best = None
    for it in range(cap + 1):
        err, e_pos, e_rot, ok = evaluate(q)
        score = e_pos + (0.0 if np.isnan(e_rot) else e_rot)
        if best is None or score < best[3]:
            best = (q.copy(), e_pos, e_rot, score)
        if ok or it == cap:
            break
        q_next = step(q, jacobian(q), err)
        if q_next is None:
            break
        q = q_next
    if ok:
        return q, True, e_pos, e_rot, it
    return best[0], False, best[1], best[2], it


def _damped_step(q, jac, err, damping_eye, max_step, lower, upper, solve):
    """One damped-least-squares step ``J^T (J J^T + lambda I)^{-1} e``, ``lambda = damping + e.e / 2``.

    The step is scaled so no joint moves more than ``max_step`` rad and
    projected onto the joint limits.  Returns the next configuration, or
    None when it does not move (stalled at a limit or a local minimum).
    """
    lam = damping_eye + (0.5 * float(err @ err)) * np.eye(len(err))
    dq = jac.T @ solve(jac @ jac.T + lam, err)
    biggest = float(np.abs(dq).max())
    if biggest > max_step:
        dq *= max_step / biggest
    q_next = np.clip(q + dq, lower, upper)
    return None if float(np.abs(q_next - q).max()) < 1e-15 else q_next


def solve_ik(model, targets, q0=None, *, frame=None, max_iterations: int = 100, tol: float = 1e-9,
             damping: float = 1e-6, max_step: float = 0.5, restarts: int = 3,
             warm_start: str = "extrapolate", seed=None) -> IKResult:
    """Inverse kinematics along a path of waypoints: damped least squares on Pinocchio.

    Each waypoint is solved by Newton steps ``dq = J^T (J J^T + lambda I)^{-1} e``
    with the Levenberg–Marquardt damping of Sugihara (2011),
    ``lambda = damping + e.e / 2`` (large far from the target, vanishing at
    it, so convergence stays quadratic and singular configurations are
    crossed with bounded steps).  For full poses the error is
    ``e = log6(oMf^{-1} oMtarget)`` (a twist in the frame's LOCAL frame) and
    ``J = Jlog6(...) J_LOCAL``; for positions ``e = p_target - p`` and ``J``
    is the translational part of the LOCAL_WORLD_ALIGNED frame Jacobian.
    Every step is limited to ``max_step`` rad per joint and projected onto
    the joint limits.  Waypoints are warm-started from the previous
    solution (linearly extrapolated by default), so a dense path needs
    one or two iterations per waypoint.  A waypoint that does not converge
    within ``max_iterations`` is retried from ``restarts`` random in-limit
    configurations (seeded) and, failing that, reported as not converged
    with the best configuration found — nothing loops forever or raises
    deep inside.

    Parameters
    ----------
    model : pinocchio.Model or DHTable
        A model from :func:`build_model`, or a D–H table (the model is built
        and its ``end_effector`` frame used).  Joints must be 1-DOF (revolute
        or prismatic, as every :func:`build_model` chain is).
    targets : array_like, shape (N, 3) or (N, 4, 4), or list of pinocchio.SE3
        Positions (m) — position-only IK — or homogeneous poses of the frame,
        in the base frame.  A single (3,) or (4, 4) target is one waypoint.
    q0 : array_like, shape (nq,), optional
        Initial configuration of the first waypoint, rad, within the limits.
        Default: the middle of the joint limits.
    frame : str or int, optional
        Frame driven to the targets.  Default: ``dh_table.end_effector`` for
        a DHTable, otherwise the last operational frame of the model (the
        end-effector frame :func:`build_model` adds).
    max_iterations : int, optional
        Iteration cap per attempt.
    tol : float, optional
        Convergence tolerance on the position error (m) and, for poses, on
        the rotation angle error (rad).
    damping : float, optional
        Minimum damping ``lambda`` (m² / rad²).
    max_step : float, optional
        Largest change of any joint in one iteration, rad.
    restarts : int, optional
        Random restarts of a waypoint whose warm-started solve failed.
    warm_start : {"extrapolate", "previous", "none"}, optional
        Initial guess of waypoint k: ``2 q[k-1] - q[k-2]`` (clipped to the
        limits; ``q[k-1]`` when fewer than two converged predecessors), the
        previous solution, or ``q0`` for every waypoint.
    seed : int or numpy.random.Generator, optional
        Seed of the restarts, see :func:`cpnet_lab.rng.make_rng`.

    Returns
    -------
    IKResult
        ``q`` (N, nq), ``converged`` (N,), ``position_error`` (N,) m,
        ``orientation_error`` (N,) rad, ``iterations`` (N,), ``restarted`` (N,).

    Raises
    ------
    KinematicsError
        Targets of the wrong shape, empty, with NaN/inf (the message lists the
        waypoints) or not rigid transforms; an unknown frame; bad options.
    JointLimitError
        ``q0`` outside the joint limits.

    Notes
    -----
    Damped least squares handles any chain of 1-DOF joints (the human arm,
    any D–H table) and reaches ``tol`` in one or two iterations per dense
    waypoint.  Joint limits are enforced by projection; joint speeds are not
    constrained here.  For the KR210, :func:`~cpnet_lab.arm.closed_form.kr210_ik`
    gives every branch exactly and much faster; its ``q`` is a good ``q0``
    when a waypoint must be refined here.

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210, build_model, forward_kinematics, solve_ik
    >>> q = np.array([[0.1, 0.2, -0.3, 0.4, 0.5, -0.6], [0.12, 0.21, -0.31, 0.41, 0.52, -0.6]])
    >>> poses = forward_kinematics(KR210, q).end_effector
    >>> result = solve_ik(build_model(KR210), poses, q0=q[0] + 0.01)
    >>> result.all_converged, bool(result.position_error.max() <= 1e-9)
    (True, True)
    """
    import pinocchio as pin
    import eigenpy

    model, frame_id = _as_model_and_frame(model, frame)
    targets, full_pose = _parse_targets(targets)
    _check_ik_options(max_iterations, tol, damping, max_step, restarts, warm_start)
    lower = np.array(model.lowerPositionLimit, dtype=float)
    upper = np.array(model.upperPositionLimit, dtype=float)
    q0 = _check_q0(q0, lower, upper, model.nq, model.name)
    data = model.createData()
    LOCAL, WORLD_ALIGNED = pin.ReferenceFrame.LOCAL, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    eye_m = np.eye(6 if full_pose else 3)
    poses = [pin.SE3(t[:3, :3].copy(), t[:3, 3].copy()) for t in targets] if full_pose else None

    step = functools.partial(_damped_step, damping_eye=damping * eye_m, max_step=max_step, lower=lower,
                             upper=upper, solve=lambda a, b: eigenpy.LLT(a).solve(b))

    def attempt(k, q, cap):
        state = {}

        def evaluate(q):
            pin.framesForwardKinematics(model, data, q)
            current = data.oMf[frame_id]
            if full_pose:
                state["i_m_d"] = i_m_d = current.actInv(poses[k])
                err = pin.log6(i_m_d).vector
                e_pos, e_rot = float(np.linalg.norm(i_m_d.translation)), float(np.linalg.norm(err[3:]))
                return err, e_pos, e_rot, e_pos <= tol and e_rot <= tol
            err = targets[k] - current.translation
            e_pos = float(np.sqrt(err @ err))
            return err, e_pos, float("nan"), e_pos <= tol

        def jacobian(q):
            if full_pose:
                return pin.Jlog6(state["i_m_d"].inverse()) @ pin.computeFrameJacobian(model, data, q, frame_id, LOCAL)
            return pin.computeFrameJacobian(model, data, q, frame_id, WORLD_ALIGNED)[:3]

        return _iterate(q, cap, evaluate, jacobian, step)

    arrays = _run_path(targets, full_pose, q0, lower, upper, attempt, int(max_iterations),
                       int(restarts), warm_start, seed)
    return IKResult(*arrays, frame=model.frames[frame_id].name)


def _rotation_log(rotation: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle, rad) of a 3x3 rotation matrix, valid up to and at pi."""
    cos_angle = np.clip(0.5 * (np.trace(rotation) - 1.0), -1.0, 1.0)
    angle = float(np.arccos(cos_angle))
    skew = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0],
                     rotation[1, 0] - rotation[0, 1]])
    if angle < 1e-6:
        return 0.5 * skew
    if np.pi - angle < 1e-6:
        axis = np.sqrt(np.maximum((np.diag(rotation) + 1.0) / 2.0, 0.0))
        k = int(np.argmax(axis))
        axis = rotation[:, k] + (np.eye(3)[:, k])
        axis /= np.linalg.norm(axis)
        return angle * axis
    return angle / (2.0 * np.sin(angle)) * skew



def solve_ik_numpy(dh_table: DHTable, targets, q0=None, *, max_iterations: int = 100, tol: float = 1e-9,
                   damping: float = 1e-6, max_step: float = 0.5, restarts: int = 3,
                   warm_start: str = "extrapolate", seed=None) -> IKResult:
    """The same damped-least-squares path IK as :func:`solve_ik`, in plain NumPy.

    Uses :func:`forward_kinematics` and :func:`geometric_jacobian` (base-frame
    Jacobian), a base-frame error ``[p_t - p; log(R_t R^T)]`` for poses and
    ``numpy.linalg.solve``.  It is the benchmark baseline and an
    independent check of :func:`solve_ik` (no Pinocchio involved).
    Parameters and result as :func:`solve_ik`, with a D–H table instead of a
    model; the frame is the table's end effector.

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210, forward_kinematics
    >>> q = np.array([[0.1, 0.2, -0.3, 0.4, 0.5, -0.6], [0.12, 0.21, -0.31, 0.41, 0.52, -0.6]])
    >>> targets = forward_kinematics(KR210, q).position                  # position-only IK
    >>> result = solve_ik_numpy(KR210, targets, q0=q[0] + 0.01)
    >>> result.q.shape, result.all_converged, bool(result.position_error.max() <= 1e-9)
    ((2, 6), True, True)
    """
    if not isinstance(dh_table, DHTable):
        raise KinematicsError(f"solve_ik_numpy needs a DHTable, got {type(dh_table).__name__}")
    targets, full_pose = _parse_targets(targets)
    _check_ik_options(max_iterations, tol, damping, max_step, restarts, warm_start)
    lower, upper = dh_table.lower, dh_table.upper
    q0 = _check_q0(q0, lower, upper, dh_table.nq, dh_table.name)
    eye_m = np.eye(6 if full_pose else 3)

    step = functools.partial(_damped_step, damping_eye=damping * eye_m, max_step=max_step, lower=lower,
                             upper=upper, solve=np.linalg.solve)

    def attempt(k, q, cap):
        target = targets[k]

        def evaluate(q):
            pose = forward_kinematics(dh_table, q).end_effector
            if full_pose:
                err = np.concatenate([target[:3, 3] - pose[:3, 3], _rotation_log(target[:3, :3] @ pose[:3, :3].T)])
                e_pos, e_rot = float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))
                return err, e_pos, e_rot, e_pos <= tol and e_rot <= tol
            err = target - pose[:3, 3]
            e_pos = float(np.linalg.norm(err))
            return err, e_pos, float("nan"), e_pos <= tol

        def jacobian(q):
            jac = geometric_jacobian(dh_table, q)
            return jac if full_pose else jac[:3]

        return _iterate(q, cap, evaluate, jacobian, step)

    arrays = _run_path(targets, full_pose, q0, lower, upper, attempt, int(max_iterations),
                       int(restarts), warm_start, seed)
    return IKResult(*arrays, frame=dh_table.end_effector)
