"""Stage 4 (paper §3, Definitions 1–5, Alg. 2, Alg. 3): the preference database and CP-net learning."""

from __future__ import annotations

from cpnet_lab.learning import preferences
from cpnet_lab.learning.preferences import (
    PASSING_POINTS, PreferenceDatabase, as_outcome, outcome_string,
)
from cpnet_lab.learning import core
from cpnet_lab.learning.core import (
    LearningOptions, EvidenceCounts, Structure, CPTRow, CPTResult, Learned, value_pairs,
    value_pair_subset, unconditional_evidence, conditional_subset, conditional_evidence, g1, g2,
    g3, learn_structure_loop, learn_structure, learn_cpt, optimal_sweep, learn, learn_cpnet,
    build_cpnet, table2, alpha_phase_map, alpha_phase_map_loop, structure_label,
)

__all__ = ['preferences', 'core', 'PASSING_POINTS', 'PreferenceDatabase', 'as_outcome', 'outcome_string', 'LearningOptions', 'EvidenceCounts', 'Structure', 'CPTRow', 'CPTResult', 'Learned', 'value_pairs', 'value_pair_subset', 'unconditional_evidence', 'conditional_subset', 'conditional_evidence', 'g1', 'g2', 'g3', 'learn_structure_loop', 'learn_structure', 'learn_cpt', 'optimal_sweep', 'learn', 'learn_cpnet', 'build_cpnet', 'table2', 'alpha_phase_map', 'alpha_phase_map_loop', 'structure_label']
