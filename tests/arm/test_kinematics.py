"""D–H kinematics (eq. 1–2), the two arms, and the Pinocchio model built from the tables."""

import numpy as np
import pinocchio as pin
import pytest

from cpnet_lab import arm as kin
from cpnet_lab.errors import CpnetLabError, JointLimitError, KinematicsError
from cpnet_lab.rng import make_rng


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _t(x=0.0, z=0.0):
    out = np.eye(4)
    out[0, 3], out[2, 3] = x, z
    return out


@pytest.mark.parametrize("alpha, a, d, theta", [(0.3, 0.5, -0.2, 1.1), (-np.pi / 2, 0.35, 0.0, -2.0),
                                                (np.pi / 2, -0.054, 1.5, 0.0)])
def test_dh_transform_is_the_modified_convention(alpha, a, d, theta):
    expected = _rx(alpha) @ _t(x=a) @ _rz(theta) @ _t(z=d)
    got = kin.dh_transform(alpha, a, d, theta)
    np.testing.assert_allclose(got, expected, atol=1e-15)
    # The erratum of eq. (1): the top-right entry is the link length a, not the twist alpha.
    assert got[0, 3] == pytest.approx(a)


def test_dh_transform_batches_over_theta():
    thetas = np.linspace(-3, 3, 7)
    batch = kin.dh_transform(0.2, 0.1, 0.3, thetas)
    assert batch.shape == (7, 4, 4)
    for t, m in zip(thetas, batch):
        np.testing.assert_allclose(m, kin.dh_transform(0.2, 0.1, 0.3, t))


def test_dh_transform_rejects_non_finite():
    with pytest.raises(KinematicsError, match="theta"):
        kin.dh_transform(0.0, 0.0, 0.0, np.nan)
    with pytest.raises(KinematicsError, match="a_prev"):
        kin.dh_transform(0.0, np.inf, 0.0, 0.0)


def test_kr210_home_position():
    fk = kin.forward_kinematics(kin.KR210, np.zeros(6))
    np.testing.assert_allclose(fk.position, [2.153, 0.0, 1.946], atol=1e-9)
    # gripper points along +x at home (tool z axis)
    np.testing.assert_allclose(fk.end_effector[:3, 2], [1, 0, 0], atol=1e-12)


def test_human_arm_rest_pose_and_directions():
    arm = kin.HUMAN_ARM
    length = kin.UPPER_ARM_LENGTH + kin.FOREARM_LENGTH
    assert kin.UPPER_ARM_LENGTH == pytest.approx(0.2832, abs=5e-4)
    assert kin.FOREARM_LENGTH == pytest.approx(0.2703, abs=5e-4)
    np.testing.assert_allclose(kin.forward_kinematics(arm, np.zeros(6)).position, [0, 0, -length], atol=1e-12)
    flexed = np.zeros(6)
    flexed[0] = np.pi / 2                      # shoulder flexion 90°: arm straight forward
    np.testing.assert_allclose(kin.forward_kinematics(arm, flexed).position, [length, 0, 0], atol=1e-12)
    elbow = np.zeros(6)
    elbow[2] = np.pi / 2                       # elbow 90°: forearm forward
    np.testing.assert_allclose(kin.forward_kinematics(arm, elbow).position,
                               [kin.FOREARM_LENGTH, 0, -kin.UPPER_ARM_LENGTH], atol=1e-12)
    rotated = elbow.copy()
    rotated[1] = np.pi / 4                     # external rotation swings the forearm outward (-y)
    assert kin.forward_kinematics(arm, rotated).position[1] < -0.1


def test_wrist_position_depends_on_q1_to_q3_only():
    rng = make_rng(1)
    q = rng.uniform(kin.HUMAN_ARM.lower, kin.HUMAN_ARM.upper, size=(50, 6))
    q2 = q.copy()
    q2[:, 3:] = rng.uniform(kin.HUMAN_ARM.lower[3:], kin.HUMAN_ARM.upper[3:], size=(50, 3))
    np.testing.assert_allclose(kin.forward_kinematics(kin.HUMAN_ARM, q).position,
                               kin.forward_kinematics(kin.HUMAN_ARM, q2).position, atol=1e-12)


