"""Stage 1 (paper §2.1–2.2): the 6-DOF human arm and the KR210, modified D–H kinematics on Pinocchio, IK, drawing."""

from __future__ import annotations

from cpnet_lab.arm import kinematics
from cpnet_lab.arm.kinematics import (
    DHJoint, DHTable, FKResult, dh_transform, forward_kinematics, build_model,
    end_effector_frame_id, sample_workspace, pinocchio_agreement, check_configuration, IKResult,
    solve_ik, solve_ik_numpy, geometric_jacobian, manipulability, HUMAN_ARM, KR210,
)
from cpnet_lab.arm import drawing
from cpnet_lab.arm.drawing import (
    new_3d_axes, draw_arm, draw_dh_frames, draw_workspace, set_equal_aspect,
)

__all__ = ['kinematics', 'drawing', 'DHJoint', 'DHTable', 'FKResult', 'dh_transform', 'forward_kinematics', 'build_model', 'end_effector_frame_id', 'sample_workspace', 'pinocchio_agreement', 'check_configuration', 'IKResult', 'solve_ik', 'solve_ik_numpy', 'geometric_jacobian', 'manipulability', 'HUMAN_ARM', 'KR210', 'new_3d_axes', 'draw_arm', 'draw_dh_frames', 'draw_workspace', 'set_equal_aspect']
