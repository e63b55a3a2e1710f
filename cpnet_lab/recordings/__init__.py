"""Stage 2 (paper §2.3, Alg. 1, Fig. 5, Table 1): Kinect and motion-capture readers, segmentation, the eq. (6) filter, 11-point resampling, and the Fig. 5 encoding.

Modules, in the order data flow through them: ``tidy`` (the frame table every reader returns),
``jsonstream``, ``azure`` and ``csv_readers`` (the Kinect formats), ``mocap``, ``c3d_files``,
``trc`` and ``vicon_csv`` (the motion-capture formats and their lab axes), ``readers`` (:func:`read_recording`),
``filtering`` (eq. 6), ``segmentation`` (Alg. 1, the reach, D0), ``resampling`` (11 points),
``preprocessing`` (the one-call chain), ``encoding`` (Fig. 5, Table 1) and ``raw`` (data/raw);
``plots`` draws Fig. 3, 4, 5 and the filters.  The synthetic recordings are made by the next stage,
:mod:`cpnet_lab.synthetic`, which uses this chain.
"""

from __future__ import annotations

from cpnet_lab.recordings import tidy, azure, csv_readers, mocap, c3d_files, trc, vicon_csv, readers, segmentation
from cpnet_lab.recordings.mocap import kinect_from_lab
from cpnet_lab.recordings.readers import (
    AZURE_JOINT_NAMES, KINECT_V2_JOINT_TYPES, AZURE_TO_KINECT, ARM_FROM_KINECT, COLUMNS, FORMATS,
    MOCAP_FORMATS, detect_format, read_c3d, read_trc, read_vicon_csv, write_c3d, write_trc,
    read_azure_json, read_azure_document, read_kinect_v2_csv, read_xyz_csv, read_recording,
    drop_untracked, wrist_speed, ReachSegment, segment_reach, check_gaps, rest_pose,
    relative_to_rest, arm_frames,
)
from cpnet_lab.recordings import filtering
from cpnet_lab.recordings.filtering import (
    FILTERS, mean_filter, median_filter, apply_filter,
)
from cpnet_lab.recordings import resampling
from cpnet_lab.recordings.resampling import (
    N_POINTS, RESAMPLING, resample, resample_times,
)
from cpnet_lab.recordings import preprocessing
from cpnet_lab.recordings.preprocessing import (
    ProcessedReach, process_frame, process_recording, load_trajectory, trajectories_by_choice,
)
from cpnet_lab.recordings import encoding
from cpnet_lab.recordings.encoding import (
    N_BITS, ORIGIN_TOLERANCE, PAPER_PATTERNS, PAPER_RANKING, PAPER_TABLE1, check_trajectory,
    reference_line, point_profile, encode, encoding_margins, pattern_to_string, string_to_pattern,
    all_patterns, track_data_table, paper_table1, table1_codes, choice_table,
)
from cpnet_lab.recordings import plots
from cpnet_lab.recordings.plots import plot_wrist_motion, plot_filters, plot_trajectories, plot_point_profile
from cpnet_lab.recordings import raw
from cpnet_lab.recordings.raw import raw_recording, raw_notice

__all__ = ['FORMATS', 'MOCAP_FORMATS', 'read_recording', 'detect_format', 'read_azure_json', 'read_c3d',
    'read_trc', 'read_vicon_csv', 'write_c3d', 'write_trc', 'kinect_from_lab', 'segment_reach', 'FILTERS',
    'apply_filter', 'N_POINTS', 'resample', 'ProcessedReach', 'process_recording',
    'load_trajectory', 'trajectories_by_choice', 'encode', 'point_profile', 'pattern_to_string',
    'string_to_pattern', 'PAPER_PATTERNS', 'track_data_table', 'table1_codes', 'choice_table',
    'raw_recording', 'raw_notice', 'plot_wrist_motion',
    'plot_filters', 'plot_trajectories', 'plot_point_profile']