def test_forward_kinematics_batch_matches_single():
    rng = make_rng(2)
    q = rng.uniform(kin.KR210.lower, kin.KR210.upper, size=(5, 6))
    batch = kin.forward_kinematics(kin.KR210, q)
    assert batch.end_effector.shape == (5, 4, 4)
    assert batch.joint_frames.shape == (5, 6, 4, 4)
    assert batch.joint_positions.shape == (5, 8, 3)
    for i in range(5):
        single = kin.forward_kinematics(kin.KR210, q[i])
        np.testing.assert_allclose(batch.end_effector[i], single.end_effector)


@pytest.mark.parametrize("arm", [kin.HUMAN_ARM, kin.KR210], ids=["human_arm", "kr210"])
def test_pinocchio_model_matches_numpy_fk(arm):
    model = kin.build_model(arm)
    data = model.createData()
    assert model.nq == arm.nq
    np.testing.assert_allclose(model.lowerPositionLimit, arm.lower)
    np.testing.assert_allclose(model.upperPositionLimit, arm.upper)
    frame = kin.end_effector_frame_id(model, arm)
    rng = make_rng(3)
    qs = rng.uniform(arm.lower, arm.upper, size=(1000, arm.nq))
    ours = kin.forward_kinematics(arm, qs)
    worst = 0.0
    for q, pose, frames in zip(qs, ours.end_effector, ours.joint_frames):
        pin.framesForwardKinematics(model, data, q)
        worst = max(worst, np.abs(data.oMf[frame].homogeneous - pose).max())
        for j in range(arm.nq):
            worst = max(worst, np.abs(data.oMi[j + 1].homogeneous - frames[j]).max())
    assert worst < 1e-12


def test_pinocchio_agreement_reports_tiny_errors():
    report = kin.pinocchio_agreement(kin.KR210, n=50, seed=0)
    assert report["n"] == 50
    assert report["max_end_effector_error"] < 1e-12 and report["max_joint_frame_error"] < 1e-12
    with pytest.raises(KinematicsError):
        kin.pinocchio_agreement(kin.KR210, n=0)


def test_table_from_rows_and_its_errors():
    rows = [{"alpha_prev": 0.0, "a_prev": 0.0, "d": 0.5}, {"alpha_prev": np.pi / 2, "a_prev": 0.3, "d": 0.0,
                                                          "lower": -1.0, "upper": 1.0}]
    table = kin.DHTable.from_rows(rows, name="two_link")
    assert table.joint_names == ("q1", "q2") and table.nq == 2
    assert list(table.to_frame().columns)[:3] == ["alpha_prev (deg)", "a_prev (m)", "d (m)"]
    with pytest.raises(KinematicsError, match=r"row 1 .* missing field\(s\) \['d'\]"):
        kin.DHTable.from_rows([rows[0], {"alpha_prev": 0.0, "a_prev": 0.1}])
    with pytest.raises(KinematicsError, match="unknown field"):
        kin.DHTable.from_rows([{**rows[0], "theta": 1.0}])
    with pytest.raises(KinematicsError, match="finite"):
        kin.DHTable.from_rows([{**rows[0], "d": float("nan")}])
    with pytest.raises(KinematicsError, match="lower limit"):
        kin.DHTable.from_rows([{**rows[0], "lower": 1.0, "upper": 0.0}])
    with pytest.raises(KinematicsError, match="no joints"):
        kin.DHTable.from_rows([])


