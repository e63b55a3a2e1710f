"""The arm's kinematics under one name: D–H tables, forward kinematics, the models and IK.

A namespace for code that reads ``kinematics.X``: every name is defined in a
focused module (:mod:`~cpnet_lab.arm.dh`, :mod:`~cpnet_lab.arm.arms`,
:mod:`~cpnet_lab.arm.model`, :mod:`~cpnet_lab.arm.ik`,
:mod:`~cpnet_lab.arm.closed_form`) and is also importable from
:mod:`cpnet_lab.arm` itself, the preferred spelling.

Examples
--------
>>> from cpnet_lab import arm
>>> from cpnet_lab.arm import kinematics
>>> kinematics.forward_kinematics is arm.forward_kinematics, kinematics.KR210 is arm.KR210
(True, True)
"""

from __future__ import annotations

from cpnet_lab.arm.arms import FOREARM_LENGTH, HAND_LENGTH, HUMAN_ARM, KR210, SUBJECT_STATURE, UPPER_ARM_LENGTH
from cpnet_lab.arm.dh import (DHJoint, DHTable, FKResult, check_configuration, dh_transform, forward_kinematics, tip_poses,
                              geometric_jacobian, manipulability, sample_workspace)
from cpnet_lab.arm.ik import IKResult, solve_ik, solve_ik_numpy
from cpnet_lab.arm.closed_form import BRANCH_NAMES, KR210IKResult, kr210_ik, kr210_ik_branches
from cpnet_lab.arm.model import build_model, end_effector_frame_id, pinocchio_agreement

__all__ = ["DHJoint", "DHTable", "FKResult", "dh_transform", "check_configuration", "forward_kinematics", "tip_poses",
           "geometric_jacobian", "manipulability", "sample_workspace", "build_model", "end_effector_frame_id",
           "pinocchio_agreement", "IKResult", "solve_ik", "solve_ik_numpy", "KR210IKResult", "kr210_ik", "kr210_ik_branches", "BRANCH_NAMES",
           "HUMAN_ARM", "KR210", "SUBJECT_STATURE", "UPPER_ARM_LENGTH", "FOREARM_LENGTH", "HAND_LENGTH"]
