"""The learner's former single module, kept as an import path while callers move to
:mod:`cpnet_lab.learning` (every name below is defined in one of its modules).

New code: ``from cpnet_lab.learning import learn_cpnet`` etc.
"""

from __future__ import annotations

from cpnet_lab.learning.alg3 import CPTResult, CPTRow, learn_cpt, optimal_sweep
from cpnet_lab.learning.counts import (EvidenceCounts, alpha_phase_map, alpha_phase_map_loop,
                                       learn_structure)
from cpnet_lab.learning.definitions import (conditional_evidence, conditional_subset, g1, g2, g3,
                                            learn_structure_loop, unconditional_evidence,
                                            value_pair_subset, value_pairs)
from cpnet_lab.learning.learner import Learned, build_cpnet, learn, learn_cpnet, table2
from cpnet_lab.learning.options import LearningOptions
from cpnet_lab.learning.structure import Structure, structure_label

__all__ = [
    "LearningOptions", "EvidenceCounts", "Structure", "CPTRow", "CPTResult", "Learned",
    "value_pairs", "value_pair_subset", "unconditional_evidence", "conditional_subset",
    "conditional_evidence", "g1", "g2", "g3", "learn_structure_loop", "learn_structure",
    "learn_cpt", "optimal_sweep", "learn", "learn_cpnet", "build_cpnet", "table2",
    "alpha_phase_map", "alpha_phase_map_loop", "structure_label",
]