def test_bad_configurations_are_named():
    with pytest.raises(KinematicsError, match=r"shape \(6,\)"):
        kin.forward_kinematics(kin.KR210, np.zeros(5))
    with pytest.raises(KinematicsError, match="NaN"):
        kin.forward_kinematics(kin.KR210, [0, 0, np.nan, 0, 0, 0])
    with pytest.raises(KinematicsError, match="numeric"):
        kin.forward_kinematics(kin.KR210, ["a"] * 6)
    q = np.zeros(6)
    q[1] = np.radians(100)
    kin.forward_kinematics(kin.KR210, q)             # limits not enforced by default
    with pytest.raises(JointLimitError, match=r"joint q2 = 1\.745.* outside its limits"):
        kin.forward_kinematics(kin.KR210, q, enforce_limits=True)
    with pytest.raises(CpnetLabError):
        kin.forward_kinematics("kr210", q)


def test_sample_workspace_is_seeded_and_bounded():
    a = kin.sample_workspace(kin.HUMAN_ARM, 200, seed=5)
    b = kin.sample_workspace(kin.HUMAN_ARM, 200, seed=5)
    assert a.shape == (200, 3)
    np.testing.assert_array_equal(a, b)
    assert np.all(np.linalg.norm(a, axis=1) <= kin.UPPER_ARM_LENGTH + kin.FOREARM_LENGTH + 1e-12)
    with pytest.raises(KinematicsError):
        kin.sample_workspace(kin.HUMAN_ARM, 0)


def test_errata_sit_in_the_modules_they_concern():
    from cpnet_lab import errata

    table = errata.table("arm")
    assert table.loc["kinematics-eq1-top-right", "module"] == "arm.dh"
    assert table.loc["kinematics-human-arm-dh", "module"] == "arm.arms"
    assert table.loc["kinematics-wrist-end-effector", "module"] == "arm.arms"
    assert errata.pipeline_modules()[0].startswith("arm")


_ROW = {"alpha_prev": 0.0, "a_prev": 0.1, "d": 0.0}


@pytest.mark.parametrize("call, fragment", [
    (lambda: kin.dh_transform("a", 0, 0, 0), "alpha_prev"),
    (lambda: kin.dh_transform(np.array([0.0, 1.0]), 0, 0, 0), "alpha_prev"),
    (lambda: kin.dh_transform(0, True, 0, 0), "a_prev"),
    (lambda: kin.dh_transform(0, 0, None, 0), "'d'|: d "),
    (lambda: kin.dh_transform(0, 0, 0, "x"), "theta"),
    (lambda: kin.dh_transform(0, 0, 0, [[0.0], [1.0, 2.0]]), "theta"),
    (lambda: kin.dh_transform(0, 0, 0, True), "theta"),
    (lambda: kin.DHTable.from_rows([{**_ROW, "velocity_limit": "x"}]), "velocity_limit"),
    (lambda: kin.DHTable.from_rows([{**_ROW, "lower": "x"}]), "lower"),
    (lambda: kin.DHTable.from_rows(5), "sequence of mappings"),
    (lambda: kin.DHTable.from_rows(_ROW), "sequence of mappings"),
    (lambda: kin.DHTable.from_rows([_ROW], tool="x"), "tool"),
    (lambda: kin.DHTable.from_rows([_ROW], tool=np.eye(3)), r"tool must have shape \(4, 4\)"),
    (lambda: kin.DHTable.from_rows([_ROW], name=7), "'name'"),
    (lambda: kin.DHTable("arm", joints=5), "joints"),
    (lambda: kin.DHJoint("q1", alpha_prev=True, a_prev=0.0, d=0.0), "alpha_prev"),
    (lambda: kin.DHJoint(3, alpha_prev=0.0, a_prev=0.0, d=0.0), "name"),
    (lambda: kin.DHJoint("q1", alpha_prev=0.0, a_prev=0.0, d=0.0, description=4), "description"),
])
def test_bad_kinematic_input_raises_kinematics_error_naming_the_field(call, fragment):
    with pytest.raises(KinematicsError, match=fragment):
        call()


def test_dh_joint_fields_are_stored_as_floats():
    joint = kin.DHJoint("q1", alpha_prev=1, a_prev=np.int64(2), d=0, velocity_limit=3)
    assert all(type(getattr(joint, f)) is float
               for f in ("alpha_prev", "a_prev", "d", "theta_offset", "lower", "upper", "velocity_limit"))
    assert kin.dh_transform(np.float32(0.5), 1, 0, 0.2) == pytest.approx(kin.dh_transform(0.5, 1.0, 0.0, 0.2))


