"""Benchmark: the robustness study with the full 1,000 simulated subjects.

Runs :func:`cpnet_lab.validation.robustness.robustness_study` (1,000 subjects from the data
set's Bradley-Terry model, fresh judgment noise on the ten recorded reaches, grid step 0.02)
and reports how often the literal Alg. 2 + Alg. 3 and the consistency learner learn Fig. 6,
Table 2 and 000001111, with the wall time. Notebook 09 runs a smaller draw.
"""

from __future__ import annotations

import time

import numpy as np

from common import append_results
from cpnet_lab.validation import robustness

N_SUBJECTS = 1000
SEED = 1


def main() -> None:
    start = time.perf_counter()
    study = robustness.robustness_study(N_SUBJECTS, seed=SEED, grid_step=0.02)
    wall = time.perf_counter() - start
    rows = [["judgments respect Table 1 and Fig. 4", f"{study.orders_share:.3f}"],
            ["Alg. 3 on Fig. 6's parents gives Table 2 + optimum", f"{study.table2_share:.3f}"],
            ["Alg. 2 gives Fig. 6: largest share at one (α1, α2)", f"{study.structure_frequency.max():.3f}"],
            ["exact reproduction for some (α1, α2)", f"{study.any_window:.3f}"],
            ["fewest Fig. 6 edge mismatches over (α1, α2): median / min / max",
             f"{np.median(study.edge_mismatches):g} / {study.edge_mismatches.min()} / {study.edge_mismatches.max()}"],
            ["exact reproduction: largest share at one (α1, α2)", f"{study.frequency.max():.3f}"]]
    a = int(np.argmin(np.abs(study.alpha1 - study.shipped[0])))
    b = int(np.argmin(np.abs(study.alpha2 - study.shipped[1])))
    rows.append([f"mean Fig. 6 edge mismatches at the shipped (α1, α2) = {study.shipped}",
                 f"{study.mean_mismatches[a, b]:.2f}"])
    for tolerance, row in study.consistency.iterrows():
        rows.append([f"consistency learner (tolerance {tolerance:g}): Fig. 6 / Table 2 / optimum",
                     f"{row['Fig. 6']:.3f} / {row['Table 2']:.3f} / {row['optimum']:.3f}"])
    rows.append(["wall time, s", f"{wall:.1f}"])
    for row in rows:
        print(" | ".join(row))
    append_results(f"Robustness study, {N_SUBJECTS} simulated subjects (seed {SEED})", ["quantity", "share"],
                   rows, "Shares of subjects drawn from reconstruction.SUBJECT over the ten shipped recordings; "
                         "grid step 0.02 in α1 and α2.")


if __name__ == "__main__":
    main()
