"""Arm models and D–H kinematics (§2.1–2.2, eq. 1–2, Figs. 1–2).

The paper models the human arm as a 6-DOF chain of revolute joints (Fig. 1)
with "similar structure characteristics as six axis robots like as KUKA
KR210", and computes its kinematics with the Denavit–Hartenberg method in the
*modified* (Craig) convention, eq. (1)::

    T_n^{n-1} = Rot_x(alpha_{n-1}) Trans_x(a_{n-1}) Rot_z(theta_n) Trans_z(d_n)

chained into the end-effector pose by eq. (2).  This module provides

* :func:`dh_transform` — eq. (1), with the paper's misprint corrected (see
  :data:`ERRATA`);
* :class:`DHJoint` / :class:`DHTable` — a validated D–H table with joint
  limits, and the two arms of the series, :data:`HUMAN_ARM` and :data:`KR210`;
* :func:`forward_kinematics` — eq. (2) in NumPy, batched over configurations;
* :func:`build_model` — the same chain as a :class:`pinocchio.Model`, built
  programmatically from the table, with joint limits and a named end-effector
  frame (Pinocchio is the engine the IK replay runs on);
* :func:`sample_workspace` — end-effector positions over random in-limit
  configurations.
* :func:`solve_ik` — damped-least-squares inverse kinematics on Pinocchio along
  a path of position or full-pose waypoints, with per-waypoint reachability
  (:class:`IKResult`); :func:`solve_ik_numpy` the same in plain NumPy;
  :func:`geometric_jacobian` and :func:`manipulability`.

Units: metres and radians throughout.  Frames: each table's base frame is
right-handed; for :data:`HUMAN_ARM` it sits at the right shoulder joint centre
with x anterior (forward), y to the subject's left and z up; for :data:`KR210`
at the robot base with z up, as in the RoboND kinematics project.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from cpnet_lab._checks import as_float, as_float_array
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import JointLimitError, KinematicsError
from cpnet_lab.rng import make_rng

__all__ = [
    "DHJoint",
    "DHTable",
    "FKResult",
    "dh_transform",
    "forward_kinematics",
    "build_model",
    "end_effector_frame_id",
    "sample_workspace",
    "pinocchio_agreement",
    "check_configuration",
    "IKResult",
    "solve_ik",
    "solve_ik_numpy",
    "geometric_jacobian",
    "manipulability",
    "HUMAN_ARM",
    "KR210",
    "ERRATA",
]

ERRATA = (
    Erratum(
        key="kinematics-eq1-top-right",
        where="§2.2, eq. (1)",
        kind="erratum",
        paper="The top-right entry of T_n^{n-1} is printed as alpha_{n-1} (a twist angle).",
        ours="dh_transform uses a_{n-1} (the link length) there: Rx(alpha) Tx(a) Rz(theta) Tz(d).",
        why="In the modified (Craig) D–H convention the translation of frame n along x_{n-1} is the "
            "link length a_{n-1}; an angle cannot be a translation. The rest of the printed matrix "
            "is exactly Craig's (Introduction to Robotics, eq. 3.6).",
    ),
    Erratum(
        key="kinematics-human-arm-dh",
        where="§2.1, Fig. 1",
        kind="reconstruction",
        paper="Six revolute joints q1..q6 (shoulder lift, upper-arm rotation, elbow, forearm rotation, "
              "two wrist joints); no D–H parameters, segment lengths or joint limits are given.",
        ours="HUMAN_ARM: modified D–H table with q1 shoulder flexion, q2 humeral axial rotation, q3 elbow "
             "flexion, q4 pronation/supination, q5 wrist flexion/extension, q6 radial/ulnar deviation; "
             "segment lengths of de Leva (1996) scaled to 175 cm; AAOS ranges of motion as limits.",
        why="The paper names only the joints. de Leva's adjusted Zatsiorsky–Seluyanov lengths and the "
            "AAOS (1965; Greene & Heckman 1994) normal ranges of motion are the standard cited sources.",
    ),
    Erratum(
        key="kinematics-wrist-end-effector",
        where="§2.1",
        kind="interpretation",
        paper="'the wrist is corresponding to the end effector of robots'.",
        ours="HUMAN_ARM's end-effector frame 'wrist' is the wrist joint centre (the origin of the q5/q6 "
             "frames), so the recorded wrist position depends on q1..q3 only and q4..q6 orient the hand.",
        why="Kinect records the wrist joint centre; a hand segment beyond it would not be observed.",
    ),
)


@dataclass(frozen=True)
class DHJoint:
    """One revolute joint of a modified (Craig) D–H table.

    Attributes
    ----------
    name : str
        Joint name, e.g. ``"q1"``.
    alpha_prev : float
        Twist alpha_{i-1} about x_{i-1}, rad.
    a_prev : float
        Link length a_{i-1} along x_{i-1}, m.
    d : float
        Offset d_i along z_i, m.
    theta_offset : float
        Constant added to the joint variable: theta_i = q_i + theta_offset, rad.
    lower, upper : float
        Joint limits on q_i, rad (``lower < upper``).
    velocity_limit : float
        Maximum joint speed, rad/s (``inf`` when unknown).
    description : str
        What the joint is (anatomy or robot axis).
    """

    name: str
    alpha_prev: float
    a_prev: float
    d: float
    theta_offset: float = 0.0
    lower: float = -np.pi
    upper: float = np.pi
    velocity_limit: float = np.inf
    description: str = ""

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise KinematicsError(f"D–H joint name must be a non-empty str, got {self.name!r}")
        if not isinstance(self.description, str):
            raise KinematicsError(f"D–H joint {self.name!r}: field 'description' must be a str, "
                                  f"got {self.description!r}")
        for field_name in ("alpha_prev", "a_prev", "d", "theta_offset", "lower", "upper", "velocity_limit"):
            value = as_float(getattr(self, field_name), f"D–H joint {self.name!r}: field {field_name!r}",
                             error=KinematicsError)
            if field_name != "velocity_limit" and not np.isfinite(value):
                raise KinematicsError(f"D–H joint {self.name!r}: field {field_name!r} must be a finite number, "
                                      f"got {value!r}")
            object.__setattr__(self, field_name, value)
        if not (self.lower < self.upper):
            raise KinematicsError(f"D–H joint {self.name!r}: lower limit {self.lower} is not below upper limit {self.upper}")
        if not (self.velocity_limit > 0):
            raise KinematicsError(f"D–H joint {self.name!r}: velocity_limit must be positive, got {self.velocity_limit}")


_REQUIRED_FIELDS = ("alpha_prev", "a_prev", "d")


@dataclass(frozen=True)
class DHTable:
    """A serial chain of revolute joints in modified D–H form, with a fixed tool.

    Attributes
    ----------
    name : str
        Model name, e.g. ``"human_arm"``.
    joints : tuple of DHJoint
        The joints from base to tip.
    tool : numpy.ndarray, shape (4, 4)
        Fixed transform from the last joint frame to the end-effector frame.
    end_effector : str
        Name of the end-effector frame (``"wrist"``, ``"gripper"``).
    source : str
        Where the parameters come from.
    """

    name: str
    joints: tuple
    tool: np.ndarray = field(default_factory=lambda: np.eye(4))
    end_effector: str = "end_effector"
    source: str = ""

    def __post_init__(self):
        for label in ("name", "end_effector", "source"):
            if not isinstance(getattr(self, label), str):
                raise KinematicsError(f"D–H table field {label!r} must be a str, got {getattr(self, label)!r}")
        try:
            joints = tuple(self.joints)
        except TypeError:
            raise KinematicsError(f"D–H table {self.name!r}: joints must be a sequence of DHJoint, "
                                  f"got {self.joints!r}") from None
        if not joints:
            raise KinematicsError(f"D–H table {self.name!r} has no joints")
        object.__setattr__(self, "joints", joints)
        for joint in self.joints:
            if not isinstance(joint, DHJoint):
                raise KinematicsError(f"D–H table {self.name!r}: {joint!r} is not a DHJoint")
        names = [j.name for j in self.joints]
        if len(set(names)) != len(names):
            raise KinematicsError(f"D–H table {self.name!r}: duplicate joint names {names}")
        tool = as_float_array(self.tool, f"D–H table {self.name!r}: tool", shape=(4, 4), error=KinematicsError)
        if not np.all(np.isfinite(tool)):
            raise KinematicsError(f"D–H table {self.name!r}: tool must be a finite 4x4 matrix")
        object.__setattr__(self, "tool", tool)

    @classmethod
    def from_rows(cls, rows: Sequence[Mapping], name: str = "chain", tool=None,
                  end_effector: str = "end_effector", source: str = "") -> "DHTable":
        """Build a table from dictionaries, one per joint.

        Parameters
        ----------
        rows : sequence of mapping
            Each with ``alpha_prev`` (rad), ``a_prev`` (m), ``d`` (m) and
            optionally ``name``, ``theta_offset`` (rad), ``lower``/``upper``
            (rad), ``velocity_limit`` (rad/s), ``description``.
        name, tool, end_effector, source
            As the attributes of :class:`DHTable`.

        Raises
        ------
        KinematicsError
            If a row misses a required field, has an unknown field or a
            non-finite value; the message names the row and field.
        """
        allowed = {f for f in DHJoint.__dataclass_fields__}
        if isinstance(rows, (str, bytes, Mapping)):
            raise KinematicsError(f"D–H rows of {name!r} must be a sequence of mappings, got {rows!r}")
        try:
            rows = list(rows)
        except TypeError:
            raise KinematicsError(f"D–H rows of {name!r} must be a sequence of mappings, "
                                  f"got {type(rows).__name__} {rows!r}") from None
        joints = []
        for index, row in enumerate(rows):
            if not isinstance(row, Mapping):
                raise KinematicsError(f"D–H row {index} of {name!r} is not a mapping: {row!r}")
            missing = [f for f in _REQUIRED_FIELDS if f not in row]
            if missing:
                raise KinematicsError(f"D–H row {index} of {name!r} is missing field(s) {missing}")
            unknown = sorted(set(row) - allowed)
            if unknown:
                raise KinematicsError(f"D–H row {index} of {name!r} has unknown field(s) {unknown}")
            values = dict(row)
            values.setdefault("name", f"q{index + 1}")
            joints.append(DHJoint(**values))
        return cls(name=name, joints=tuple(joints), tool=np.eye(4) if tool is None else tool,
                   end_effector=end_effector, source=source)

    @property
    def nq(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def joint_names(self) -> tuple:
        """Joint names, base to tip."""
        return tuple(j.name for j in self.joints)

    @property
    def lower(self) -> np.ndarray:
        """Lower joint limits, rad, shape (nq,)."""
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        """Upper joint limits, rad, shape (nq,)."""
        return np.array([j.upper for j in self.joints])

    @property
    def velocity_limits(self) -> np.ndarray:
        """Joint speed limits, rad/s, shape (nq,)."""
        return np.array([j.velocity_limit for j in self.joints])

    def to_frame(self):
        """The table as a pandas DataFrame (angles in degrees for reading)."""
        import pandas as pd

        rows = [{
            "joint": j.name,
            "alpha_prev (deg)": np.degrees(j.alpha_prev),
            "a_prev (m)": j.a_prev,
            "d (m)": j.d,
            "theta offset (deg)": np.degrees(j.theta_offset),
            "lower (deg)": np.degrees(j.lower),
            "upper (deg)": np.degrees(j.upper),
            "description": j.description,
        } for j in self.joints]
        return pd.DataFrame(rows).set_index("joint")


@dataclass(frozen=True)
class FKResult:
    """Forward kinematics of one or many configurations.

    Attributes
    ----------
    end_effector : numpy.ndarray, shape (..., 4, 4)
        Pose of the end-effector frame in the base frame.
    joint_frames : numpy.ndarray, shape (..., nq, 4, 4)
        Pose of each joint frame i (after its rotation theta_i) in the base frame.
    """

    end_effector: np.ndarray
    joint_frames: np.ndarray

    @property
    def position(self) -> np.ndarray:
        """End-effector position, m, shape (..., 3)."""
        return self.end_effector[..., :3, 3]

    @property
    def joint_positions(self) -> np.ndarray:
        """Origins of the base, every joint frame and the end effector, m, shape (..., nq + 2, 3)."""
        base = np.zeros(self.joint_frames.shape[:-3] + (1, 3))
        return np.concatenate([base, self.joint_frames[..., :3, 3], self.position[..., None, :]], axis=-2)


def dh_transform(alpha_prev, a_prev, d, theta) -> np.ndarray:
    """Eq. (1): the modified D–H transform T_n^{n-1} of one link.

    ``T = Rot_x(alpha_prev) @ Trans_x(a_prev) @ Rot_z(theta) @ Trans_z(d)``.
    The paper prints ``alpha_{n-1}`` in the top-right entry; the correct
    entry, used here, is ``a_{n-1}`` (see :data:`ERRATA`).

    Parameters
    ----------
    alpha_prev : float
        Link twist alpha_{n-1}, rad.
    a_prev : float
        Link length a_{n-1}, m.
    d : float
        Link offset d_n, m.
    theta : float or array_like, shape (...)
        Joint angle theta_n, rad; arrays give a batch of transforms.

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
        Homogeneous transform of frame n in frame n-1.

    Raises
    ------
    KinematicsError
        If an argument is not a real number (strings, bools, arrays for the
        scalar parameters) or not finite; the message names the argument.
    """
    if isinstance(theta, (bool, np.bool_)):
        raise KinematicsError(f"dh_transform: theta must be a real number or array, got {theta!r}")
    theta = as_float_array(theta, "dh_transform: theta", error=KinematicsError)
    scalars = {}
    for label, value in (("alpha_prev", alpha_prev), ("a_prev", a_prev), ("d", d)):
        scalars[label] = as_float(value, f"dh_transform: {label}", error=KinematicsError)
        if not np.isfinite(scalars[label]):
            raise KinematicsError(f"dh_transform: {label} must be finite, got {value!r}")
    alpha_prev, a_prev, d = scalars["alpha_prev"], scalars["a_prev"], scalars["d"]
    if not np.all(np.isfinite(theta)):
        raise KinematicsError("dh_transform: theta contains NaN or infinity")
    ca, sa = np.cos(alpha_prev), np.sin(alpha_prev)
    ct, st = np.cos(theta), np.sin(theta)
    out = np.zeros(theta.shape + (4, 4))
    out[..., 0, 0] = ct
    out[..., 0, 1] = -st
    out[..., 0, 3] = a_prev
    out[..., 1, 0] = st * ca
    out[..., 1, 1] = ct * ca
    out[..., 1, 2] = -sa
    out[..., 1, 3] = -sa * d
    out[..., 2, 0] = st * sa
    out[..., 2, 1] = ct * sa
    out[..., 2, 2] = ca
    out[..., 2, 3] = ca * d
    out[..., 3, 3] = 1.0
    return out


def check_configuration(dh_table: DHTable, q, enforce_limits: bool = False) -> np.ndarray:
    """Validate joint angles against a table; return them as a float array.

    Parameters
    ----------
    dh_table : DHTable
        The chain.
    q : array_like, shape (nq,) or (N, nq)
        Joint angles, rad.
    enforce_limits : bool, optional
        Raise :class:`JointLimitError` when a value lies outside the joint limits.

    Returns
    -------
    numpy.ndarray, shape (nq,) or (N, nq)

    Raises
    ------
    KinematicsError
        Wrong length, wrong dimensionality, or non-finite values.
    JointLimitError
        With ``enforce_limits``, a value outside its limits (the message names
        the joint, the value and the limits).
    """
    if not isinstance(dh_table, DHTable):
        raise KinematicsError(f"expected a DHTable, got {type(dh_table).__name__}")
    try:
        q = np.asarray(q, dtype=float)
    except (TypeError, ValueError) as exc:
        raise KinematicsError(f"{dh_table.name}: joint angles are not numeric ({exc})") from exc
    if q.ndim not in (1, 2) or q.shape[-1] != dh_table.nq:
        raise KinematicsError(
            f"{dh_table.name}: expected joint angles of shape ({dh_table.nq},) or (N, {dh_table.nq}), got {q.shape}")
    if not np.all(np.isfinite(q)):
        raise KinematicsError(f"{dh_table.name}: joint angles contain NaN or infinity")
    if enforce_limits:
        tol = 1e-12
        below = q < dh_table.lower - tol
        above = q > dh_table.upper + tol
        if np.any(below | above):
            flat = np.argwhere(below | above)[0]
            j = flat[-1]
            value = q[tuple(flat)]
            joint = dh_table.joints[j]
            raise JointLimitError(
                f"{dh_table.name}: joint {joint.name} = {value:.6g} rad is outside its limits "
                f"[{joint.lower:.6g}, {joint.upper:.6g}] rad")
    return q


def forward_kinematics(dh_table: DHTable, q, enforce_limits: bool = False) -> FKResult:
    """Eq. (2): T_end = T_1^0 T_2^1 ... T_6^5 (times the fixed tool transform).

    Parameters
    ----------
    dh_table : DHTable
        The chain, e.g. :data:`HUMAN_ARM` or :data:`KR210`.
    q : array_like, shape (nq,) or (N, nq)
        Joint angles, rad.
    enforce_limits : bool, optional
        Raise :class:`JointLimitError` for angles outside the limits.

    Returns
    -------
    FKResult
        End-effector pose, shape (4, 4) or (N, 4, 4), and every joint frame,
        shape (nq, 4, 4) or (N, nq, 4, 4), all in the base frame.
    """
    q = check_configuration(dh_table, q, enforce_limits=enforce_limits)
    batch = q.shape[:-1]
    current = np.broadcast_to(np.eye(4), batch + (4, 4)).copy()
    frames = np.empty(batch + (dh_table.nq, 4, 4))
    for i, joint in enumerate(dh_table.joints):
        link = dh_transform(joint.alpha_prev, joint.a_prev, joint.d, q[..., i] + joint.theta_offset)
        current = current @ link
        frames[..., i, :, :] = current
    return FKResult(end_effector=current @ dh_table.tool, joint_frames=frames)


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


def sample_workspace(dh_table: DHTable, n: int = 5000, seed=None) -> np.ndarray:
    """End-effector positions of random configurations drawn uniformly within the limits.

    Parameters
    ----------
    dh_table : DHTable
        The chain.
    n : int, optional
        Number of configurations, ``n >= 1``.
    seed : int or numpy.random.Generator, optional
        Passed to :func:`cpnet_lab.rng.make_rng`.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Positions in the base frame, m.
    """
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise KinematicsError(f"sample_workspace: n must be a positive integer, got {n!r}")
    rng = make_rng(seed)
    q = rng.uniform(dh_table.lower, dh_table.upper, size=(int(n), dh_table.nq))
    return forward_kinematics(dh_table, q).position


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

    if not isinstance(n, (int, np.integer)) or n < 1:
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


def _tool_z(length: float) -> np.ndarray:
    tool = np.eye(4)
    tool[2, 3] = length
    return tool


# --- The human arm of Fig. 1 ------------------------------------------------------------------
#: Stature of the paper's subject, m (§2.3: male, 24 years, 175 cm).
SUBJECT_STATURE = 1.75
# de Leva P. (1996) Adjustments to Zatsiorsky–Seluyanov's segment inertia parameters.
# J. Biomech. 29(9):1223–1230, Table 1, males (mean stature 1741 mm): upper arm 281.7 mm
# (shoulder joint centre to elbow joint centre), forearm 268.9 mm (elbow to wrist joint centre),
# hand 86.2 mm (wrist joint centre to the third metacarpale).  Scaled linearly to 175 cm.
_DE_LEVA_STATURE = 1.741
UPPER_ARM_LENGTH = 0.2817 * SUBJECT_STATURE / _DE_LEVA_STATURE
FOREARM_LENGTH = 0.2689 * SUBJECT_STATURE / _DE_LEVA_STATURE
HAND_LENGTH = 0.0862 * SUBJECT_STATURE / _DE_LEVA_STATURE

_deg = np.radians
# Ranges of motion: American Academy of Orthopaedic Surgeons, Joint Motion: Method of Measuring
# and Recording (1965), as tabulated in Greene W.B., Heckman J.D., The Clinical Measurement of
# Joint Motion, AAOS 1994: shoulder flexion 180 / extension 60, internal rotation 70 / external
# rotation 90, elbow flexion 150, pronation 80 / supination 80, wrist flexion 80 / extension 70,
# radial deviation 20 / ulnar deviation 30 degrees.
HUMAN_ARM = DHTable(
    name="human_arm",
    joints=(
        DHJoint("q1", alpha_prev=np.pi / 2, a_prev=0.0, d=0.0, lower=_deg(-60), upper=_deg(180),
                description="shoulder flexion (+) / extension (-): lifts the whole arm forward"),
        DHJoint("q2", alpha_prev=np.pi / 2, a_prev=0.0, d=UPPER_ARM_LENGTH, lower=_deg(-70), upper=_deg(90),
                description="upper-arm (humeral) axial rotation: external (+) / internal (-)"),
        DHJoint("q3", alpha_prev=-np.pi / 2, a_prev=0.0, d=0.0, lower=_deg(0), upper=_deg(150),
                description="elbow flexion"),
        DHJoint("q4", alpha_prev=np.pi / 2, a_prev=0.0, d=FOREARM_LENGTH, lower=_deg(-80), upper=_deg(80),
                description="forearm rotation: pronation / supination"),
        DHJoint("q5", alpha_prev=-np.pi / 2, a_prev=0.0, d=0.0, theta_offset=np.pi / 2,
                lower=_deg(-70), upper=_deg(80), description="wrist flexion (+) / extension (-)"),
        DHJoint("q6", alpha_prev=np.pi / 2, a_prev=0.0, d=0.0, lower=_deg(-30), upper=_deg(20),
                description="wrist radial / ulnar deviation"),
    ),
    tool=np.eye(4),
    end_effector="wrist",
    source="Fig. 1 of the paper; lengths de Leva (1996) scaled to 175 cm; limits AAOS (Greene & Heckman 1994)",
)
"""The 6-DOF human arm of Fig. 1 (right arm of a 175 cm male).

