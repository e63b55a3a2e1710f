"""Benchmark: minimum-jerk decoding of all 512 codes under their Fig. 5 constraints.

Goal: all 512 codes decoded (a path that encodes back to the code, or a per-code
status with a reason) in <= 2 s in total, with the default solver (proxsuite's
dense ProxQP with cutting planes on the bit-0 cones) at the default margin and
no shape pull.  Compared in the same run with scipy's SLSQP on the exact cones
(one timing: it is slow) and with a pull towards the recordings' mean shape
(``shape_weight`` 100, which needs cutting planes).  The target and duration are
those of notebook 06: the rank-weighted mean recorded target, the median reach
duration.  Also reports how many codes are feasible, at 5 mm and at a margin
large enough to make codes with P1 = 0 infeasible.
"""

from __future__ import annotations

import numpy as np

from common import append_results, summary, time_calls  # benchmarks/common.py, beside this script
from cpnet_lab.planning import decode_all_codes, decode_outcome, recorded_trajectories
from cpnet_lab.recordings.encoding import encode

GOAL_SECONDS = 2.0
SHAPE_WEIGHT = 100.0


def main() -> int:
    recorded = recorded_trajectories("auto")
    target = decode_outcome("000001111", recorded.trajectories, recorded.ranks).points[-1]
    duration = float(np.median(recorded.durations))
    mean_shape = recorded.trajectories.mean(axis=0)
    runs = {}

    def run(label, **options):
        runs[label] = decode_all_codes(target, duration, **options)

    rows, wrong = [], 0
    cases = [("proxsuite, margin 5 mm", {}, 5),
             (f"proxsuite, shape_weight {SHAPE_WEIGHT:g}", {"mean_shape": mean_shape, "shape_weight": SHAPE_WEIGHT}, 3),
             ("scipy SLSQP, margin 5 mm", {"solver": "slsqp"}, 1),
             ("proxsuite, margin 0.1 × target distance", {"margin": 0.1 * float(np.linalg.norm(target)) + 1e-6}, 3)]
    for label, options, repeat in cases:
        stats = summary(time_calls(lambda: run(label, **options), repeat=repeat))
        codes = runs[label]
        feasible = [c for c in codes.values() if c.feasible]
        wrong += sum("".join(map(str, encode(c.points))) != c.code for c in feasible)
        cuts = [c.cuts for c in codes.values()]
        rows.append([label, stats["median"], stats["worst"], repeat, len(feasible),
                     len(codes) - len(feasible), float(np.mean(cuts)), int(max(cuts))])
    prox, slsqp = runs["proxsuite, margin 5 mm"], runs["scipy SLSQP, margin 5 mm"]
    both = [k for k in prox if prox[k].feasible and slsqp[k].feasible]
    relative = [(prox[k].objective - slsqp[k].objective) / slsqp[k].objective for k in both]
    points = max(float(np.abs(prox[k].points - slsqp[k].points).max()) for k in both)
    optimum = prox["000001111"]
    met = rows[0][1] <= GOAL_SECONDS and rows[0][4] + rows[0][5] == 512 and wrong == 0
    notes = (f"Target {np.round(target, 4).tolist()} m (|target| {np.linalg.norm(target):.4f} m), duration "
             f"{duration:.3f} s. Every feasible code encodes back to itself ({wrong} wrong). ProxQP vs SLSQP on "
             f"the {len(both)} codes both solve: objective (ProxQP − SLSQP)/SLSQP in [{min(relative):.2g}, "
             f"{max(relative):.2g}], passing points within {points * float(np.linalg.norm(target)):.2g} m; ProxQP "
             f"is {rows[2][1] / rows[0][1]:.0f}× faster. Optimum 000001111: objective {optimum.objective:.3f} "
             f"(straight minimum-jerk reach 360), code margin {1000 * optimum.achieved_margin:.4f} mm. "
             f"Goal: 512 codes in <= {GOAL_SECONDS:g} s with the default solver: {'met' if met else 'MISSED'}.")
    append_results("Minimum-jerk decoding of all 512 codes", ["solver / setting", "median (s)", "worst (s)", "runs",
                   "feasible", "infeasible", "mean cuts", "max cuts"], rows, notes)
    return 0 if met else 1


if __name__ == "__main__":
    raise SystemExit(main())
