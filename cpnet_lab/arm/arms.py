"""The two arms of the series as modified D–H tables: the human arm of Fig. 1 and the KUKA KR210.

:data:`HUMAN_ARM` is the paper's 6-DOF arm (§2.1) with anthropometric lengths
and normal ranges of motion; :data:`KR210` is the robot the paper compares it
with, as published in the Udacity RoboND kinematics project.  Base frames:
the right shoulder joint centre (x forward, y left, z up) for the arm, the
robot base (z up) for the KR210.  Units: metres and radians.

Examples
--------
>>> from cpnet_lab.arm import HUMAN_ARM, KR210
>>> HUMAN_ARM.joint_names, KR210.end_effector
(('q1', 'q2', 'q3', 'q4', 'q5', 'q6'), 'gripper')
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.arm.dh import DHJoint, DHTable
from cpnet_lab.errata import Erratum

__all__ = ["HUMAN_ARM", "KR210", "SUBJECT_STATURE", "UPPER_ARM_LENGTH", "FOREARM_LENGTH", "HAND_LENGTH",
           "ERRATA"]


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


ERRATA = (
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