Base frame at the right shoulder joint centre: x forward, y left, z up.  At
q = 0 the arm hangs straight down, so the rest wrist position D0 of eq. (3)–(5)
is (0, 0, -(UPPER_ARM_LENGTH + FOREARM_LENGTH)) in this frame.  The
end-effector frame ``"wrist"`` is the wrist joint centre.
"""

# --- The KUKA KR210 -----------------------------------------------------------------------------
# D–H parameters as published in the Udacity RoboND kinematics project (kr210.urdf.xacro, modified
# D–H); limits are the URDF's (KUKA KR 210 R2700 extra data sheet: A1 ±185°, A2 -45..85° and
# A3 -210..65° in the URDF's zero convention, A4 ±350°, A5 ±125°, A6 ±350°; speeds 123, 115, 112,
# 179, 172, 219 °/s).
KR210 = DHTable(
    name="kr210",
    joints=(
        DHJoint("q1", alpha_prev=0.0, a_prev=0.0, d=0.75, lower=_deg(-185), upper=_deg(185),
                velocity_limit=_deg(123), description="A1 base rotation"),
        DHJoint("q2", alpha_prev=-np.pi / 2, a_prev=0.35, d=0.0, theta_offset=-np.pi / 2,
                lower=_deg(-45), upper=_deg(85), velocity_limit=_deg(115), description="A2 shoulder"),
        DHJoint("q3", alpha_prev=0.0, a_prev=1.25, d=0.0, lower=_deg(-210), upper=_deg(65),
                velocity_limit=_deg(112), description="A3 elbow"),
        DHJoint("q4", alpha_prev=-np.pi / 2, a_prev=-0.054, d=1.50, lower=_deg(-350), upper=_deg(350),
                velocity_limit=_deg(179), description="A4 forearm roll"),
        DHJoint("q5", alpha_prev=np.pi / 2, a_prev=0.0, d=0.0, lower=_deg(-125), upper=_deg(125),
                velocity_limit=_deg(172), description="A5 wrist bend"),
        DHJoint("q6", alpha_prev=-np.pi / 2, a_prev=0.0, d=0.0, lower=_deg(-350), upper=_deg(350),
                velocity_limit=_deg(219), description="A6 flange roll"),
    ),
    tool=_tool_z(0.303),
    end_effector="gripper",
    source="Udacity RoboND Kinematics Project (kr210.urdf.xacro); KUKA KR 210 R2700 data sheet",
)
"""The KUKA KR210 of the Udacity RoboND kinematics project (gripper 0.303 m beyond the wrist centre).

