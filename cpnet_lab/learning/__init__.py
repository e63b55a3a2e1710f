"""Stage 4 (paper §3, Definitions 1–5, Alg. 2, Alg. 3): the preference database and CP-net learning.

Modules, in the order the learner uses them:

* :mod:`~cpnet_lab.learning.preferences` -- the database of comparisons;
* :mod:`~cpnet_lab.learning.options` -- the readings the text leaves open;
* :mod:`~cpnet_lab.learning.exact` -- exact threshold tests on ratios of counts;
* :mod:`~cpnet_lab.learning.definitions` -- Definitions 1-5 and Alg. 2 as loops (the oracle);
* :mod:`~cpnet_lab.learning.counts` -- Alg. 2 on counts, and the alpha phase map;
* :mod:`~cpnet_lab.learning.structure` -- Alg. 2's result and its edge drawing;
* :mod:`~cpnet_lab.learning.alg3` -- the CPTs and the forward sweep;
* :mod:`~cpnet_lab.learning.learner` -- ``learn``, ``learn_cpnet``, ``table2``, and
  :class:`~cpnet_lab.learning.learner.Learner`, the shape of every learner, with
  :class:`~cpnet_lab.learning.learner.Alg2Learner`, the paper's;
* :mod:`~cpnet_lab.learning.arrays` -- comparisons and binary CP-nets as arrays;
* :mod:`~cpnet_lab.learning.consistency` -- a second learner, by consistency;
* :mod:`~cpnet_lab.learning.registry` -- every learner by name (:data:`LEARNERS`);
* :mod:`~cpnet_lab.learning.explain`, :mod:`~cpnet_lab.learning.plots` -- tables and figures
  that show the steps;
* :mod:`~cpnet_lab.learning.readings` -- what the text leaves open, with the chosen readings.

Every learner is a :class:`Learner`: parameters in the constructor, ``fit(db)`` on a
:class:`PreferenceDatabase` returning the fitted learner with ``cpnet_`` (a CPNet) and
``diagnostics_``.  Adding a learner is one module with its class and one entry in
:data:`LEARNERS`; the validation stage then evaluates it by name.

Examples
--------
>>> from cpnet_lab.learning import PreferenceDatabase, learn_cpnet
>>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
>>> learn_cpnet(db, 0.5, 0.6).diagnostics.optimum_string
'100'
>>> make_learner("alg2", alpha1=0.5, alpha2=0.6).fit(db).cpnet_.parents["P1"]
('P3',)

A toy learner (every attribute a root, preferring the value the better outcomes
hold more often), registered and run like the others:

>>> from cpnet_lab.cpnet import CPNet
>>> class MajorityLearner(Learner):
...     def __init__(self, tie=1):
...         self.tie = tie
...     def _fit(self, db):
...         wins = (db.better == 1).sum(axis=0) - (db.worse == 1).sum(axis=0)
...         best = {a: int(w > 0) if w else self.tie for a, w in zip(db.attributes, wins)}
...         net = CPNet({a: [0, 1] for a in db.attributes}, {a: [] for a in db.attributes},
...                     {a: [{"if": {}, "prefer": [b, 1 - b]}] for a, b in best.items()})
...         return net, {"wins": wins.tolist()}
>>> LEARNERS["majority"] = MajorityLearner
>>> fitted = make_learner("majority").fit(db)
>>> fitted.cpnet_.optimal_outcome(), fitted.diagnostics_["wins"]
({'P1': 1, 'P2': 1, 'P3': 0}, [2, 2, -4])
>>> del LEARNERS["majority"]
"""

from __future__ import annotations

from cpnet_lab.learning import preferences
from cpnet_lab.learning.preferences import (
    PASSING_POINTS, PreferenceDatabase, as_outcome, outcome_string,
)
from cpnet_lab.learning import exact, options
from cpnet_lab.learning.exact import exact_threshold, check_alpha
from cpnet_lab.learning.options import (
    LearningOptions, OPTION_CHOICES, resolve_options, options_frame, value_pairs,
)
from cpnet_lab.learning import structure, definitions, counts, alg3, learner, explain, plots
from cpnet_lab.learning.structure import Structure, structure_label, edge_set
from cpnet_lab.learning.definitions import (
    value_pair_subset, unconditional_evidence, conditional_subset,
    conditional_evidence, g1, g2, g3, learn_structure_loop,
)
from cpnet_lab.learning.counts import (
    EvidenceCounts, learn_structure, alpha_phase_map, alpha_phase_map_loop,
)
from cpnet_lab.learning.alg3 import (
    CPTRow, CPTResult, SUM_KEYS, learn_cpt, row_preference, topological_order, optimal_sweep,
)
from cpnet_lab.learning.learner import (
    Learned, learn, build_cpnet, learn_cpnet, table2, Learner, Alg2Learner, ALG2_DEFAULTS,
)
from cpnet_lab.learning import arrays, consistency, registry
from cpnet_lab.learning.arrays import Comparisons, TableNet, comparisons_from_database, to_preference_database
from cpnet_lab.learning.consistency import ConsistencyLearner, learn_consistent_cpnet
from cpnet_lab.learning.registry import LEARNERS, make_learner, fit_learner
from cpnet_lab.learning.explain import (
    comparisons_frame, definitions_table, alg3_contributions, alg3_steps, flagged_rows,
    sweep_steps, rule_comparison, majority_rule_cases, SUM_COLUMNS,
)
from cpnet_lab.learning.plots import plot_g3_heatmap, plot_cpnet

__all__ = ['PreferenceDatabase', 'LearningOptions', 'options_frame', 'check_alpha', 'learn_cpnet',
    'learn', 'table2', 'EvidenceCounts', 'learn_structure', 'alpha_phase_map', 'Learner',
    'Alg2Learner', 'ALG2_DEFAULTS', 'ConsistencyLearner', 'learn_consistent_cpnet', 'LEARNERS',
    'make_learner', 'fit_learner', 'Comparisons', 'TableNet', 'comparisons_frame',
    'definitions_table', 'alg3_contributions', 'alg3_steps', 'flagged_rows', 'sweep_steps',
    'rule_comparison', 'majority_rule_cases', 'SUM_KEYS', 'SUM_COLUMNS', 'plot_g3_heatmap',
    'plot_cpnet']
