"""Stage 6 (paper §4, Fig. 7): decoding the optimum into a path, baselines, human-likeness metrics, robot replay."""

from __future__ import annotations

from cpnet_lab.planning import metrics
from cpnet_lab.planning.metrics import (
    TIMINGS, DEFAULT_DURATION, DEFAULT_RATE, MINIMUM_JERK_PEAK_TO_MEAN,
    MINIMUM_JERK_DIMENSIONLESS_JERK, ARM_FROM_KINECT, SmoothPath, smooth_path, minimum_jerk,
    to_arm_frame, path_metrics, metrics_table, METRIC_CRITERIA, metric_ranks, rank_sentence,
)
from cpnet_lab.planning import core
from cpnet_lab.planning.core import (
    RECORDED_SOURCES, SIMULATED_SEED, RecordedSet, recorded_trajectories, PlanStudy, plan_study,
    RULES, DecodedPath, check_outcome, check_trajectory_set, rank_weights, decode_outcome,
    find_outcome, knn_baseline, best_ranked_baseline, hamming, KR210_HOME, RobotPath, map_to_robot,
    Replay, replay, joint_trajectory_frame, save_joint_trajectory, plot_fig7,
    plot_joint_trajectories, plot_metrics, plot_tracking_error, replay_animation,
)

__all__ = ['metrics', 'core', 'TIMINGS', 'DEFAULT_DURATION', 'DEFAULT_RATE', 'MINIMUM_JERK_PEAK_TO_MEAN', 'MINIMUM_JERK_DIMENSIONLESS_JERK', 'ARM_FROM_KINECT', 'SmoothPath', 'smooth_path', 'minimum_jerk', 'to_arm_frame', 'path_metrics', 'metrics_table', 'METRIC_CRITERIA', 'metric_ranks', 'rank_sentence', 'RECORDED_SOURCES', 'SIMULATED_SEED', 'RecordedSet', 'recorded_trajectories', 'PlanStudy', 'plan_study', 'RULES', 'DecodedPath', 'check_outcome', 'check_trajectory_set', 'rank_weights', 'decode_outcome', 'find_outcome', 'knn_baseline', 'best_ranked_baseline', 'hamming', 'KR210_HOME', 'RobotPath', 'map_to_robot', 'Replay', 'replay', 'joint_trajectory_frame', 'save_joint_trajectory', 'plot_fig7', 'plot_joint_trajectories', 'plot_metrics', 'plot_tracking_error', 'replay_animation']