At q = 0 the gripper is at (2.153, 0, 1.946) m in the base frame.
"""


# --- Inverse kinematics (issue 6) ---------------------------------------------------------------
# §4: "according to the trajectory and the inverse solution algorithm of the robot, the control
# mode of the robot can be obtained".  The paper names no algorithm; solve_ik is damped least
# squares on Pinocchio, solve_ik_numpy the same iteration in plain NumPy on forward_kinematics
# (the benchmark baseline and an independent cross-check).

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
    try:
        q0 = np.array(q0, dtype=float)
    except (TypeError, ValueError) as exc:
        raise KinematicsError(f"q0 is not numeric ({exc})") from exc
    if q0.shape != (nq,):
        raise KinematicsError(f"q0 must have shape ({nq},) for {name!r}, got {q0.shape}")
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
    Why not ``pin-pink``: pink is differential IK — one QP per control tick
    (joint position/velocity limits as constraints) that moves *towards* the
    target — so reaching 1e-6 m at a waypoint takes several QP solves, each
    with per-call Python overhead from its task/configuration objects and
    ``qpsolvers``; it also pulls in ``qpsolvers`` (which needs SciPy, not in
    this environment), a QP back end and ``loop-rate-limiters``.  The
    position limits it would enforce are handled here by projection, and
    joint speeds are checked after the replay (:func:`cpnet_lab.planning.core.replay`
    reports peak speed over limit).  This loop reaches 1e-9 m on 4,000 KR210
    poses in about 0.12 s (``benchmarks/bench_ik.py``).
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

    def attempt(k, q, cap):
        target = targets[k]
        q = q.copy()
        best = None
        for it in range(cap + 1):
            pin.framesForwardKinematics(model, data, q)
            current = data.oMf[frame_id]
            if full_pose:
                i_m_d = current.actInv(poses[k])
                err = pin.log6(i_m_d).vector
                e_pos = float(np.linalg.norm(i_m_d.translation))
                e_rot = float(np.linalg.norm(err[3:]))
                ok = e_pos <= tol and e_rot <= tol
            else:
                err = target - current.translation
                e_pos = float(np.sqrt(err @ err))
                e_rot = float("nan")
                ok = e_pos <= tol
            if best is None or e_pos + (0.0 if not full_pose else e_rot) < best[3]:
                best = (q.copy(), e_pos, e_rot, e_pos + (0.0 if not full_pose else e_rot))
            if ok or it == cap:
                break
            if full_pose:
                jac = pin.Jlog6(i_m_d.inverse()) @ pin.computeFrameJacobian(model, data, q, frame_id, LOCAL)
            else:
                jac = pin.computeFrameJacobian(model, data, q, frame_id, WORLD_ALIGNED)[:3]
            lam = damping + 0.5 * float(err @ err)
            dq = jac.T @ eigenpy.LLT(jac @ jac.T + lam * eye_m).solve(err)
            biggest = float(np.abs(dq).max())
            if biggest > max_step:
                dq *= max_step / biggest
            q_next = np.minimum(np.maximum(q + dq, lower), upper)
            if float(np.abs(q_next - q).max()) < 1e-15:  # stalled (at a limit or a local minimum)
                break
            q = q_next
        if ok:
            return q, True, e_pos, e_rot, it
        return best[0], False, best[1], best[2], it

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


def geometric_jacobian(dh_table: DHTable, q) -> np.ndarray:
    """End-effector geometric Jacobian in the base frame, from :func:`forward_kinematics`.

    Rows are ``[v; omega]`` of the end-effector frame's origin, expressed in
    the base frame (Pinocchio's LOCAL_WORLD_ALIGNED); column i is
    ``[z_i x (p - o_i); z_i]`` for revolute joint i.

    Parameters
    ----------
    dh_table : DHTable
    q : array_like, shape (nq,) or (N, nq)
        Joint angles, rad.

    Returns
    -------
    numpy.ndarray, shape (6, nq) or (N, 6, nq)
    """
    fk = forward_kinematics(dh_table, q)
    z = fk.joint_frames[..., :3, 2]            # (..., nq, 3)
    origins = fk.joint_frames[..., :3, 3]      # (..., nq, 3)
    p = fk.position[..., None, :]              # (..., 1, 3)
    linear = np.cross(z, p - origins)
    return np.concatenate([np.swapaxes(linear, -1, -2), np.swapaxes(z, -1, -2)], axis=-2)


def manipulability(dh_table: DHTable, q, part: str = "position") -> np.ndarray:
    """Yoshikawa manipulability ``sqrt(det(J J^T))`` of configurations.

    Parameters
    ----------
    dh_table : DHTable
    q : array_like, shape (nq,) or (N, nq)
        Joint angles, rad.
    part : {"position", "full"}, optional
        Translational 3 x nq Jacobian (m³ for a 6R arm's length scale) or the
        full 6 x nq one.  Zero at a singularity of that part.

    Returns
    -------
    float or numpy.ndarray, shape (N,)
    """
    if part not in ("position", "full"):
        raise KinematicsError(f"manipulability part must be 'position' or 'full', got {part!r}")
    jac = geometric_jacobian(dh_table, q)
    if part == "position":
        jac = jac[..., :3, :]
    det = np.linalg.det(jac @ np.swapaxes(jac, -1, -2))
    out = np.sqrt(np.maximum(det, 0.0))
    return float(out) if np.ndim(out) == 0 else out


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
    """
    if not isinstance(dh_table, DHTable):
        raise KinematicsError(f"solve_ik_numpy needs a DHTable, got {type(dh_table).__name__}")
    targets, full_pose = _parse_targets(targets)
    _check_ik_options(max_iterations, tol, damping, max_step, restarts, warm_start)
    lower, upper = dh_table.lower, dh_table.upper
    q0 = _check_q0(q0, lower, upper, dh_table.nq, dh_table.name)
    eye_m = np.eye(6 if full_pose else 3)

    def attempt(k, q, cap):
        target = targets[k]
        q = q.copy()
        best = None
        for it in range(cap + 1):
            fk = forward_kinematics(dh_table, q)
            pose = fk.end_effector
            if full_pose:
                err = np.concatenate([target[:3, 3] - pose[:3, 3], _rotation_log(target[:3, :3] @ pose[:3, :3].T)])
                e_pos, e_rot = float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))
                ok = e_pos <= tol and e_rot <= tol
            else:
                err = target - pose[:3, 3]
                e_pos, e_rot = float(np.linalg.norm(err)), float("nan")
                ok = e_pos <= tol
            score = e_pos + (e_rot if full_pose else 0.0)
            if best is None or score < best[3]:
                best = (q.copy(), e_pos, e_rot, score)
            if ok or it == cap:
                break
            jac = geometric_jacobian(dh_table, q)
            if not full_pose:
                jac = jac[:3]
            lam = damping + 0.5 * float(err @ err)
            dq = jac.T @ np.linalg.solve(jac @ jac.T + lam * eye_m, err)
            biggest = float(np.abs(dq).max())
            if biggest > max_step:
                dq *= max_step / biggest
            q_next = np.clip(q + dq, lower, upper)
            if float(np.abs(q_next - q).max()) < 1e-15:
                break
            q = q_next
        if ok:
            return q, True, e_pos, e_rot, it
        return best[0], False, best[1], best[2], it

    arrays = _run_path(targets, full_pose, q0, lower, upper, attempt, int(max_iterations),
                       int(restarts), warm_start, seed)
    return IKResult(*arrays, frame=dh_table.end_effector)
