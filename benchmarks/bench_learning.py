"""Speed of CP-net learning: one alpha-explorer update, a 101 x 101 alpha grid, a large database.

Goals (issue 5): one slider update (structure + CPTs + optimum on the 45
comparisons, counts precomputed) <= 2 ms median; a 101 x 101 grid of
structures <= 2 s; counts + structure + CPTs on 32 attributes x 100,000
comparisons <= 1 s.  For comparison, in the same run: the per-point phase map
(the tests' oracle), the loop implementation of Alg. 2 (the tests' oracle) on
the 45 comparisons, the alpha-independent counts alone, and Alg. 3 on the
large database with a planted parent set (every attribute up to 3 parents),
since the random database learns no edge at the benchmark thresholds.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import append_results, summary, time_calls  # noqa: E402

from cpnet_lab import learning  # noqa: E402
from cpnet_lab.learning import PreferenceDatabase  # noqa: E402
from cpnet_lab.reproduction import dataset  # noqa: E402
from cpnet_lab.rng import make_rng  # noqa: E402


def big_database(n_attributes=32, n_pairs=100_000, seed=0):
    """Random comparisons: each differs in a random 20 % of attributes plus one."""
    rng = make_rng(seed)
    better = rng.integers(0, 2, (n_pairs, n_attributes), dtype=np.int8)
    worse = better.copy()
    flip = rng.random((n_pairs, n_attributes)) < 0.2
    flip[np.arange(n_pairs), rng.integers(0, n_attributes, n_pairs)] = True
    worse[flip] = 1 - worse[flip]
    return PreferenceDatabase(better, worse, duplicates="drop", contradictions="drop")


def planted_parents(names):
    """Every attribute i >= 3 gets the parents i-1, i-2, i-3 (Fig. 6's largest parent set)."""
    return {names[i]: [names[i - 3], names[i - 2], names[i - 1]] for i in range(3, len(names))}


def ms(stats):
    return stats["median"] * 1e3, stats["worst"] * 1e3


def main():
    db = dataset.database()
    counts = learning.EvidenceCounts(db)
    update = summary(time_calls(lambda: learning.learn(counts, dataset.ALPHA1, dataset.ALPHA2),
                                repeat=200))
    grid = np.linspace(0, 1, 101)
    phase = summary(time_calls(lambda: learning.alpha_phase_map(counts, grid, grid), repeat=7))
    phase_loop = summary(time_calls(lambda: learning.alpha_phase_map_loop(counts, grid, grid),
                                    repeat=3))
    assert learning.alpha_phase_map(counts, grid, grid)[1] == \
        learning.alpha_phase_map_loop(counts, grid, grid)[1]
    loop = summary(time_calls(lambda: learning.learn_structure_loop(db, 0.4, 0.7), repeat=5))
    big = big_database()

    def large():
        c = learning.EvidenceCounts(big)
        learning.learn(c, 0.05, 0.6)

    large_t = summary(time_calls(large, repeat=7))
    counts_t = summary(time_calls(lambda: learning.EvidenceCounts(big), repeat=7))
    parents = planted_parents(big.attributes)
    cpt_t = summary(time_calls(lambda: learning.learn_cpt(big, parents), repeat=7))
    edges = len(learning.learn(learning.EvidenceCounts(big), 0.05, 0.6).structure.edges)
    rows = [
        ("slider update (45 comparisons)", *ms(update), 2.0),
        ("101 x 101 alpha grid (alpha_phase_map)", *ms(phase), 2000.0),
        (f"32 attributes x {len(big)} comparisons: counts + Alg. 2 + Alg. 3 ({edges} edges)",
         *ms(large_t), 1000.0),
        ("  of which the alpha-independent counts", *ms(counts_t), "-"),
        ("Alg. 3 on the large database, 29 attributes with 3 parents", *ms(cpt_t), "-"),
        ("101 x 101 alpha grid, per-point oracle (alpha_phase_map_loop)", *ms(phase_loop), "-"),
        ("loop oracle, Alg. 2 (45 comparisons)", *ms(loop), "-"),
    ]
    met = (update["median"] <= 2e-3 and phase["median"] <= 2.0 and large_t["median"] <= 1.0)
    append_results("CP-net learning (Alg. 2 + Alg. 3)", ["case", "median ms", "worst ms", "goal ms"],
                   rows, notes=f"All goals met: {met}. Counts: bit-packed AND + popcount; exact "
                               "thresholds: every ratio ranked once on a RatioScale (Fractions), "
                               "each alpha a binary search, the tests integer rank comparisons; "
                               "phase map: g3 ranks of the whole grid as arrays, edge drawing "
                               "once per distinct candidate set. The oracles compute Fractions.")


if __name__ == "__main__":
    main()
