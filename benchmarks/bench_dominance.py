"""Dominance queries on random binary acyclic CP-nets of 10, 15 and 20 variables.

For each size: 5 random nets (in-degree <= 3, :func:`cpnet_lab.cpnet.network.random_cpnet`)
and 20 queries per net, i.e. 100 queries, of two kinds:

* ``random``: two uniformly random outcomes (mostly not comparable);
* ``dominating``: a random outcome and the end of a random improving walk of 2n
  steps from it (comparable by construction, so the search has to find a witness);
* ``near-miss``: a ``dominating`` pair with one random variable of the better
  outcome flipped (often not dominating, yet close: the hard case for pruning).

Each query is timed 3 times and its median kept; the table reports the median
and the worst of those over the 100 queries.  Brute force (reachability in the
graph of all improving flips, built from the public API) is timed per query on
the prebuilt graph and, separately, the graph construction per net; it is run
where the graph fits (n = 10 and 15), and its answers are checked against the
search.
"""

from __future__ import annotations

import itertools
import statistics
import sys
import time
from pathlib import Path

import networkx as nx

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import append_results, time_calls  # noqa: E402

from cpnet_lab.cpnet import random_cpnet  # noqa: E402
from cpnet_lab.rng import make_rng  # noqa: E402

SIZES = (10, 15, 20)
NETS_PER_SIZE = 5
QUERIES_PER_NET = 20
BRUTE_FORCE_MAX = 15


def flip_graph(net):
    g = nx.DiGraph()
    domains = [net.domains[v] for v in net.variables]
    for o in itertools.product(*domains):
        d = dict(zip(net.variables, o))
        g.add_node(o)
        for i, var in enumerate(net.variables):
            order = net.preference(var, d)
            for better in order[:order.index(o[i])]:
                g.add_edge(o, o[:i] + (better,) + o[i + 1:])
    return g


def queries(net, kind, rng, count):
    n = len(net.variables)
    out = []
    while len(out) < count:
        worse = tuple(int(x) for x in rng.integers(0, 2, n))
        if kind == "random":
            better = tuple(int(x) for x in rng.integers(0, 2, n))
        else:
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
            if better == worse:
                continue
        out.append((better, worse))
    return out


def main():
    rows = []
    for n in SIZES:
        for kind in ("random", "dominating", "near-miss"):
            search_times, brute_times, build_times, yes, checked = [], [], [], 0, 0
            for k in range(NETS_PER_SIZE):
                net = random_cpnet(n, max_parents=3, seed=1000 * n + k)
                rng = make_rng(7000 * n + k + {"random": 0, "dominating": 500, "near-miss": 900}[kind])
                pairs = queries(net, kind, rng, QUERIES_PER_NET)
                graph = None
                if n <= BRUTE_FORCE_MAX:
                    start = time.perf_counter()
                    graph = flip_graph(net)
                    build_times.append(time.perf_counter() - start)
                for better, worse in pairs:
                    answer = net.dominates(better, worse)
                    yes += answer
                    search_times.append(statistics.median(
                        time_calls(lambda: net.dominates(better, worse), repeat=3)))
                    if graph is not None:
                        truth = nx.has_path(graph, worse, better)
                        assert truth == answer, (n, kind, better, worse)
                        checked += 1
                        brute_times.append(statistics.median(
                            time_calls(lambda: nx.has_path(graph, worse, better), repeat=3)))
            row = [n, kind, len(search_times), yes,
                   statistics.median(search_times) * 1e3, max(search_times) * 1e3]
            if brute_times:
                row += [statistics.median(brute_times) * 1e3, max(brute_times) * 1e3,
                        statistics.median(build_times), f"{checked}/{checked}"]
            else:
                row += ["—", "—", "not feasible (2^20 outcomes)", "—"]
            rows.append(row)
            print(row, flush=True)
    append_results(
        "CP-net dominance queries (bench_dominance.py)",
        ["n", "pairs", "queries", "dominating", "search median ms", "search worst ms",
         "brute-force median ms", "brute-force worst ms", "flip graph build s per net", "agree"],
        rows,
        notes=("Search: DFS over improving flips with penalty pruning, forward pruning and suffix "
               "fixing (CPNet.dominates), each query timed 3 times, median kept. Brute force: "
               "networkx.has_path on the prebuilt graph of "
               "all improving flips; building that graph is the dominant cost and is shown per net. "
               "Goal: 20 binary variables answer quickly (well under 1 s per query)."),
    )


if __name__ == "__main__":
    main()
