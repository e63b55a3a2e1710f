"""Stage 5: the paper's published results, the reconstructed data set, the one data-source loader and ``reproduce_paper``.

The α explorer's drawing (:mod:`cpnet_lab.reproduction.plots`) and widgets
(:mod:`cpnet_lab.reproduction.widgets`) are imported on their own, so
importing the stage loads neither matplotlib nor ipywidgets.
"""

from __future__ import annotations

from cpnet_lab.reproduction import published, feasibility, subject, reconstruction, search, targets, dataset
from cpnet_lab.reproduction.dataset import (
    TABLE1_OUTCOMES, TABLE1_PAIRS, FIG4, FIG6_PARENTS, TABLE2_ROWS, PAPER_OPTIMUM, OUTCOMES, NAMES,
    SCORES, JUDGMENTS, ALPHA1, ALPHA2, SEARCH_SEED, SUBJECT, database, orders_hold, reproduction_window,
    reproduction_distance, Window, Check, check_reproduction, SearchResult, search_dataset, Subject,
    human_likeness, summarise, subject_targets, RANKING_ALPHA1, RANKING_ALPHA2,
)
from cpnet_lab.reproduction import sources
from cpnet_lab.reproduction.sources import (
    SOURCES, RECORDED_SOURCES, SIMULATED_SEED, RecordedSet, recorded_trajectories, DataSet, load_data,
)
from cpnet_lab.reproduction import pipeline
from cpnet_lab.reproduction.pipeline import (
    Reproduction, reproduce_paper,
)
from cpnet_lab.reproduction import compare
from cpnet_lab.reproduction.compare import (
    PHASE_CLASSES, structure_class, PhaseMap, phase_map, options_table, table2_comparison,
    options_summary,
)
from cpnet_lab.reproduction import plots
from cpnet_lab.reproduction.plots import plot_alpha_phase_map, plot_table2


__all__ = ['reproduce_paper', 'Reproduction', 'SOURCES', 'load_data', 'DataSet',
    'recorded_trajectories', 'RecordedSet', 'database', 'ALPHA1', 'ALPHA2', 'RANKING_ALPHA1', 'RANKING_ALPHA2',
    'SUBJECT', 'PAPER_OPTIMUM',
    'FIG6_PARENTS', 'TABLE2_ROWS', 'check_reproduction', 'reproduction_window', 'human_likeness',
    'subject_targets', 'phase_map', 'options_table', 'options_summary', 'table2_comparison',
    'plot_alpha_phase_map', 'plot_table2']
