"""Stage 7 (beyond the paper): planted CP-nets, a consistency-based learner and stability experiments."""

from __future__ import annotations

from cpnet_lab.validation import learners
from cpnet_lab.validation.learners import (
    TableNet, Comparisons, learn_consistent_cpnet,
)
from cpnet_lab.validation import experiments
from cpnet_lab.validation.experiments import (
    planted_cpnet, sample_ranking, sample_swaps, sample_comparisons, flip_comparisons,
    to_preference_database, comparisons_from_database, structural_hamming_distance,
    edge_precision_recall, cpt_agreement, pairwise_accuracy, optimum_hamming, evaluate, LEARNERS,
    ALG2_DEFAULTS, learn, paper_data, learning_curve, leave_one_out, bootstrap_edge_frequencies,
    plot_learning_curves, plot_edge_stability,
)

__all__ = ['learners', 'experiments', 'TableNet', 'Comparisons', 'learn_consistent_cpnet', 'planted_cpnet', 'sample_ranking', 'sample_swaps', 'sample_comparisons', 'flip_comparisons', 'to_preference_database', 'comparisons_from_database', 'structural_hamming_distance', 'edge_precision_recall', 'cpt_agreement', 'pairwise_accuracy', 'optimum_hamming', 'evaluate', 'LEARNERS', 'ALG2_DEFAULTS', 'learn', 'paper_data', 'learning_curve', 'leave_one_out', 'bootstrap_edge_frequencies', 'plot_learning_curves', 'plot_edge_stability']
