"""Tests of the inverse kinematics of cpnet_lab.arm.kinematics (solve_ik, solve_ik_numpy, Jacobians)."""

import numpy as np
import pinocchio as pin
import pytest

from cpnet_lab.errors import CpnetLabError, JointLimitError, KinematicsError
from cpnet_lab.arm import (HUMAN_ARM, KR210, IKResult, build_model, forward_kinematics,
                           geometric_jacobian, manipulability, solve_ik, solve_ik_numpy)
from cpnet_lab.rng import make_rng


def smooth_joint_path(n=400, qa=(-0.5, 0.1, -0.4, 0.3, 0.6, -0.2), qb=(0.6, 0.4, -0.9, -0.4, 1.0, 0.5)):
    s = np.linspace(0.0, 1.0, n)
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    qa, qb = np.array(qa), np.array(qb)
    return qa + (qb - qa) * shape[:, None]


@pytest.fixture(scope="module")
def kr210_model():
    return build_model(KR210)


def test_full_pose_path_is_tracked_to_1e9(kr210_model):
    qs = smooth_joint_path()
    poses = forward_kinematics(KR210, qs).end_effector
    result = solve_ik(kr210_model, poses, q0=qs[0] + 0.05)
    assert isinstance(result, IKResult)
    assert result.q.shape == (400, 6) and result.converged.shape == (400,)
    assert result.all_converged and result.unreachable.size == 0
    assert result.position_error.max() <= 1e-9 and result.orientation_error.max() <= 1e-9
    # checked independently of Pinocchio: our own FK of the solution hits the targets
    reached = forward_kinematics(KR210, result.q).end_effector
    assert np.abs(reached - poses).max() < 1e-8
    # warm start keeps the branch: the solution is the joint path that made the targets
    assert np.abs(result.q - qs).max() < 1e-6
    assert result.iterations[1:].mean() < 2.5
    assert result.frame == "gripper"


def test_position_only_human_arm_random_targets_cold_start():
    rng = make_rng(3)
    qs = rng.uniform(HUMAN_ARM.lower, HUMAN_ARM.upper, size=(40, 6))
    qs[:, 2] = np.maximum(qs[:, 2], np.radians(10))   # keep off the straight-elbow workspace boundary
    targets = forward_kinematics(HUMAN_ARM, qs).position
    result = solve_ik(HUMAN_ARM, targets, warm_start="none", seed=1)
    assert result.all_converged
    assert np.all(np.isnan(result.orientation_error))
    reached = forward_kinematics(HUMAN_ARM, result.q).position
    assert np.abs(reached - targets).max() < 1e-8
    assert np.all(result.q >= HUMAN_ARM.lower - 1e-12) and np.all(result.q <= HUMAN_ARM.upper + 1e-12)


def test_model_table_and_se3_inputs_agree(kr210_model):
    qs = smooth_joint_path(30)
    poses = forward_kinematics(KR210, qs).end_effector
    a = solve_ik(kr210_model, poses, q0=qs[0])
    b = solve_ik(KR210, [pin.SE3(p[:3, :3].copy(), p[:3, 3].copy()) for p in poses], q0=qs[0])
    c = solve_ik(kr210_model, poses, q0=qs[0], frame=kr210_model.getFrameId("gripper"))
    d = solve_ik(kr210_model, poses, q0=qs[0], frame="gripper")
    for other in (b, c, d):
        np.testing.assert_allclose(a.q, other.q, atol=1e-12)


def test_single_target_shapes(kr210_model):
    pose = forward_kinematics(KR210, np.zeros(6) + 0.2).end_effector
    r = solve_ik(kr210_model, pose)
    assert r.q.shape == (1, 6) and r.all_converged
    r = solve_ik(kr210_model, pose[:3, 3])
    assert r.q.shape == (1, 6) and r.all_converged


def test_numpy_baseline_agrees_with_pinocchio(kr210_model):
    qs = smooth_joint_path(60)
    poses = forward_kinematics(KR210, qs).end_effector
    a = solve_ik(kr210_model, poses, q0=qs[0] + 0.02)
    b = solve_ik_numpy(KR210, poses, q0=qs[0] + 0.02)
    assert a.all_converged and b.all_converged
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)
    c = solve_ik_numpy(HUMAN_ARM, forward_kinematics(HUMAN_ARM, np.full(6, 0.3)).position)
    assert c.all_converged


def test_unreachable_targets_reported_per_waypoint_not_raised(kr210_model):
    targets = np.array([[2.0, 0.5, 1.5], [6.0, 0.0, 1.0], [2.1, -0.3, 1.8]])
    result = solve_ik(kr210_model, targets, seed=0)
    assert result.converged.tolist() == [True, False, True]
    assert result.unreachable.tolist() == [1]
    # KR210 reach from its shoulder axis is at most 0.35 + 1.25 + |(1.5, 0.054)| + 0.303 m
    shoulder_reach = 1.25 + np.hypot(1.5, 0.054) + 0.303
    distance = np.hypot(6.0 - 0.35, 1.0 - 0.75)
    assert result.position_error[1] >= distance - shoulder_reach - 1e-6
    assert np.all(result.q >= KR210.lower) and np.all(result.q <= KR210.upper)
    assert result.iterations[1] <= 4 * 101


def test_joint_limits_respected_for_targets_needing_hyperextension():
    # straight-down reach beyond the arm length: the elbow would have to hyperextend
    targets = np.array([[0.0, 0.0, -0.60], [0.3, 0.0, -0.9], [0.1, -0.1, -0.3]])
    result = solve_ik(HUMAN_ARM, targets)
    assert not result.converged[1]
    assert np.all(result.q >= HUMAN_ARM.lower - 1e-12) and np.all(result.q <= HUMAN_ARM.upper + 1e-12)


