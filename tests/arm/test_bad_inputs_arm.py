"""Bad input to the arm stage: each case raises a cpnet_lab error whose message names the input at fault."""

import numpy as np
import pytest

from cpnet_lab.arm import (HUMAN_ARM, KR210, DHJoint, DHTable, build_model, check_configuration, dh_transform,
                           forward_kinematics, kr210_ik, kr210_ik_branches, manipulability, pinocchio_agreement,
                           sample_workspace, solve_ik, solve_ik_numpy)
from cpnet_lab.errors import CpnetLabError, JointLimitError, KinematicsError

_Q = np.array([0.3, 0.2, -0.4, 0.5, 0.8, -0.6])
_POSE = forward_kinematics(KR210, _Q).end_effector
_P, _R = _POSE[:3, 3], _POSE[:3, :3]
_PATH_P = np.repeat(_P[None], 4, axis=0)
_PATH_R = np.repeat(_R[None], 4, axis=0)


def _with_nan(array, index):
    out = np.array(array, dtype=float)
    out[index] = np.nan
    return out


def _sheared():
    rotations = _PATH_R.copy()
    rotations[2, 0, 1] += 0.1
    return rotations


def _mirrored():
    rotations = _PATH_R.copy()
    rotations[1] = -rotations[1]           # orthonormal, determinant -1
    return rotations


