"""Tests of the inverse kinematics of cpnet_lab.arm (solve_ik, solve_ik_numpy, Jacobians)."""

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


# --- The KR210's closed form (kr210_ik) ---------------------------------------------------------

from hypothesis import given, settings, strategies as st  # noqa: E402

from cpnet_lab.arm import (BRANCH_NAMES, DHJoint, DHTable, KR210IKResult, kr210_ik,  # noqa: E402
                           kr210_ik_branches)


def _poses(q, dh_table=KR210):
    pose = forward_kinematics(dh_table, q).end_effector
    return pose[..., :3, 3], pose[..., :3, :3]


def _fk_errors(q, positions, rotations, dh_table=KR210):
    """Position (m) and rotation (rad) errors recomputed with cpnet_lab's FK, independent of kr210_ik."""
    reached = forward_kinematics(dh_table, q).end_effector
    pos = np.linalg.norm(reached[:, :3, 3] - positions, axis=1)
    rel = np.einsum("nji,njk->nik", rotations, reached[:, :3, :3])
    return pos, np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))


def _wrapped_gap(a, b):
    d = np.asarray(a) - np.asarray(b)
    return np.abs(d - 2 * np.pi * np.round(d / (2 * np.pi)))


def _in_limit_configuration(draw_q, dh_table=KR210):
    return np.clip(np.asarray(draw_q), dh_table.lower, dh_table.upper)


_ANGLES = st.lists(st.floats(-6.2, 6.2, allow_nan=False), min_size=6, max_size=6)


@settings(max_examples=150, deadline=None)
@given(_ANGLES)
def test_closed_form_recovers_any_in_limit_configuration(raw):
    q = _in_limit_configuration(raw)
    if abs(np.sin(q[4])) < 1e-6:          # wrist singular: only q4 + q6 is determined (tested separately)
        q[4] = 0.1
    positions, rotations = _poses(q)
    result = kr210_ik(positions, rotations, q_prev=q)
    assert result.status.tolist() == ["ok"] and result.reachable.all()
    assert result.position_error[0] <= 1e-9 and result.orientation_error[0] <= 1e-9
    pos, rot = _fk_errors(result.q, positions[None], rotations[None])
    assert pos[0] <= 1e-9 and rot[0] <= 1e-7
    # nearest to q_prev = q itself: the same configuration comes back (multi-turn joints exactly, not mod 2 pi)
    np.testing.assert_allclose(result.q[0], q, atol=1e-7)
    assert np.all((result.q >= KR210.lower - 1e-12) & (result.q <= KR210.upper + 1e-12))


def test_closed_form_on_2000_random_poses_matches_fk_to_1e9():
    rng = make_rng(5)
    q = rng.uniform(KR210.lower, KR210.upper, size=(2000, 6))
    positions, rotations = _poses(q)
    result = kr210_ik(positions, rotations)
    assert isinstance(result, KR210IKResult) and result.q.shape == (2000, 6)
    assert result.all_reachable and result.unreachable.size == 0
    pos, rot = _fk_errors(result.q, positions, rotations)
    assert pos.max() <= 1e-9 and rot.max() <= 1e-7
    assert result.position_error.max() <= 1e-9 and result.orientation_error.max() <= 1e-9
    assert np.all((result.q >= KR210.lower - 1e-12) & (result.q <= KR210.upper + 1e-12))


def test_every_branch_reaches_the_pose_and_the_wrist_flip_is_one_of_them():
    rng = make_rng(8)
    q = rng.uniform(KR210.lower, KR210.upper, size=(300, 6))
    positions, rotations = _poses(q)
    branches, reach, ok = kr210_ik_branches(positions, rotations)
    assert branches.shape == (300, 8, 6) and len(BRANCH_NAMES) == 8
    assert np.all(np.isnan(branches[~reach]))
    reached = forward_kinematics(KR210, branches[reach]).end_effector
    target = np.repeat(forward_kinematics(KR210, q).end_effector[:, None], 8, axis=1)[reach]
    assert np.abs(reached - target).max() <= 1e-9
    # every in-limit configuration has its wrist flip (q4 + pi, -q5, q6 + pi) among the in-limit solutions
    assert np.all(ok.sum(axis=1) >= 2) and np.all(ok.sum(axis=1) % 2 == 0)
    flipped = q + np.array([0, 0, 0, np.pi, 0, np.pi])
    flipped[:, 4] *= -1
    found = np.any(np.all(_wrapped_gap(branches, flipped[:, None]) < 1e-7, axis=2) & ok, axis=1)
    assert found.all()


