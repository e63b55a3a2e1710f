"""Whether the human arm can reach the wrist positions of a planned reach.

:func:`arm_reachable` is the generator's reachability check: the geometric shell around the
shoulder, then position IK within the joint limits of :data:`cpnet_lab.arm.HUMAN_ARM`.  The wrist
position depends on the first three joints only (shoulder flexion q1, humeral rotation q2, elbow
flexion q3: the forearm rotation q4 turns about the forearm itself, q5 and q6 sit at the wrist), and
for those three the position IK has a closed form (:func:`wrist_joint_angles`).  A position with
a closed-form solution inside the limits is reachable at once; only if some position has none
is the numerical IK (:func:`cpnet_lab.arm.solve_ik`) run, on all of them, as the check's
definition (tested: on a grid of targets every closed-form witness is one the numerical IK
reaches too).

Examples
--------
>>> import numpy as np
>>> from cpnet_lab.arm import HUMAN_ARM, forward_kinematics
>>> q = np.array([0.8, -0.3, 1.1, 0.0, 0.0, 0.0])
>>> wrist = forward_kinematics(HUMAN_ARM, q).position
>>> angles, inside = wrist_joint_angles(wrist[None])
>>> bool(inside[0]), np.round(angles[0], 6).tolist()
(True, [0.8, -0.3, 1.1])
"""

from __future__ import annotations

import numpy as np

from cpnet_lab import arm
from cpnet_lab.errors import InputError
from cpnet_lab.synthetic.sensor import _arm_lengths

__all__ = ["wrist_joint_angles", "arm_reachable"]


def wrist_joint_angles(wrist):
    """Closed-form position IK of :data:`~cpnet_lab.arm.HUMAN_ARM`'s wrist: q1, q2, q3 and whether they lie in the limits.

    With the joints' D–H frames the wrist is, for upper arm ``L_u`` and forearm ``L_f``,
    ``(u_x c1 - u_y s1, -u_z, u_x s1 + u_y c1)`` with
    ``u = (L_f s3 c2, -(L_u + L_f c3), L_f s3 s2)``: the elbow flexion q3 follows from the distance
    (law of cosines, q3 in [0, pi]), the humeral rotation q2 from the lateral coordinate (the
    branch with cos q2 >= 0, the one the limits -70..90 degrees allow), the flexion q1 from the
    angle in the sagittal plane (taken into [lower, lower + 2 pi)).  At q3 = 0 (the straight arm)
    q2 is free and taken as 0.

    Parameters
    ----------
    wrist : numpy.ndarray, shape (n, 3)
        Wrist positions in the shoulder frame (x forward, y left, z up), m.

    Returns
    -------
    angles : numpy.ndarray, shape (n, 3)
        q1, q2, q3, rad (NaN where the distance or the lateral coordinate is out of range).
    inside : numpy.ndarray of bool, shape (n,)
        Whether the angles reproduce the position (to 1e-9 m) within the joints' limits.

    Examples
    --------
    >>> from cpnet_lab.synthetic.sensor import rest_wrist
    >>> down = rest_wrist()                                  # D0: the arm hanging straight down
    >>> angles, inside = wrist_joint_angles(np.stack([down, -down, down[[1, 2, 0]]]))
    >>> inside.tolist()                       # down (q = 0), straight up (q1 = 180 deg), out to the right
    [True, True, False]
    >>> np.degrees(angles[:2]).round(6).tolist()
    [[0.0, 0.0, 0.0], [180.0, 0.0, 0.0]]
    """
    upper, fore = _arm_lengths()
    joints = arm.HUMAN_ARM.joints
    x, y, z = wrist[:, 0], wrist[:, 1], wrist[:, 2]
    squared = x * x + y * y + z * z
    with np.errstate(invalid="ignore", divide="ignore"):
        q3 = np.arccos(np.clip((squared - upper * upper - fore * fore) / (2 * upper * fore), -1.0, 1.0))
        reach = fore * np.sin(q3)
        s2 = np.where(reach > 1e-12, -y / np.where(reach > 1e-12, reach, 1.0), 0.0)
        q2 = np.arcsin(np.where(np.abs(s2) <= 1.0, s2, np.nan))
        ux, uy = reach * np.cos(q2), -(upper + fore * np.cos(q3))
        q1 = np.arctan2(z, x) - np.arctan2(uy, ux)
    lower = float(joints[0].lower)
    q1 = lower + np.mod(q1 - lower, 2 * np.pi)
    angles = np.stack([q1, q2, q3], axis=1)
    c1, s1, c2, s2, c3, s3 = np.cos(q1), np.sin(q1), np.cos(q2), np.sin(q2), np.cos(q3), np.sin(q3)
    ux, uy, uz = fore * s3 * c2, -(upper + fore * c3), fore * s3 * s2
    again = np.stack([ux * c1 - uy * s1, -uz, ux * s1 + uy * c1], axis=1)
    with np.errstate(invalid="ignore"):
        inside = np.all(np.isfinite(angles), axis=1) & (np.linalg.norm(again - wrist, axis=1) <= 1e-9)
        for k in range(3):
            inside &= (angles[:, k] >= float(joints[k].lower)) & (angles[:, k] <= float(joints[k].upper))
    return angles, inside


