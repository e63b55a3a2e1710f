"""Stage 3: the CP-net itself (Definitions of §3): variables, CPTs, dominance, I/O and drawing.

Examples
--------
>>> from cpnet_lab.cpnet import CPNet, random_cpnet
>>> net = random_cpnet(40, max_parents=2, seed=1)
>>> best = net.optimal_outcome()
>>> worst = {v: 1 - x for v, x in best.items()}
>>> net.compare(best, worst) in ("better", "incomparable")
True
"""

from __future__ import annotations

from cpnet_lab.errors import DominanceUndecided
from cpnet_lab.cpnet import tables, ordering, dominance, display, network
from cpnet_lab.cpnet.network import CPNet
from cpnet_lab.cpnet.tables import MAX_CPT_ROWS
from cpnet_lab.cpnet.ordering import MAX_RANKED_OUTCOMES, MAX_EXHAUSTIVE_OUTCOMES
from cpnet_lab.cpnet.dominance import DEFAULT_MAX_VISITED, DEFAULT_MAX_SECONDS
from cpnet_lab.cpnet import random_nets
from cpnet_lab.cpnet.random_nets import random_cpnet
from cpnet_lab.cpnet import io
from cpnet_lab.cpnet.io import (
    read_json_dict, write_json_dict, read_xml_dict, write_xml_dict, net_from_file,
)
from cpnet_lab.cpnet import draw
from cpnet_lab.cpnet.draw import cpt_table, condition_text, preference_text

__all__ = ['CPNet', 'random_cpnet', 'DominanceUndecided', 'cpt_table', 'net_from_file',
    'read_json_dict', 'write_json_dict', 'read_xml_dict', 'write_xml_dict']