CASES = {
    # the closed form
    "kr210_ik positions string": (lambda: kr210_ik("abc", _R), KinematicsError, r"positions.*string 'abc'"),
    "kr210_ik positions (N, 2)": (lambda: kr210_ik(np.zeros((4, 2)), _PATH_R), KinematicsError,
                                  r"positions must have shape \(3,\) or \(n, 3\), got shape \(4, 2\)"),
    "kr210_ik rotations (4, 4) poses": (lambda: kr210_ik(_P, _POSE), KinematicsError, r"rotations must have shape"),
    "kr210_ik positions bools": (lambda: kr210_ik([True, False, True], _R), KinematicsError,
                                 r"positions must be numbers, not booleans"),
    "kr210_ik rotations bool matrix": (lambda: kr210_ik(_P, np.eye(3, dtype=bool)), KinematicsError,
                                       r"rotations must be numbers, not booleans"),
    "kr210_ik N mismatch": (lambda: kr210_ik(_PATH_P, _PATH_R[:3]), KinematicsError,
                            r"positions has 4 waypoints but rotations has 3"),
    "kr210_ik empty": (lambda: kr210_ik(np.zeros((0, 3)), np.zeros((0, 3, 3))), KinematicsError,
                       r"positions is empty"),
    "kr210_ik NaN position": (lambda: kr210_ik(_with_nan(_PATH_P, (2, 1)), _PATH_R), KinematicsError,
                              r"positions contain NaN or infinity at waypoint\(s\) \[2\]"),
    "kr210_ik inf rotation": (lambda: kr210_ik(_PATH_P, np.where(np.arange(4)[:, None, None] == 3, np.inf, _PATH_R)),
                              KinematicsError, r"rotations contain NaN or infinity at waypoint\(s\) \[3\]"),
    "kr210_ik sheared rotation": (lambda: kr210_ik(_PATH_P, _sheared()), KinematicsError,
                                  r"rotations at waypoint\(s\) \[2\] are not rotation matrices"),
    "kr210_ik mirrored rotation": (lambda: kr210_ik(_PATH_P, _mirrored()), KinematicsError,
                                   r"rotations at waypoint\(s\) \[1\] are not rotation matrices"),
    "kr210_ik q_prev length 5": (lambda: kr210_ik(_P, _R, q_prev=np.zeros(5)), KinematicsError,
                                 r"q_prev must have shape \(6,\), got shape \(5,\)"),
    "kr210_ik q_prev bool": (lambda: kr210_ik(_P, _R, q_prev=True), KinematicsError, r"q_prev .*True"),
    "kr210_ik q_prev NaN": (lambda: kr210_ik(_P, _R, q_prev=_with_nan(_Q, 4)), KinematicsError,
                            r"q_prev contains NaN"),
    "kr210_ik q_prev strings": (lambda: kr210_ik(_P, _R, q_prev=["a"] * 6), KinematicsError, r"q_prev"),
    "kr210_ik tool (3, 3)": (lambda: kr210_ik(_P, _R, tool=np.eye(3)), KinematicsError,
                             r"tool must have shape \(4, 4\)"),
    "kr210_ik tool not rigid": (lambda: kr210_ik(_P, _R, tool=2 * np.eye(4)), KinematicsError, r"tool"),
    "kr210_ik human arm": (lambda: kr210_ik(_P, _R, dh_table=HUMAN_ARM), KinematicsError,
                           r"'human_arm' is not a KR210-type chain"),
    "kr210_ik table is a string": (lambda: kr210_ik(_P, _R, dh_table="kr210"), KinematicsError,
                                   r"dh_table must be a DHTable, got str"),
    "kr210_ik check string": (lambda: kr210_ik(_P, _R, check="yes"), KinematicsError, r"check must be True or False"),
    "kr210_ik_branches ragged": (lambda: kr210_ik_branches([[1.0, 2.0, 3.0], [1.0]], _PATH_R[:2]), KinematicsError,
                                 r"positions must be a numeric array"),
    # forward kinematics and configurations
    "FK q length 5": (lambda: forward_kinematics(KR210, np.zeros(5)), KinematicsError,
                      r"kr210: joint angles q must have shape \(6,\) or \(n, 6\), got shape \(5,\)"),
    "FK q string": (lambda: forward_kinematics(KR210, "abcdef"), KinematicsError, r"joint angles q .*'abcdef'"),
    "FK q bools": (lambda: forward_kinematics(KR210, [True] * 6), KinematicsError, r"joint angles q .*booleans"),
    "FK q one bool among floats": (lambda: forward_kinematics(HUMAN_ARM, [0.1, 0.2, False, 0.3, 0.4, 0.5]),
                                   KinematicsError, r"human_arm: joint angles q .*booleans"),
    "FK q NaN": (lambda: forward_kinematics(KR210, _with_nan(_Q, 2)), KinematicsError,
                 r"joint angles q contain NaN or infinity \(first at index \(2,\), joint q3\)"),
    "FK q outside limits": (lambda: forward_kinematics(HUMAN_ARM, [0, 0, -0.5, 0, 0, 0], enforce_limits=True),
                            JointLimitError, r"joint q3 = -0.5 rad is outside its limits"),
    "check_configuration table": (lambda: check_configuration("kr210", _Q), KinematicsError, r"expected a DHTable"),
    "dh_transform theta bool": (lambda: dh_transform(0.0, 0.1, 0.0, True), KinematicsError, r"theta"),
    "dh_transform d string": (lambda: dh_transform(0.0, 0.1, "0.2", 0.0), KinematicsError, r"'d'|: d "),
    "sample_workspace n bool": (lambda: sample_workspace(KR210, True), KinematicsError, r"n must be a positive integer"),
    "pinocchio_agreement n string": (lambda: pinocchio_agreement(KR210, "10"), KinematicsError, r"n must be"),
    "manipulability part": (lambda: manipulability(KR210, _Q, part="rotation"), KinematicsError, r"'rotation'"),
    "DHJoint alpha string": (lambda: DHJoint("q1", alpha_prev="0", a_prev=0.0, d=0.0), KinematicsError,
                             r"'q1': field 'alpha_prev'"),
    "DHJoint limits reversed": (lambda: DHJoint("q2", 0.0, 0.0, 0.0, lower=1.0, upper=-1.0), KinematicsError,
                                r"'q2': lower limit 1.0 is not below upper limit -1.0"),
    "DHTable row missing d": (lambda: DHTable.from_rows([{"alpha_prev": 0.0, "a_prev": 0.1}], name="arm2"),
                              KinematicsError, r"row 0 of 'arm2' is missing field\(s\) \['d'\]"),
    "build_model string": (lambda: build_model("KR210"), KinematicsError, r"build_model needs a DHTable, got str"),
    # damped least squares
    "solve_ik q0 length 5": (lambda: solve_ik(KR210, _PATH_P, q0=np.zeros(5)), KinematicsError,
                             r"q0 must have shape \(6,\)"),
    "solve_ik q0 bools": (lambda: solve_ik(KR210, _PATH_P, q0=[False] * 6), KinematicsError, r"q0 .*booleans"),
    "solve_ik q0 outside limits": (lambda: solve_ik(HUMAN_ARM, [0.2, 0.0, -0.4], q0=[0, 0, -1, 0, 0, 0]),
                                   JointLimitError, r"q0\[2\] = -1 rad is outside the joint limits"),
    "solve_ik targets bools": (lambda: solve_ik(KR210, [True, False, True]), KinematicsError,
                               r"IK targets .*booleans"),
    "solve_ik targets NaN": (lambda: solve_ik(KR210, _with_nan(_PATH_P, (1, 0))), KinematicsError,
                             r"IK targets contain NaN or infinity at waypoint\(s\) \[1\]"),
    "solve_ik max_iterations string": (lambda: solve_ik(KR210, _PATH_P, max_iterations="10"), KinematicsError,
                                       r"max_iterations must be a positive integer, got '10'"),
    "solve_ik_numpy model": (lambda: solve_ik_numpy(build_model(KR210), _PATH_P), KinematicsError,
                             r"solve_ik_numpy needs a DHTable"),
}


@pytest.mark.parametrize("call, error, message", list(CASES.values()), ids=list(CASES))
def test_bad_input_raises_a_named_cpnet_lab_error(call, error, message):
    with pytest.raises(error, match=message) as caught:
        call()
    assert isinstance(caught.value, CpnetLabError)


def test_unreachable_targets_are_a_status_not_an_error():
    result = kr210_ik([[10.0, 0.0, 1.0], list(_P)], [np.eye(3), _R], q_prev=_Q)
    assert result.status.tolist() == ["unreachable", "ok"]
    assert np.isnan(result.q[0]).all() and np.allclose(result.q[1], _Q)
    dls = solve_ik(KR210, [[10.0, 0.0, 1.0]], restarts=0)
    assert not dls.converged[0] and dls.unreachable.tolist() == [0]


def test_inputs_are_not_modified():
    positions, rotations, q_prev = _PATH_P.copy(), _PATH_R.copy(), _Q.copy()
    kr210_ik(positions, rotations, q_prev=q_prev)
    assert np.array_equal(positions, _PATH_P) and np.array_equal(rotations, _PATH_R) and np.array_equal(q_prev, _Q)