def test_inputs_are_not_mutated(kr210_model):
    qs = smooth_joint_path(20)
    poses = forward_kinematics(KR210, qs).end_effector
    before = poses.copy()
    q0 = qs[0].copy()
    solve_ik(kr210_model, poses, q0=q0)
    np.testing.assert_array_equal(poses, before)
    np.testing.assert_array_equal(q0, qs[0])


def test_restarts_are_seeded_and_deterministic(kr210_model):
    targets = np.array([[6.0, 0.0, 1.0]])
    a = solve_ik(kr210_model, targets, seed=5)
    b = solve_ik(kr210_model, targets, seed=5)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.restarted[0]


@pytest.mark.parametrize("targets, fragment", [
    (np.zeros((4, 2)), "shape"),
    (np.zeros((4, 3, 3)), "shape"),
    (np.zeros((0, 3)), "empty"),
    (np.array([[1.0, 0.0, 1.0], [np.nan, 0.0, 1.0]]), "waypoint(s) [1]"),
    (np.array([[[2.0, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]]), "rigid"),
    ([["a", "b", "c"]], "numeric"),
])
def test_bad_targets_raise_named_errors(kr210_model, targets, fragment):
    with pytest.raises(KinematicsError) as info:
        solve_ik(kr210_model, targets)
    assert fragment in str(info.value)
    assert isinstance(info.value, CpnetLabError)


def test_bad_q0_frame_and_options(kr210_model):
    target = np.array([[2.0, 0.0, 1.5]])
    with pytest.raises(JointLimitError, match=r"q0\[1\]"):
        solve_ik(kr210_model, target, q0=[0, 3.0, 0, 0, 0, 0])
    with pytest.raises(KinematicsError, match="shape"):
        solve_ik(kr210_model, target, q0=[0, 0, 0])
    with pytest.raises(KinematicsError, match="no frame named 'hand'"):
        solve_ik(kr210_model, target, frame="hand")
    with pytest.raises(KinematicsError, match="out of range"):
        solve_ik(kr210_model, target, frame=999)
    with pytest.raises(KinematicsError, match="warm_start"):
        solve_ik(kr210_model, target, warm_start="psychic")
    with pytest.raises(KinematicsError, match="max_iterations"):
        solve_ik(kr210_model, target, max_iterations=0)
    with pytest.raises(KinematicsError, match="pinocchio.Model or a DHTable"):
        solve_ik("kr210", target)


def test_geometric_jacobian_matches_finite_differences_and_pinocchio(kr210_model):
    rng = make_rng(11)
    data = kr210_model.createData()
    fid = kr210_model.getFrameId("gripper")
    for q in rng.uniform(KR210.lower, KR210.upper, size=(5, 6)):
        jac = geometric_jacobian(KR210, q)
        ref = pin.computeFrameJacobian(kr210_model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(jac, ref, atol=1e-10)
        h = 1e-6
        for i in range(6):
            dq = np.zeros(6)
            dq[i] = h
            fd = (forward_kinematics(KR210, q + dq).position - forward_kinematics(KR210, q - dq).position) / (2 * h)
            np.testing.assert_allclose(jac[:3, i], fd, atol=1e-7)
    assert geometric_jacobian(KR210, rng.uniform(KR210.lower, KR210.upper, size=(3, 6))).shape == (3, 6, 6)


def test_manipulability_vanishes_at_singularities():
    q = np.array([0.2, 0.3, -0.5, 0.4, 0.0, 0.1])   # KR210 wrist singularity: q5 = 0 aligns A4 and A6
    assert manipulability(KR210, q, part="full") < 1e-6
    assert manipulability(KR210, q, part="position") > 1e-3
    q[4] = 0.7
    assert manipulability(KR210, q, part="full") > 1e-3
    straight = np.zeros(6)                            # human arm hanging straight: elbow singularity
    assert manipulability(HUMAN_ARM, straight) < 1e-6
    assert manipulability(HUMAN_ARM, np.array([0.5, 0.2, 1.0, 0, 0, 0])) > 1e-4
    with pytest.raises(KinematicsError):
        manipulability(KR210, q, part="rotation")


@pytest.mark.parametrize("options, fragment", [
    ({"max_iterations": True}, "max_iterations"),
    ({"restarts": True}, "restarts"),
    ({"tol": True}, "tol"),
    ({"damping": "x"}, "damping"),
    ({"q0": [np.nan] * 6}, "q0"),
    ({"q0": "abcdef"}, "q0"),
    ({"frame": 3.5}, "frame"),
])
def test_bool_string_and_nan_options_raise_named_errors(kr210_model, options, fragment):
    with pytest.raises(KinematicsError, match=fragment):
        solve_ik(kr210_model, np.array([[2.0, 0.0, 1.5]]), **options)
    if "frame" not in options:
        with pytest.raises(KinematicsError, match=fragment):
            solve_ik_numpy(KR210, np.array([[2.0, 0.0, 1.5]]), **options)


@pytest.mark.parametrize("targets", ["abc", [[1.0, 2.0, 3.0], [1.0, 2.0]], [[1.0, 2.0]]])
def test_string_ragged_and_wrong_shape_targets_raise_kinematics_error(kr210_model, targets):
    with pytest.raises(KinematicsError, match="IK targets"):
        solve_ik(kr210_model, targets)
    with pytest.raises(KinematicsError, match="IK targets"):
        solve_ik_numpy(KR210, targets)
