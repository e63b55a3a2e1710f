"""Stage 7 (beyond the paper): does the learner recover a known CP-net?

Planted CP-nets (:mod:`~cpnet_lab.validation.planted`) give a ground truth; comparisons
sampled from them train the learners of :data:`cpnet_lab.learning.LEARNERS` (the
paper's Alg. 2 + Alg. 3 and a consistency-based second learner), by name; the metrics of
:mod:`~cpnet_lab.validation.scores` score the result; :mod:`~cpnet_lab.validation.curves`
runs learning curves and :mod:`~cpnet_lab.validation.stability` leave-one-out and
bootstrap experiments on the paper's ten trajectories, and :mod:`~cpnet_lab.validation.robustness`
asks how often simulated subjects reproduce the paper.  Nets and comparisons are stored
as arrays by :mod:`cpnet_lab.learning.arrays`.  Notebook 08 tells the story.
"""

from __future__ import annotations

from cpnet_lab.validation import curves, scores, planted, stability, robustness, plots
from cpnet_lab.validation.planted import (
    DESIGNS, flip_comparisons, planted_cpnet, sample_comparisons, sample_ranking, sample_swaps,
)
from cpnet_lab.validation.scores import (
    cpt_agreement, edge_precision_recall, evaluate, optimum_hamming, pairwise_accuracy,
    structural_hamming_distance,
)
from cpnet_lab.validation.curves import curve_verdict, learning_curve
from cpnet_lab.validation.stability import (
    bootstrap_edge_frequencies, leave_one_out, paper_data,
)
from cpnet_lab.validation.robustness import robustness_study
from cpnet_lab.validation.plots import plot_edge_stability, plot_learning_curves, plot_robustness

__all__ = ['planted_cpnet', 'sample_ranking', 'sample_swaps', 'sample_comparisons',
    'flip_comparisons', 'evaluate', 'structural_hamming_distance', 'pairwise_accuracy',
    'learning_curve', 'curve_verdict', 'paper_data', 'leave_one_out', 'bootstrap_edge_frequencies',
    'robustness_study',
    'plot_learning_curves', 'plot_edge_stability', 'plot_robustness']
