"""The tables and figures of notebooks 04 and 05 under their former module path.

They now live where their job is: the learner's explanation tables in
:mod:`cpnet_lab.learning.explain`, its figures in :mod:`cpnet_lab.learning.plots`,
and the comparisons with the paper's published results in
:mod:`cpnet_lab.reproduction.compare`.  Every name is re-exported unchanged.
"""

from __future__ import annotations

from cpnet_lab.learning.explain import (alg3_contributions, alg3_steps, comparisons_frame,
                                        definitions_table, flagged_rows, rule_comparison,
                                        sweep_steps)
from cpnet_lab.learning.plots import plot_cpnet, plot_g3_heatmap
from cpnet_lab.reproduction.compare import (OPTION_CHOICES, PHASE_CLASSES, PhaseMap,
                                            options_table, phase_map, plot_alpha_phase_map,
                                            plot_table2, structure_class, table2_comparison)

__all__ = [
    "PHASE_CLASSES", "OPTION_CHOICES", "structure_class", "comparisons_frame",
    "definitions_table", "plot_g3_heatmap", "plot_cpnet", "PhaseMap", "phase_map",
    "plot_alpha_phase_map", "options_table", "alg3_contributions", "alg3_steps", "flagged_rows",
    "sweep_steps", "table2_comparison", "plot_table2", "rule_comparison",
]
