"""Stage 4 (paper §3, Definitions 1–5, Alg. 2, Alg. 3): the preference database and CP-net learning.

Modules, in the order the learner uses them:

* :mod:`~cpnet_lab.learning.preferences` -- the database of comparisons;
* :mod:`~cpnet_lab.learning.options` -- the readings the text leaves open;
* :mod:`~cpnet_lab.learning.exact` -- exact threshold tests on ratios of counts;
* :mod:`~cpnet_lab.learning.definitions` -- Definitions 1-5 and Alg. 2 as loops (the oracle);
* :mod:`~cpnet_lab.learning.counts` -- Alg. 2 on counts, and the alpha phase map;
* :mod:`~cpnet_lab.learning.structure` -- Alg. 2's result and its edge drawing;
* :mod:`~cpnet_lab.learning.alg3` -- the CPTs and the forward sweep;
* :mod:`~cpnet_lab.learning.learner` -- ``learn``, ``learn_cpnet``, ``table2``;
* :mod:`~cpnet_lab.learning.explain`, :mod:`~cpnet_lab.learning.plots` -- tables and figures
  that show the steps;
* :mod:`~cpnet_lab.learning.errata` -- what the text leaves open, with the chosen readings.

Examples
--------
>>> from cpnet_lab.learning import PreferenceDatabase, learn_cpnet
>>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
>>> learn_cpnet(db, 0.5, 0.6).diagnostics.optimum_string
'100'
"""

from __future__ import annotations

from cpnet_lab.learning import preferences
from cpnet_lab.learning.preferences import (
    PASSING_POINTS, PreferenceDatabase, as_outcome, outcome_string,
)
from cpnet_lab.learning import exact, options
from cpnet_lab.learning.exact import exact_threshold
from cpnet_lab.learning.options import (
    LearningOptions, OPTION_CHOICES, resolve_options, options_frame,
)
from cpnet_lab.learning import structure, definitions, counts, alg3, learner, explain, plots
from cpnet_lab.learning.structure import Structure, structure_label, edge_set
from cpnet_lab.learning.definitions import (
    value_pairs, value_pair_subset, unconditional_evidence, conditional_subset,
    conditional_evidence, g1, g2, g3, learn_structure_loop,
)
from cpnet_lab.learning.counts import (
    EvidenceCounts, learn_structure, alpha_phase_map, alpha_phase_map_loop,
)
from cpnet_lab.learning.alg3 import (
    CPTRow, CPTResult, SUM_KEYS, learn_cpt, row_preference, topological_order, optimal_sweep,
)
from cpnet_lab.learning.learner import Learned, learn, build_cpnet, learn_cpnet, table2
from cpnet_lab.learning.explain import (
    comparisons_frame, definitions_table, alg3_contributions, alg3_steps, flagged_rows,
    sweep_steps, rule_comparison, majority_rule_cases, SUM_COLUMNS,
)
from cpnet_lab.learning.plots import plot_g3_heatmap, plot_cpnet

__all__ = [
    'preferences', 'exact', 'options', 'structure', 'definitions', 'counts', 'alg3', 'learner',
    'explain', 'plots',
    'PASSING_POINTS', 'PreferenceDatabase', 'as_outcome', 'outcome_string',
    'exact_threshold', 'LearningOptions', 'OPTION_CHOICES', 'resolve_options', 'options_frame',
    'Structure', 'structure_label', 'edge_set',
    'value_pairs', 'value_pair_subset', 'unconditional_evidence', 'conditional_subset',
    'conditional_evidence', 'g1', 'g2', 'g3', 'learn_structure_loop',
    'EvidenceCounts', 'learn_structure', 'alpha_phase_map', 'alpha_phase_map_loop',
    'CPTRow', 'CPTResult', 'SUM_KEYS', 'learn_cpt', 'row_preference', 'topological_order',
    'optimal_sweep',
    'Learned', 'learn', 'build_cpnet', 'learn_cpnet', 'table2',
    'comparisons_frame', 'definitions_table', 'alg3_contributions', 'alg3_steps', 'flagged_rows',
    'sweep_steps', 'rule_comparison', 'majority_rule_cases', 'SUM_COLUMNS',
    'plot_g3_heatmap', 'plot_cpnet',
]