def _label_screen_positions(ax):
    from cpnet_lab.arm.drawing import _screen_basis

    basis = _screen_basis(ax)
    return {t.get_text(): np.array(t.get_position_3d()) @ basis.T for t in ax.texts}


def test_arm_and_frame_labels_do_not_overlap_and_axes_are_explained():
    import matplotlib.pyplot as plt
    from cpnet_lab.arm.drawing import draw_arm, draw_dh_frames, new_3d_axes

    q = np.radians([60.0, 20.0, 70.0, 30.0, 10.0, 0.0])
    fig = plt.figure()
    ax = new_3d_axes(fig, elev=15, azim=-50)
    draw_arm(ax, kin.HUMAN_ARM, q)
    spots = _label_screen_positions(ax)
    assert sorted(spots) == [f"q{i}" for i in range(1, 7)]
    joints = kin.forward_kinematics(kin.HUMAN_ARM, q).joint_positions
    from cpnet_lab.arm.drawing import _screen_basis
    flat_joints = joints @ _screen_basis(ax).T
    names = sorted(spots)
    gaps = [np.linalg.norm(spots[a] - spots[b]) for i, a in enumerate(names) for b in names[i + 1:]]
    assert min(gaps) > 0.02                     # m on screen: q2/q3 and q4..q6 no longer coincide
    assert all(np.min(np.linalg.norm(flat_joints - p, axis=1)) > 0.02 for p in spots.values())
    assert all(t.get_zorder() > 100 for t in ax.texts)   # above the depth-sorted shoulder marker

    ax2 = new_3d_axes(fig, 122)
    draw_dh_frames(ax2, kin.HUMAN_ARM, q)
    assert sorted(t.get_text() for t in ax2.texts) == ["{0}{1}", "{2}{3}", "{4}{5}{6} wrist"]
    assert [t.get_text() for t in ax2.get_legend().get_texts()] == ["x axis", "y axis", "z axis"]
    plt.close(fig)


def test_drawing_input_errors_are_named():
    import matplotlib.pyplot as plt
    from cpnet_lab.arm.drawing import draw_arm, draw_workspace, new_3d_axes, set_equal_aspect
    from cpnet_lab.errors import InputError

    fig = plt.figure()
    ax = new_3d_axes(fig)
    with pytest.raises(InputError, match="workspace points"):
        draw_workspace(ax, "abc")
    with pytest.raises(InputError, match="points"):
        set_equal_aspect(ax, [[0.0, 1.0]])
    with pytest.raises(InputError, match="joint angles q"):
        draw_arm(ax, kin.HUMAN_ARM, "abcdef")
    plt.close(fig)


@pytest.mark.parametrize("table", [kin.HUMAN_ARM, kin.KR210])
def test_tip_poses_equal_forward_kinematics(table):
    q = make_rng(4).uniform(table.lower, table.upper, size=(200, table.nq))
    rotations, positions = kin.tip_poses(table, q)
    fk = kin.forward_kinematics(table, q)
    np.testing.assert_allclose(positions, fk.position, atol=1e-14)
    np.testing.assert_allclose(rotations, fk.end_effector[:, :3, :3], atol=1e-14)
    tool = np.eye(4)
    tool[:3, 3] = [0.1, -0.2, 0.05]
    tool[:3, :3] = pin.rpy.rpyToMatrix(0.3, 0.2, -0.1)
    rotations, positions = kin.tip_poses(table, q, tool)
    expected = fk.joint_frames[:, -1] @ tool
    np.testing.assert_allclose(positions, expected[:, :3, 3], atol=1e-14)
    np.testing.assert_allclose(rotations, expected[:, :3, :3], atol=1e-14)
    with pytest.raises(KinematicsError, match=r"shape \(N, 6\)"):
        kin.tip_poses(table, q[0])
