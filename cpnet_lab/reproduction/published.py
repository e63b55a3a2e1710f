"""What §2.3 and §4 of the paper publish: Table 1, Fig. 4, Fig. 6, Table 2 and the optimum.

These are the targets a reconstructed data set must reproduce
(:mod:`cpnet_lab.reproduction.feasibility` checks them).

Examples
--------
>>> from cpnet_lab.reproduction import published
>>> published.PAPER_OPTIMUM
'000001111'
>>> published.orders_hold(["000000111", "000001111", "111111111", "111110000", "111100000"])
[]
"""

from __future__ import annotations

from typing import Sequence

from cpnet_lab.errata import Erratum
from cpnet_lab.learning import as_outcome, outcome_string

__all__ = ["TABLE1_OUTCOMES", "TABLE1_PAIRS", "FIG4", "FIG4_ORDER", "FIG6_PARENTS", "TABLE2_ROWS",
           "PAPER_OPTIMUM", "REQUIRED_ORDERS", "orders_hold", "ERRATA"]

#: Table 1's outcomes (digit strings P1..P9).
TABLE1_OUTCOMES = ("000000111", "000001111", "111111111", "111110000", "111100000")
#: Table 1's comparisons T_gi > T_bi (Table 1 as printed, T_g2 = 000001111).
TABLE1_PAIRS = (("000000111", "111111111"), ("000001111", "111110000"),
                ("111111111", "111100000"))
#: Fig. 4's three trajectories.
FIG4 = {"T1": "000000111", "T2": "111110000", "T3": "111111111"}
#: Fig. 4's order, best first: T1 > T3 > T2.
FIG4_ORDER = ("T1", "T3", "T2")
#: Fig. 6: P7, P8, P9 -> P6 -> P1..P5.
FIG6_PARENTS = {"P1": ["P6"], "P2": ["P6"], "P3": ["P6"], "P4": ["P6"], "P5": ["P6"],
                "P6": ["P7", "P8", "P9"], "P7": [], "P8": [], "P9": []}
#: Table 2's nine printed rows: (variable, condition, preferred value).
TABLE2_ROWS = (
    ("P7", {}, 1), ("P8", {}, 1), ("P9", {}, 1),
    ("P6", {"P7": 1, "P8": 1, "P9": 1}, 1),
    ("P1", {"P6": 1}, 0), ("P2", {"P6": 1}, 0), ("P3", {"P6": 1}, 0),
    ("P4", {"P6": 1}, 0), ("P5", {"P6": 1}, 0),
)
#: The optimum of §4 with the missing ninth digit restored (see ERRATA).
PAPER_OPTIMUM = "000001111"
#: Every (better, worse) comparison the paper prints: Table 1's three and Fig. 4's T1 > T3 > T2.
REQUIRED_ORDERS = tuple(dict.fromkeys(
    list(TABLE1_PAIRS) + [(FIG4[a], FIG4[b]) for a, b in zip(FIG4_ORDER, FIG4_ORDER[1:])]))


def orders_hold(source) -> list[str]:
    """The printed comparisons (Table 1, Fig. 4) a data set contradicts or lacks (empty if none).

    Parameters
    ----------
    source : sequence of outcomes or PreferenceDatabase
        A best-first ranking, or a database of judgments (each required pair
        must be judged the paper's way).

    Returns
    -------
    list of str
        One description per violated or missing comparison.

    Examples
    --------
    >>> orders_hold(["111111111", "000000111"])[0]
    '000000111 must rank above 111111111'
    """
    if hasattr(source, "pairs"):
        judged = set(source.pairs())
        problems = []
        for better, worse in REQUIRED_ORDERS:
            if (better, worse) not in judged:
                problems.append(f"{better} is not judged better than {worse}"
                                if (worse, better) in judged else f"{better} vs {worse} not judged")
        return problems
    position = {outcome_string(as_outcome(o, 9, f"ranking[{i}]")): i for i, o in enumerate(source)}
    problems = []
    for better, worse in REQUIRED_ORDERS:
        if better not in position or worse not in position:
            problems.append(f"{better} or {worse} missing")
        elif position[better] > position[worse]:
            problems.append(f"{better} must rank above {worse}")
    return problems


ERRATA = (
    Erratum(
        key="dataset-optimum-eight-digits",
        where="§4, the optimal preference model",
        kind="erratum",
        paper="The optimum is printed with 8 digits: [0, 0, 0, 0, 0, 1, 1, 1].",
        ours="The optimum is 000001111 (nine digits, P1..P9).",
        why="Table 2's forward sweep gives P7 = P8 = P9 = 1, then P6 = 1, then P1..P5 = 0: "
            "five 0s and four 1s; one 1 was lost in print.",
    ),
    Erratum(
        key="dataset-optimum-sampled",
        where="Abstract and §1 ('the optimal trajectory ... even it not been sampled'), Table 1 vs §4",
        kind="erratum",
        paper="The abstract claims the optimum is obtained 'even it not been sampled', but the "
              "optimum 000001111 is Table 1's T_g2, a sampled trajectory.",
        ours="The reconstructed data set keeps Table 1, so it contains 000001111. Notebook 06 "
             "checks the claim on the data (planning.PlanStudy.claims() reports whether the "
             "optimum's code is among the recordings) instead of assuming it.",
        why="Both statements cannot hold for the paper's data; Table 1 is data, the abstract a "
            "claim. The claim may hold in general, but the paper's one example does not show it.",
    ),
)
