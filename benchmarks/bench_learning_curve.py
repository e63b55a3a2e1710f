"""Benchmark: a learning curve of 20 sizes x 20 planted nets per learner in <= 60 s.

Runs :func:`cpnet_lab.validation.learning_curve` on 9-variable planted nets
(in-degree <= 2, the paper's size), the paper's ranking design, 20 training
sizes from 10 to 500 comparisons, once per learner, and reports the wall time
of each whole curve (sampling, learning and all metrics) plus the median
learning time of one call.  Goal: each curve <= 60 s on the 2-core
machine.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from common import append_results
from cpnet_lab import validation

SIZES = [int(s) for s in np.unique(np.geomspace(10, 500, 20).round().astype(int))]
GOAL_SECONDS = 60.0


def main() -> None:
    rows = []
    verdicts = []
    for learner in ("alg2", "consistency"):
        for design in ("ranking", "swap"):
            start = time.perf_counter()
            frame = validation.learning_curve(SIZES, n_nets=20, design=design, learners=(learner,),
                                              n_test=300, seed=2024)
            wall = time.perf_counter() - start
            biggest = frame[frame["size"] == SIZES[-1]]
            rows.append([learner, design, len(SIZES), 20, wall, statistics.median(frame["seconds"]),
                         float(biggest["accuracy"].mean()), float(biggest["shd"].mean())])
            verdicts.append(wall <= GOAL_SECONDS)
    notes = (f"{len(SIZES)} sizes ({SIZES[0]}..{SIZES[-1]} comparisons) x 20 planted nets (n = 9, "
             f"in-degree <= 2), 300 held-out comparisons per net. Goal: each curve <= {GOAL_SECONDS:.0f} s: "
             + ("met." if all(verdicts) else "MISSED for at least one curve."))
    append_results("Learning curve, 20 sizes x 20 planted nets",
                   ["learner", "design", "sizes", "nets", "curve wall s", "median learn s",
                    "accuracy @500", "SHD @500"], rows, notes)


if __name__ == "__main__":
    main()
