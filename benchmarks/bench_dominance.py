"""Dominance queries on random binary acyclic CP-nets of 40 variables, at the default budget.

For in-degree <= 2 and <= 3: 50 random nets (:func:`cpnet_lab.cpnet.random_cpnet`)
and 20 queries per net of each kind, i.e. 1,000 queries per kind:

* ``dominating``: a random outcome and the end of a random improving walk of
  2n steps from it (comparable by construction, so the search has to find a witness);
* ``near-miss``: a ``dominating`` pair with one random variable of the better
  outcome flipped (often not dominating, yet close: the hard case for pruning).

Each query is answered once by ``CPNet.dominates`` at the default budget
(``DEFAULT_MAX_VISITED`` outcomes, ``DEFAULT_MAX_SECONDS``) and timed; the
table gives the whole distribution (min, median, p90, p99, max) and the number
of budget exhaustions (``DominanceUndecided``).  ``dominating`` answers must all
be True (a witness exists by construction).  A brute-force cross-check (reachability
in the graph of all improving flips) runs on 12-variable nets, 200 queries of each kind.

Run: ``PYTHONPATH=. python benchmarks/bench_dominance.py`` (a few minutes on 2 cores).
"""

from __future__ import annotations

import itertools
import os
import sys
import time
from pathlib import Path

import networkx as nx
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import append_results  # noqa: E402

from cpnet_lab.cpnet import DEFAULT_MAX_SECONDS, DEFAULT_MAX_VISITED, DominanceUndecided, random_cpnet  # noqa: E402
from cpnet_lab.rng import make_rng  # noqa: E402

N = 40
NETS = 50
QUERIES_PER_NET = 20
GOALS = {"median": 5e-3, "p99": 0.2, "max": 1.0}
BRUTE_N, BRUTE_NETS = 12, 10


def flip_graph(net):
    """All improving flips over all outcomes, built from the public ``preference`` API."""
    g = nx.DiGraph()
    for o in itertools.product(*(net.domains[v] for v in net.variables)):
        d = dict(zip(net.variables, o))
        g.add_node(o)
        for i, var in enumerate(net.variables):
            order = net.preference(var, d)
            for better in order[:order.index(o[i])]:
                g.add_edge(o, o[:i] + (better,) + o[i + 1:])
    return g


def queries(net, kind, rng, count):
    """``count`` (better, worse) pairs of the given kind."""
    n = len(net.variables)
    out = []
    while len(out) < count:
        worse = tuple(int(x) for x in rng.integers(0, 2, n))
        state = dict(zip(net.variables, worse))
        for _ in range(2 * n):
            var = net.variables[int(rng.integers(n))]
            order = net.preference(var, state)
            k = order.index(state[var])
            if k:
                state[var] = order[int(rng.integers(k))]
        better = tuple(state.values())
        if kind == "near-miss":
            i = int(rng.integers(n))
            better = better[:i] + (1 - better[i],) + better[i + 1:]
        if better != worse:
            out.append((better, worse))
    return out


def run_case(max_parents, kind):
    times, yes, undecided, expanded = [], 0, 0, []
    for k in range(NETS):
        net = random_cpnet(N, max_parents=max_parents, seed=1000 * max_parents + k)
        rng = make_rng(5000 * max_parents + k + (0 if kind == "near-miss" else 77))
        for better, worse in queries(net, kind, rng, QUERIES_PER_NET):
            stats = {}
            start = time.perf_counter()
            try:
                answer = net.flipping_sequence(worse, better, stats=stats) is not None
            except DominanceUndecided:
                answer = None
                undecided += 1
            times.append(time.perf_counter() - start)
            expanded.append(stats.get("expanded", 0))
            yes += answer is True
            if kind == "dominating":
                assert answer is not False, (max_parents, k, better, worse)
    t = np.array(times) * 1e3
    return [f"<= {max_parents}", kind, len(times), yes, undecided, float(t.min()), float(np.median(t)),
            float(np.percentile(t, 90)), float(np.percentile(t, 99)), float(t.max()), int((t > 1e3).sum()),
            int(np.median(expanded)), int(max(expanded))]


def brute_force_check():
    checked = 0
    for k in range(BRUTE_NETS):
        net = random_cpnet(BRUTE_N, max_parents=3, seed=77 + k)
        graph = flip_graph(net)
        for kind in ("dominating", "near-miss"):
            for better, worse in queries(net, kind, make_rng(k + (9 if kind == "near-miss" else 0)), 10):
                assert net.dominates(better, worse) == nx.has_path(graph, worse, better), (k, better, worse)
                checked += 1
    return checked


def main():
    load_before = os.getloadavg()
    checked = brute_force_check()
    print(f"brute force agrees on {checked} queries at n = {BRUTE_N}", flush=True)
    rows = []
    for max_parents in (2, 3):
        for kind in ("near-miss", "dominating"):
            rows.append(run_case(max_parents, kind))
            print(rows[-1], flush=True)
    met = {name: all(r[col] <= goal * 1e3 for r in rows)
           for name, col, goal in (("median", 6, GOALS["median"]), ("p99", 8, GOALS["p99"]),
                                   ("max", 9, GOALS["max"]))}
    exhausted = sum(r[4] for r in rows)
    load = os.getloadavg()
    worst = max(r[9] for r in rows)
    notes = (f"n = {N} binary variables, {NETS} nets x {QUERIES_PER_NET} queries per row, each query timed once "
             f"at the default budget (max_visited={DEFAULT_MAX_VISITED}, max_seconds={DEFAULT_MAX_SECONDS}). "
             f"'expanded' counts sub-problems expanded by the AND/OR search. Goals: median <= 5 ms "
             f"({'met' if met['median'] else 'MISSED'}), p99 <= 200 ms ({'met' if met['p99'] else 'MISSED'}), "
             f"worst <= 1 s ({'met' if met['max'] else f'MISSED: worst {worst / 1e3:.2f} s'}), zero budget "
             f"exhaustions ({'met' if not exhausted else f'MISSED: {exhausted}'}). Brute force (reachability "
             f"over all improving flips) agrees on {checked}/{checked} queries at n = {BRUTE_N}. Load average "
             f"(1 / 5 / 15 min) {load_before[0]:.1f} / {load_before[1]:.1f} / {load_before[2]:.1f} at the start "
             f"and {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} at the end on the shared 2-core machine (times "
             f"include waiting for a core).")
    append_results("CP-net dominance queries at n = 40 (bench_dominance.py)",
                   ["in-degree", "pairs", "queries", "dominating", "undecided", "min ms", "median ms",
                    "p90 ms", "p99 ms", "max ms", "over 1 s", "median expanded", "max expanded"], rows, notes)


if __name__ == "__main__":
    main()
