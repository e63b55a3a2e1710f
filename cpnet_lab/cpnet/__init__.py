"""Stage 3: the CP-net itself (Definitions of §3): variables, CPTs, dominance, I/O and drawing."""

from __future__ import annotations

from cpnet_lab.cpnet import network
from cpnet_lab.cpnet.network import (
    CPNet, random_cpnet, MAX_RANKED_OUTCOMES, MAX_EXHAUSTIVE_OUTCOMES,
)
from cpnet_lab.cpnet import io
from cpnet_lab.cpnet.io import (
    read_json_dict, write_json_dict, read_xml_dict, write_xml_dict, net_from_file,
)
from cpnet_lab.cpnet import draw
from cpnet_lab.cpnet.draw import (
    cpt_table, draw, condition_text, preference_text, optimal_sweep,
)

__all__ = ['network', 'io', 'draw', 'CPNet', 'random_cpnet', 'MAX_RANKED_OUTCOMES', 'MAX_EXHAUSTIVE_OUTCOMES', 'read_json_dict', 'write_json_dict', 'read_xml_dict', 'write_xml_dict', 'net_from_file', 'cpt_table', 'draw', 'condition_text', 'preference_text', 'optimal_sweep']
