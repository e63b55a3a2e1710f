"""Stage 2b (paper §2.3 protocol, Fig. 3–4, Table 1): the synthetic-recording generator, beside the reading chain.

The paper's recordings were never published; this stage makes recordings that
follow its protocol and writes ``data/raw/`` (through ``scripts/make_raw_data.py``).
It uses the arm (reachability) and the reading chain of
:mod:`cpnet_lab.recordings` (every candidate is run through
:func:`~cpnet_lab.recordings.preprocessing.process_frame` to verify its
encoding); the reading chain does not import it.

Modules: :mod:`~cpnet_lab.synthetic.plan` (minimum jerk through via points, the
reach planner, reachability), :mod:`~cpnet_lab.synthetic.sensor` (skeleton,
virtual Kinect, noise, the Azure JSON layout), :mod:`~cpnet_lab.synthetic.grid`
(the preprocessing-option grid a recording's code must survive) and
:mod:`~cpnet_lab.synthetic.simulate` (noise draws, acceptance, writing files).

Examples
--------
>>> from cpnet_lab import synthetic
>>> synthetic.FPS, len(synthetic.FULL_GRID)
(30, 24)
"""

from __future__ import annotations

from cpnet_lab.synthetic import sensor, grid, plan, simulate
from cpnet_lab.synthetic.sensor import FPS, DEFAULT_TARGET, KinectPlacement, KinectNoise, NO_NOISE, rest_wrist
from cpnet_lab.synthetic.plan import ReachPlan, minimum_jerk_through, plan_reach, arm_reachable
from cpnet_lab.synthetic.grid import (
    FULL_GRID, FILTER_GRID, MIN_MARGIN, ROBUST_ACCEPTANCE, grid_report, robustness_summary,
)
from cpnet_lab.synthetic.simulate import SimulatedRecording, simulate_reach, write_recordings, sha256

__all__ = ['simulate_reach', 'write_recordings', 'plan_reach', 'arm_reachable', 'minimum_jerk_through',
    'KinectPlacement', 'KinectNoise', 'NO_NOISE', 'ReachPlan', 'SimulatedRecording', 'FPS', 'DEFAULT_TARGET',
    'ROBUST_ACCEPTANCE', 'FULL_GRID', 'FILTER_GRID', 'MIN_MARGIN', 'grid_report', 'robustness_summary',
    'sha256']
