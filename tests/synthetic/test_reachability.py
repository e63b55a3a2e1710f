"""The reachability check's closed-form wrist IK: the arm's own kinematics, and the numerical IK's answer."""

import numpy as np
import pytest

from cpnet_lab import arm
from cpnet_lab.rng import make_rng
from cpnet_lab.synthetic import plan
from cpnet_lab.synthetic.reachability import arm_reachable, wrist_joint_angles
from cpnet_lab.synthetic.sensor import _arm_lengths, rest_wrist


def _limits():
    joints = arm.HUMAN_ARM.joints[:3]
    return np.array([float(j.lower) for j in joints]), np.array([float(j.upper) for j in joints])


def test_closed_form_angles_put_the_wrist_where_forward_kinematics_does():
    rng = make_rng(10)
    lower, upper = _limits()
    q = np.zeros((500, 6))
    q[:, :3] = rng.uniform(lower, upper, size=(500, 3))
    wrist = arm.forward_kinematics(arm.HUMAN_ARM, q).position
    angles, inside = wrist_joint_angles(wrist)
    assert inside.all()
    again = np.zeros_like(q)
    again[:, :3] = angles
    assert np.abs(arm.forward_kinematics(arm.HUMAN_ARM, again).position - wrist).max() < 1e-12
    assert np.abs(angles - q[:, :3]).max() < 1e-7          # the same angles (q3 > 0: one solution)


def test_closed_form_refuses_what_the_limits_or_the_lengths_forbid():
    lower, upper = _limits()
    # (beyond q2's upper limit the mirror branch pi - q2, with q1 turned, reaches the same point: not here)
    for k, beyond in ((0, lower[0] - 0.05), (1, lower[1] - 0.05), (2, upper[2] + 0.05)):
        q = np.array([0.3, 0.2, 0.9, 0.0, 0.0, 0.0])
        q[k] = beyond
        assert not wrist_joint_angles(arm.forward_kinematics(arm.HUMAN_ARM, q).position[None])[1][0]
    assert not wrist_joint_angles(1.01 * rest_wrist()[None])[1][0]


def test_every_closed_form_witness_is_reached_by_the_numerical_ik():
    """On a grid of targets in the arm's shell (in a shuffled order, the worst for warm starts) and along
    a planned reach, every position with a closed-form solution is one the numerical IK reaches."""
    upper, fore = _arm_lengths()
    rng = make_rng(11)
    directions = rng.normal(size=(400, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    radii = rng.uniform(abs(upper - fore) + 0.05, upper + fore, 400)
    grid = directions * radii[:, None]
    path = plan.plan_reach("001110111").wrist[::3]
    for targets in (grid, path):
        _, witness = wrist_joint_angles(targets)
        result = arm.solve_ik(arm.HUMAN_ARM, targets, q0=np.zeros(arm.HUMAN_ARM.nq), tol=1e-4, seed=0)
        reached = np.asarray(result.converged, bool) | (np.asarray(result.position_error) <= 1e-3)
        assert reached[witness].all()
        assert witness.any()
    assert witness.all() and arm_reachable(path).all()
    assert 50 < int(wrist_joint_angles(grid)[1].sum()) < 400          # both kinds on the grid


@pytest.mark.parametrize("use_ik", [True, False])
def test_arm_reachable_still_checks_the_shell(use_ik):
    d0 = rest_wrist()
    assert arm_reachable(np.stack([d0, 0.5 * d0, 1.01 * d0, 0.01 * d0]), use_ik=use_ik).tolist() == [
        True, True, False, False]