def test_q_prev_selects_each_in_limit_branch():
    q = np.array([0.3, 0.2, -0.4, 0.5, 0.8, -0.6])
    positions, rotations = _poses(q)
    branches, _, ok = kr210_ik_branches(positions, rotations)
    codes = np.flatnonzero(ok[0])
    assert codes.size >= 2
    for code in codes:
        result = kr210_ik(positions, rotations, q_prev=branches[0, code])
        assert result.branch[0] == code and result.branch_names[0] == BRANCH_NAMES[code]
        assert np.all(_wrapped_gap(result.q[0], branches[0, code]) < 1e-9)


def test_closed_form_agrees_with_dls_along_a_path(kr210_model):
    qs = smooth_joint_path(n=300)
    poses = forward_kinematics(KR210, qs).end_effector
    closed = kr210_ik(poses[:, :3, 3], poses[:, :3, :3], q_prev=qs[0])
    dls = solve_ik(kr210_model, poses, q0=qs[0])
    assert closed.all_reachable and dls.all_converged
    assert closed.branch_switches.size == 0 and not closed.singular.any()
    np.testing.assert_allclose(closed.q, dls.q, atol=1e-7)
    np.testing.assert_allclose(closed.q, qs, atol=1e-9)
    # DLS started at the closed form's answer needs no iteration: it is already within 1e-9
    refined = solve_ik(kr210_model, poses[:5], q0=closed.q[0], warm_start="none")
    assert refined.all_converged and refined.iterations[0] == 0


def test_branch_choice_equals_a_greedy_loop_oracle():
    """Random poses switch branches often; the prefix scan must equal the literal waypoint loop."""
    rng = make_rng(13)
    q = rng.uniform(KR210.lower, KR210.upper, size=(400, 6))
    positions, rotations = _poses(q)
    result = kr210_ik(positions, rotations, q_prev=np.zeros(6))
    branches, _, ok = kr210_ik_branches(positions, rotations)
    single = ~((KR210.upper - KR210.lower) >= 2 * np.pi)

    def distance(a, b):   # angles for single-turn joints, chordal 2 - 2 cos for multi-turn ones
        d = np.where(single, (a - b) ** 2, 2 - 2 * np.cos(a - b))
        return d.sum(axis=-1)

    previous, expected = np.zeros(6), []
    for k in range(len(q)):
        cost = np.where(ok[k], distance(branches[k], previous), np.inf)
        expected.append(int(np.argmin(cost)))
        previous = branches[k, expected[-1]]
    assert result.branch.tolist() == expected
    assert result.branch_switches.size > 50          # the oracle comparison covered real switching


def test_wrist_singularity_is_crossed_continuously():
    s = np.linspace(0, 1, 201)
    qs = np.column_stack([0.2 + 0.1 * s, 0.1 + 0 * s, -0.3 + 0 * s, 0.4 + 0.2 * s, 0.3 - 0.6 * s, 0.1 + 0.3 * s])
    positions, rotations = _poses(qs)
    result = kr210_ik(positions, rotations, q_prev=qs[0])
    assert result.all_reachable
    assert result.singular[100] and result.singular.sum() == 1      # q5 = 0 exactly at s = 0.5
    pos, rot = _fk_errors(result.q, positions, rotations)
    assert pos.max() <= 1e-9 and rot.max() <= 1e-7
    assert np.abs(np.diff(result.q, axis=0)).max() < 0.02           # no jump through the singularity
    regular = ~result.singular
    np.testing.assert_allclose(result.q[regular], qs[regular], atol=1e-6)
    # at q5 = 0 only q4 + q6 is determined: q4 is held from the previous waypoint, q6 takes the rest
    assert result.q[100, 3] == pytest.approx(result.q[99, 3], abs=1e-12)
    assert result.q[100, 3] + result.q[100, 5] == pytest.approx(qs[100, 3] + qs[100, 5], abs=1e-9)


def test_multi_turn_joints_unwrap_along_the_path_and_wrap_only_at_their_limits():
    s = np.linspace(0, 1, 101)
    qs = np.tile([0.1, 0.2, -0.3, 0.0, 0.6, 0.0], (101, 1))
    qs[:, 3] = np.radians(150 + 60 * s)          # A4 through 180 degrees: continuous, no wrap
    qs[:, 5] = np.radians(330 + 40 * s)          # A6 up to 370 degrees: past its 350 degree limit
    positions, rotations = _poses(qs)
    result = kr210_ik(positions, rotations, q_prev=qs[0])
    assert result.all_reachable
    np.testing.assert_allclose(result.q[:, 3], qs[:, 3], atol=1e-9)
    beyond = qs[:, 5] > KR210.upper[5]
    np.testing.assert_array_equal(result.wrapped, beyond)
    np.testing.assert_allclose(result.q[~beyond, 5], qs[~beyond, 5], atol=1e-9)
    np.testing.assert_allclose(result.q[beyond, 5], qs[beyond, 5] - 2 * np.pi, atol=1e-9)
    assert result.summary()["wrapped"] == int(beyond.sum())


