"""Dominance queries that were slow or undecided, and brute-force checks of the refutation rules.

``HARD`` lists the near-miss queries of ``benchmarks/bench_dominance.py``
(in-degree <= 3, net seed ``3000 + k``) that took 0.15-10 s under the
previous search (``was_expanded`` sub-problems, unbounded; one exhausted the default
budget).  Their answers (all False) were checked by that search with no
budget, which does not use the blocked-end bounds or free leaves (0.2-81 s
each).  The pruning rules themselves are cross-checked below against
reachability in the graph of all improving flips, on complete, incomplete and
three-valued nets.
"""

import itertools

import networkx as nx
import pytest

from cpnet_lab.cpnet import CPNet, random_cpnet
from cpnet_lab.errors import CPNetError
from cpnet_lab.rng import make_rng

# (net k, query, better, worse, expanded by the previous search)
HARD = [
    (3, 12, "0001001110101100011011100000100001010100", "0100011101000100000010001011100111000010", 1376),
    (29, 10, "1110011111011010011001111011011010100001", "0000001110110111101100101001100010001011", 42279),
    (30, 19, "1110001010100001011001101000110011000100", "0010111000101011101100100010100011111100", 273_232),
    (35, 9, "0101010001011011100111001010011101100000", "1110110100011100000011001011000101001001", 1612),
    (42, 10, "1010100001010110100100010010010001100000", "0001011101000001111100100010111010110110", 16043),
    (45, 3, "1001100111001110101000110100011001000001", "0101000000101110100001111111000010110001", 3798),
]


def _bits(s):
    return tuple(int(c) for c in s)


@pytest.mark.parametrize("k, query, better, worse, was_expanded", HARD, ids=[f"net{h[0]}-q{h[1]}" for h in HARD])
def test_hard_near_miss_queries_are_refuted_quickly(k, query, better, worse, was_expanded):
    net = random_cpnet(40, max_parents=3, seed=3000 + k)
    stats = {}
    assert net.flipping_sequence(_bits(worse), _bits(better), stats=stats) is None
    # a deterministic count, not a timing: at least 30x fewer sub-problems than before
    assert stats["expanded"] * 30 <= was_expanded, stats


def _flip_graph(net):
    """All improving flips over all outcomes; a missing CPT row allows no flip."""
    g = nx.DiGraph()
    for o in itertools.product(*(net.domains[v] for v in net.variables)):
        d = dict(zip(net.variables, o))
        g.add_node(o)
        for i, var in enumerate(net.variables):
            try:
                order = net.preference(var, d)
            except CPNetError:
                continue
            for b in order[:order.index(o[i])]:
                g.add_edge(o, o[:i] + (b,) + o[i + 1:])
    return g


def _sweep_net(seed):
    rng = make_rng(seed)
    size = 3 if seed % 4 == 0 else 2
    n = int(rng.integers(3, 6 if size == 3 else 9))
    net = random_cpnet(n, max_parents=int(rng.integers(1, 4)), domain_size=size, seed=seed)
    if seed % 3 == 1:                      # drop about a quarter of the CPT rows
        d = net.to_dict()
        for var, rows in d["cpt"].items():
            kept = [r for r in rows if rng.random() >= 0.25]
            d["cpt"][var] = kept or rows[:1]
        net = CPNet.from_dict(d, incomplete=True)
    return net, rng


def _assert_witness(net, seq, worse, better):
    assert seq[0] == dict(zip(net.variables, worse)) and seq[-1] == dict(zip(net.variables, better))
    for x, y in zip(seq, seq[1:]):
        (var,) = [v for v in net.variables if x[v] != y[v]]
        order = net.preference(var, x)
        assert order.index(y[var]) < order.index(x[var])


@pytest.mark.parametrize("block", range(4))
def test_dominance_matches_reachability_on_small_nets(block):
    checked = 0
    for seed in range(40 * block, 40 * block + 40):
        net, rng = _sweep_net(seed)
        graph = _flip_graph(net)
        nodes = list(graph.nodes)
        for _ in range(12):
            worse = nodes[int(rng.integers(len(nodes)))]
            reach = sorted(nx.descendants(graph, worse))
            better = (reach[int(rng.integers(len(reach)))] if reach and rng.random() < 0.5
                      else nodes[int(rng.integers(len(nodes)))])
            if better == worse:
                continue
            seq = net.flipping_sequence(worse, better)
            assert (seq is not None) == nx.has_path(graph, worse, better), (seed, worse, better)
            if seq is not None:
                _assert_witness(net, seq, worse, better)
            checked += 1
    assert checked >= 400
