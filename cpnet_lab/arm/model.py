"""The D–H chains as Pinocchio models, built programmatically from their tables.

:func:`build_model` turns a :class:`~cpnet_lab.arm.dh.DHTable` into a
:class:`pinocchio.Model` (revolute-Z joints, limits, a named end-effector
frame), the engine of :func:`~cpnet_lab.arm.ik.solve_ik`;
:func:`pinocchio_agreement` checks it against the NumPy forward kinematics.
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.arm.dh import DHTable, forward_kinematics
from cpnet_lab.errors import KinematicsError
from cpnet_lab.rng import make_rng

__all__ = ["build_model", "end_effector_frame_id", "pinocchio_agreement"]


def build_model(dh_table: DHTable):
    """Build a :class:`pinocchio.Model` of the chain, programmatically from its D–H table.

    Each joint becomes a revolute-Z joint whose placement in its parent joint
    frame is ``Rot_x(alpha_prev) Trans_x(a_prev) Rot_z(theta_offset) Trans_z(d)``
    (rotation and translation along z commute, so the joint frame after
    rotating by q equals D–H frame i).  Joint position and velocity limits
    are copied from the table; a frame named ``dh_table.end_effector`` is
    attached to the last joint with the tool transform.  Bodies carry a
    nominal unit-free inertia (the series uses kinematics only).

    Parameters
    ----------
    dh_table : DHTable
        The chain.

    Returns
    -------
    pinocchio.Model
        ``model.nq == dh_table.nq``; ``model.getFrameId(dh_table.end_effector)``
        is the end-effector frame.

    Examples
    --------
    >>> import numpy as np
    >>> import pinocchio as pin
    >>> from cpnet_lab.arm import KR210, build_model
    >>> model = build_model(KR210)
    >>> data = model.createData()
    >>> pin.framesForwardKinematics(model, data, np.zeros(6))
    >>> model.nq, data.oMf[model.getFrameId("gripper")].translation.round(3).tolist()
    (6, [2.153, 0.0, 1.946])
    """
    import pinocchio as pin

    if not isinstance(dh_table, DHTable):
        raise KinematicsError(f"build_model needs a DHTable, got {type(dh_table).__name__}")
    model = pin.Model()
    model.name = dh_table.name
    parent = 0
    nominal = pin.Inertia(1.0, np.zeros(3), np.eye(3) * 1e-3)
    for joint in dh_table.joints:
        placement = (pin.SE3(_rot_x(joint.alpha_prev), np.zeros(3))
                     * pin.SE3(np.eye(3), np.array([joint.a_prev, 0.0, 0.0]))
                     * pin.SE3(_rot_z(joint.theta_offset), np.zeros(3))
                     * pin.SE3(np.eye(3), np.array([0.0, 0.0, joint.d])))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, joint.name,
                                np.array([np.inf]), np.array([joint.velocity_limit]),
                                np.array([joint.lower]), np.array([joint.upper]))
        model.appendBodyToJoint(parent, nominal, pin.SE3.Identity())
        model.addJointFrame(parent)
    tool = pin.SE3(dh_table.tool[:3, :3].copy(), dh_table.tool[:3, 3].copy())
    model.addFrame(pin.Frame(dh_table.end_effector, parent, model.getFrameId(dh_table.joints[-1].name),
                             tool, pin.FrameType.OP_FRAME))
    return model


def end_effector_frame_id(model, dh_table: DHTable) -> int:
    """Index of the end-effector frame of a model made by :func:`build_model`."""
    if not model.existFrame(dh_table.end_effector):
        raise KinematicsError(f"model {model.name!r} has no frame named {dh_table.end_effector!r}")
    return model.getFrameId(dh_table.end_effector)



def pinocchio_agreement(dh_table: DHTable, n: int = 1000, seed=None) -> dict:
    """Compare :func:`forward_kinematics` with Pinocchio on random in-limit configurations.

    Parameters
    ----------
    dh_table : DHTable
        The chain; the Pinocchio model is built with :func:`build_model`.
    n : int, optional
        Number of configurations drawn uniformly within the joint limits.
    seed : int or numpy.random.Generator, optional
        Passed to :func:`cpnet_lab.rng.make_rng`.

    Returns
    -------
    dict
        ``max_end_effector_error`` and ``max_joint_frame_error``: the largest
        absolute difference of any entry of the 4x4 poses (metres for the
        translation part), and ``n``.
    """
    import pinocchio as pin

    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise KinematicsError(f"pinocchio_agreement: n must be a positive integer, got {n!r}")
    model = build_model(dh_table)
    data = model.createData()
    frame = end_effector_frame_id(model, dh_table)
    qs = make_rng(seed).uniform(dh_table.lower, dh_table.upper, size=(int(n), dh_table.nq))
    ours = forward_kinematics(dh_table, qs)
    worst_tip = worst_joint = 0.0
    for q, tip, frames in zip(qs, ours.end_effector, ours.joint_frames):
        pin.framesForwardKinematics(model, data, q)
        worst_tip = max(worst_tip, float(np.abs(data.oMf[frame].homogeneous - tip).max()))
        joints = np.array([data.oMi[j + 1].homogeneous for j in range(dh_table.nq)])
        worst_joint = max(worst_joint, float(np.abs(joints - frames).max()))
    return {"n": int(n), "max_end_effector_error": worst_tip, "max_joint_frame_error": worst_joint}


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