def test_unreachable_and_out_of_limit_waypoints_are_reported_not_raised():
    qs = smooth_joint_path(n=30)
    positions, rotations = _poses(qs)
    positions = positions.copy()
    positions[10:15] *= 5.0                      # far outside the 3 m reach
    # 2.3 m below the base: in reach, but only with the shoulder far past its -45 degree limit
    q_bad = np.radians([0.0, -180.0, -90.0, 0.0, 30.0, 0.0])
    positions[20], rotations[20] = _poses(q_bad)
    _, reach_bad, ok_bad = kr210_ik_branches(positions[20], rotations[20])
    assert reach_bad.any() and not ok_bad.any()
    result = kr210_ik(positions, rotations, q_prev=qs[0])
    assert result.status[10:15].tolist() == ["unreachable"] * 5 and result.status[20] == "out_of_limits"
    assert result.unreachable.tolist() == [10, 11, 12, 13, 14, 20]
    assert np.isnan(result.q[result.unreachable]).all() and (result.branch[result.unreachable] == -1).all()
    assert np.isnan(result.position_error[result.unreachable]).all()
    fine = result.reachable
    np.testing.assert_allclose(result.q[fine], qs[fine], atol=1e-9)   # the path resumes on its branch
    summary = result.summary()
    assert (summary["ok"], summary["unreachable"], summary["out_of_limits"]) == (24, 5, 1)


def test_tool_and_other_kr210_type_tables():
    q = make_rng(2).uniform(KR210.lower, KR210.upper, size=(50, 6))
    tool = np.eye(4)
    tool[:3, :3] = pin.rpy.rpyToMatrix(0.1, -0.2, 0.3)
    tool[:3, 3] = [0.02, -0.01, 0.25]
    poses = forward_kinematics(KR210, q).joint_frames[:, -1] @ tool
    result = kr210_ik(poses[:, :3, 3], poses[:, :3, :3], tool=tool)
    reached = forward_kinematics(KR210, result.q).joint_frames[:, -1] @ tool
    assert result.all_reachable and np.abs(reached - poses).max() <= 1e-9
    # a longer-armed variant with other offsets: the closed form reads its lengths from the table
    joints = [DHJoint(j.name, j.alpha_prev, j.a_prev * 1.3, j.d * 0.8, j.theta_offset + 0.1 * (i % 2),
                      j.lower, j.upper) for i, j in enumerate(KR210.joints)]
    variant = DHTable("kr210_variant", tuple(joints), tool=KR210.tool, end_effector="gripper")
    positions, rotations = _poses(q, variant)
    result = kr210_ik(positions, rotations, dh_table=variant)
    pos, rot = _fk_errors(result.q, positions, rotations, variant)
    assert result.all_reachable and pos.max() <= 1e-9 and rot.max() <= 1e-7


def test_wrist_centre_on_the_base_axis_holds_q1():
    rotation = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])   # gripper z along +x
    wrist_centre = np.array([0.0, 0.0, 2.5])
    position = wrist_centre + KR210.tool[2, 3] * rotation[:, 2]
    q_prev = np.array([0.7, 0.0, 0.0, 0.0, 0.5, 0.0])
    result = kr210_ik(position, rotation, q_prev=q_prev)
    assert result.status[0] == "ok" and result.singular[0]
    back = result.branch[0] >= 4                                     # q1 is free there: kept from q_prev
    assert _wrapped_gap(result.q[0, 0], 0.7 + np.pi * back) < 1e-12
    pos, rot = _fk_errors(result.q, position[None], rotation[None])
    assert pos[0] <= 1e-9 and rot[0] <= 1e-7


def test_solve_ik_kr210_is_a_drop_in_replay_solver():
    from cpnet_lab.arm import KR210, forward_kinematics, solve_ik, solve_ik_kr210
    from cpnet_lab.errors import KinematicsError
    from cpnet_lab.rng import make_rng

    rng = make_rng(7)
    q = np.linspace([0.1, 0.2, -0.2, 0.3, 0.5, 0.1], [0.4, 0.3, -0.1, 0.6, 0.8, 0.4], 50)
    q = q + rng.normal(scale=1e-4, size=q.shape)
    poses = forward_kinematics(KR210, q).end_effector
    closed = solve_ik_kr210(KR210, poses, q0=q[0])
    dls = solve_ik(KR210, poses, q0=q[0])
    assert closed.all_converged and closed.position_error.max() < 1e-9
    assert np.abs(closed.q - dls.q).max() < 1e-6
    assert closed.q.shape == dls.q.shape and closed.iterations.sum() == 0
    with pytest.raises(KinematicsError, match="full poses"):
        solve_ik_kr210(KR210, poses[:, :3, 3])
    far = poses.copy()
    far[0, :3, 3] = [10.0, 0.0, 0.0]
    result = solve_ik_kr210(KR210, far)
    assert not result.converged[0] and np.isinf(result.position_error[0]) and result.converged[1:].all()