def arm_reachable(wrist, use_ik: bool = True, tolerance: float = 1e-6,
                  ik_residual: float = 1e-3) -> np.ndarray:
    """Which wrist positions the human arm can reach.

    Geometric test: the distance from the shoulder must lie in the shell from
    the inner radius (set by the elbow-flexion limit of
    :data:`~cpnet_lab.arm.HUMAN_ARM`) to ``L_u + L_f``, each bound
    widened by ``tolerance``; with ``use_ik`` also position IK
    (:func:`cpnet_lab.arm.solve_ik`, from q = 0, within all joint limits)
    must converge or leave a position residual of at most ``ik_residual``; a position whose
    closed-form IK (:func:`wrist_joint_angles`) lies within the limits needs no numerical IK, which
    runs only if some position in the shell has none (and then decides for all of them).

    Parameters
    ----------
    wrist : array_like, shape (n, 3) or (3,)
        Wrist positions in the shoulder frame (x forward, y left, z up), metres.
    use_ik : bool, optional
        Also require position IK within the joint limits (default True).
    tolerance : float, optional
        Slack on both radii of the geometric shell, metres (default 1e-6 m = 1 µm:
        only rounding; D0, the fully stretched arm, lies exactly on the outer radius).
    ik_residual : float, optional
        Largest accepted IK position error when the solver stops short, metres
        (default 1e-3 m = 1 mm: damped least squares can stall a fraction of a
        millimetre short near full extension; far below the Kinect's error).

    Returns
    -------
    numpy.ndarray, shape (n,), bool
        True where the position is reachable.

    Raises
    ------
    InputError
        ``wrist`` is not of shape (n, 3) or (3,), or holds NaN/inf.

    Examples
    --------
    >>> from cpnet_lab.synthetic.sensor import rest_wrist
    >>> arm_reachable(np.stack([rest_wrist(), 0.6 * rest_wrist(), 2 * rest_wrist()])).tolist()
    [True, True, False]
    """
    given = np.asarray(wrist, dtype=float)
    if given.ndim not in (1, 2) or given.shape[-1] != 3 or not np.all(np.isfinite(given)):
        raise InputError(f"wrist must be finite positions of shape (n, 3) or (3,) in metres, got shape "
                         f"{given.shape}")
    wrist = given.reshape(-1, 3)
    upper, fore = _arm_lengths()
    elbow = arm.HUMAN_ARM.joints[2]
    inner_angle = np.pi - float(elbow.upper)  # largest flexion leaves this angle between the segments
    inner = np.sqrt(upper ** 2 + fore ** 2 - 2 * upper * fore * np.cos(inner_angle))
    distance = np.linalg.norm(wrist, axis=1)
    ok = (distance <= upper + fore + tolerance) & (distance >= inner - tolerance)
    if use_ik and ok.any() and not wrist_joint_angles(wrist[ok])[1].all():
        result = arm.solve_ik(arm.HUMAN_ARM, wrist, q0=np.zeros(arm.HUMAN_ARM.nq),
                                     tol=1e-4, seed=0)
        # near full extension (D0 itself is a singular, fully stretched pose) damped least squares
        # can stall a fraction of a millimetre short; ik_residual (1 mm) is far below the Kinect's error
        ok &= np.asarray(result.converged, dtype=bool) | (np.asarray(result.position_error) <= ik_residual)
    return ok


