"""Modified (Craig) Denavit–Hartenberg kinematics: eq. (1)–(2) of §2.2.

Eq. (1) is the transform of one link,
``T_n^{n-1} = Rot_x(alpha_{n-1}) Trans_x(a_{n-1}) Rot_z(theta_n) Trans_z(d_n)``,
and eq. (2) chains the links of a :class:`DHTable` into the end-effector pose.
Units: metres and radians; every pose is a 4x4 homogeneous transform in the
table's base frame.

Examples
--------
>>> import numpy as np
>>> from cpnet_lab.arm import KR210, forward_kinematics
>>> forward_kinematics(KR210, np.zeros(6)).position.round(3).tolist()
[2.153, 0.0, 1.946]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from cpnet_lab._checks import as_float, as_float_array
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import JointLimitError, KinematicsError
from cpnet_lab.rng import make_rng

__all__ = ["DHJoint", "DHTable", "FKResult", "dh_transform", "check_configuration", "forward_kinematics", "tip_poses",
           "geometric_jacobian", "manipulability", "sample_workspace", "ERRATA"]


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

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import dh_transform
    >>> dh_transform(np.pi / 2, 0.35, 0.1, 0.0)[:3, 3].round(3).tolist()   # a along x, d along the new z
    [0.35, -0.1, 0.0]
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


def _has_bool(value) -> bool:
    """True if ``value`` is a bool or an array / nested sequence containing one (bools are not angles)."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype == bool or (value.dtype == object and any(_has_bool(v) for v in value.flat))
    if isinstance(value, (list, tuple)):
        return any(_has_bool(v) for v in value)
    return False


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
    label = f"{dh_table.name}: joint angles q"
    if _has_bool(q):
        raise KinematicsError(f"{label} must be angles in rad, not booleans; got {q!r}")
    q = as_float_array(q, label, shape=[(dh_table.nq,), (None, dh_table.nq)], error=KinematicsError)
    if not np.all(np.isfinite(q)):
        bad = np.argwhere(~np.isfinite(q))[0]
        raise KinematicsError(f"{label} contain NaN or infinity (first at index {tuple(bad.tolist())}, "
                              f"joint {dh_table.joints[bad[-1]].name})")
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

    Raises
    ------
    KinematicsError
        ``q`` of the wrong length or shape, not numeric, or not finite.
    JointLimitError
        With ``enforce_limits``, an angle outside its joint's limits.

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import HUMAN_ARM, forward_kinematics
    >>> fk = forward_kinematics(HUMAN_ARM, np.zeros(6))      # the arm hangs straight down
    >>> fk.position.round(4).tolist()
    [0.0, 0.0, -0.5535]
    >>> forward_kinematics(HUMAN_ARM, np.zeros((5, 6))).joint_positions.shape
    (5, 8, 3)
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


def tip_poses(dh_table: DHTable, q, tool=None) -> tuple:
    """End-effector rotations and positions of many configurations, without the joint frames.

    The same chain as :func:`forward_kinematics` (eq. 2), applied to the
    columns of the running rotation, so a large batch costs a few array
    operations per joint.

    Parameters
    ----------
    dh_table : DHTable
    q : array_like, shape (N, nq)
        Joint angles, rad.
    tool : array_like, shape (4, 4), optional
        Transform from the last joint frame to the end effector; default
        ``dh_table.tool``.

    Returns
    -------
    rotations : numpy.ndarray, shape (N, 3, 3)
    positions : numpy.ndarray, shape (N, 3), m

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210, forward_kinematics, tip_poses
    >>> q = np.random.default_rng(0).uniform(KR210.lower, KR210.upper, size=(3, 6))
    >>> rotations, positions = tip_poses(KR210, q)
    >>> bool(np.allclose(positions, forward_kinematics(KR210, q).position, atol=1e-14))
    True
    """
    q = check_configuration(dh_table, q)
    if q.ndim != 2:
        raise KinematicsError(f"{dh_table.name}: tip_poses needs joint angles q of shape (N, {dh_table.nq}), "
                              f"got shape {q.shape}")
    tool = dh_table.tool if tool is None else as_float_array(tool, "tip_poses: tool", shape=(4, 4),
                                                             error=KinematicsError)
    n = q.shape[0]
    theta = q + np.array([j.theta_offset for j in dh_table.joints])
    cos, sin = np.cos(theta), np.sin(theta)
    x, y, z = (np.broadcast_to(np.eye(3)[k], (n, 3)) for k in range(3))   # columns of the running rotation
    p = np.zeros((n, 3))
    for i, joint in enumerate(dh_table.joints):                          # zero parameters are skipped
        if joint.a_prev:
            p = p + joint.a_prev * x                                       # Trans_x(a)
        if joint.alpha_prev:
            ca, sa = np.cos(joint.alpha_prev), np.sin(joint.alpha_prev)
            y, z = ca * y + sa * z, ca * z - sa * y                        # Rot_x(alpha)
        c, s = cos[:, i, None], sin[:, i, None]
        x, y = c * x + s * y, c * y - s * x                                # Rot_z(theta)
        if joint.d:
            p = p + joint.d * z                                            # Trans_z(d)
    rotation = np.stack([x, y, z], axis=-1)
    return rotation @ tool[:3, :3], p + rotation @ tool[:3, 3]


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

    Examples
    --------
    The linear rows are the derivative of the end-effector position:

    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210
    >>> q = np.array([0.1, 0.2, -0.3, 0.4, 0.5, -0.6])
    >>> jac = geometric_jacobian(KR210, q)
    >>> step = 1e-6 * np.eye(6)
    >>> numeric = (forward_kinematics(KR210, q + step).position
    ...            - forward_kinematics(KR210, q - step).position).T / 2e-6
    >>> jac.shape, bool(np.abs(jac[:3] - numeric).max() < 1e-8)
    ((6, 6), True)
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

    Examples
    --------
    At ``q = 0`` the KR210's wrist axes 4 and 6 line up (a wrist
    singularity): the position part is still well conditioned, the full
    Jacobian is not.

    >>> import numpy as np
    >>> from cpnet_lab.arm import KR210
    >>> round(manipulability(KR210, np.zeros(6)), 3), round(manipulability(KR210, np.zeros(6), "full"), 6)
    (4.915, 0.0)
    >>> manipulability(KR210, [[0, 0, 0, 0, 0.5, 0]], "full").round(3).tolist()
    [1.663]
    """
    if part not in ("position", "full"):
        raise KinematicsError(f"manipulability part must be 'position' or 'full', got {part!r}")
    jac = geometric_jacobian(dh_table, q)
    if part == "position":
        jac = jac[..., :3, :]
    det = np.linalg.det(jac @ np.swapaxes(jac, -1, -2))
    out = np.sqrt(np.maximum(det, 0.0))
    return float(out) if np.ndim(out) == 0 else out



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
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise KinematicsError(f"sample_workspace: n must be a positive integer, got {n!r}")
    if not isinstance(dh_table, DHTable):
        raise KinematicsError(f"sample_workspace: dh_table must be a DHTable, got {type(dh_table).__name__}")
    rng = make_rng(seed)
    q = rng.uniform(dh_table.lower, dh_table.upper, size=(int(n), dh_table.nq))
    return forward_kinematics(dh_table, q).position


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
)
