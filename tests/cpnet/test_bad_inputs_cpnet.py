"""Bad-input catalogue of the CP-net stage: every case raises a cpnet_lab error naming the value.

Hang-class cases (combinatorial queries, huge tables) run under a per-case
``signal.alarm`` timeout, so a regression to a hang fails instead of stalling.
"""

import json
from pathlib import Path

import pytest

from cpnet_lab.cpnet import CPNet, random_cpnet
from cpnet_lab.errors import CPNetError, CpnetLabError, DataFileError, DominanceUndecided

DATA = Path(__file__).resolve().parents[1] / "data" / "cpnet"
DINNER = {k: v for k, v in json.loads((DATA / "dinner.json").read_text()).items() if k != "name"}




def dinner():
    return CPNet.from_dict(DINNER)


def wide(n_parents, incomplete):
    names = [f"P{k}" for k in range(n_parents)]
    domains = {v: [0, 1] for v in names + ["C"]}
    cpt = {v: [{"if": {}, "prefer": [0, 1]}] for v in names}
    cpt["C"] = [{"if": {v: 0 for v in names}, "prefer": [1, 0]}]
    return CPNet(domains, {"C": names}, cpt, incomplete=incomplete)


def core_and_roots(n_core=8, n_roots=32):
    """A small dependent chain plus many independent roots (the exponential case of a flat search)."""
    net = random_cpnet(n_core, max_parents=2, seed=4).to_dict()
    for k in range(n_roots):
        net["domains"][f"R{k}"] = [0, 1]
        net["parents"][f"R{k}"] = []
        net["cpt"][f"R{k}"] = [{"if": {}, "prefer": [1, 0]}]
    return CPNet.from_dict(net)


def hard_query():
    """A 40-variable near-miss query that needs thousands of expansions (found by the benchmark)."""
    net = random_cpnet(40, max_parents=3, seed=3003)
    best = net.optimal_outcome()
    worst = {v: 1 - x for v, x in best.items()}
    return net, best, worst


CASES = [
    # (call, error class, text the message must contain)
    (lambda: dinner().dominates(("f", "w"), ("v", "r"), max_visited="10"), CPNetError, "'10'"),
    (lambda: dinner().dominates(("f", "w"), ("v", "r"), max_visited=True), CPNetError, "True"),
    (lambda: dinner().dominates(("f", "w"), ("v", "r"), max_visited=0), CPNetError, "0"),
    (lambda: dinner().dominates(("f", "w"), ("v", "r"), max_visited=2.5), CPNetError, "2.5"),
    (lambda: dinner().dominates(("f", "w"), ("v", "r"), max_seconds="1"), CPNetError, "'1'"),
    (lambda: dinner().dominates(("f", "w"), ("v", "r"), max_seconds=float("nan")), CPNetError, "nan"),
    (lambda: dinner().dominates(("f", "w"), ("v", "r"), max_seconds=-1), CPNetError, "-1"),
    (lambda: dinner().compare(("f", "w"), ("v", "r"), max_visited=[3]), CPNetError, "[3]"),
    (lambda: dinner().flipping_sequence(("v", "r"), ("f", "w"), max_seconds=False), CPNetError, "False"),
    (lambda: random_cpnet("abc"), CPNetError, "'abc'"),
    (lambda: random_cpnet(True), CPNetError, "True"),
    (lambda: random_cpnet(5.0), CPNetError, "5.0"),
    (lambda: random_cpnet(5, max_parents="2"), CPNetError, "'2'"),
    (lambda: random_cpnet(5, domain_size=0), CPNetError, "0"),
    (lambda: random_cpnet(30, max_parents=25), CPNetError, "MAX_CPT_ROWS"),
    (lambda: CPNet.from_dict(DINNER, incomplete="yes"), CPNetError, "'yes'"),
    (lambda: CPNet.from_dict({**DINNER, "incomplete": "no"}), CPNetError, "'no'"),
    (lambda: CPNet({"A": [1.5, 2]}, {}, {}), CPNetError, "1.5"),
    (lambda: CPNet({"A": [0, 1]}, {}, {"A": [{"if": {}, "prefer": [0, 7]}]}), CPNetError, "7"),
    (lambda: dinner().preference("Q"), CPNetError, "'Q'"),
    (lambda: dinner().optimal_outcome(missing="guess"), CPNetError, "'guess'"),
    (lambda: dinner().rank_outcomes(limit="5"), CPNetError, "'5'"),
    (lambda: dinner().is_consistent(limit=True), CPNetError, "True"),
    (lambda: dinner().missing_rows(limit=-1), CPNetError, "-1"),
    (lambda: wide(40, incomplete=True).missing_rows(), CPNetError, str(2 ** 40 - 1)),
    (lambda: CPNet.read_json(None), DataFileError, "None"),
    (lambda: CPNet.read_xml(123), DataFileError, "123"),
]


@pytest.mark.parametrize("call, error, text", CASES)
def test_bad_input_raises_named_error(call, error, text, time_limit):
    with pytest.raises(error) as info:
        call()
    assert isinstance(info.value, CpnetLabError)
    assert text in str(info.value)


@pytest.mark.parametrize("body, text", [
    ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
    ('{"domains": {"A": [' + "9" * 5000 + ']}, "parents": {}, "cpt": {}}', "cannot be read"),
    ('{"domains": {"A": [0, 1]}, "parents": {}, "cpt": {"A": [{"if": {}, "prefer": [1, 0]}]}, '
     '"incomplete": "maybe"}', "'maybe'"),
])
def test_bad_json_files_name_the_file(tmp_path, body, text, time_limit):
    path = tmp_path / "bad.json"
    path.write_text(body)
    with pytest.raises(DataFileError) as info:
        CPNet.read_json(path)
    assert str(info.value).startswith(str(path)) and text in str(info.value)


# ------------------------------------------------------------------ hang class
def test_forty_parent_complete_table_is_refused_before_allocation(time_limit):
    with pytest.raises(CPNetError) as info:
        wide(40, incomplete=False)
    message = str(info.value)
    assert "'C'" in message and str(2 ** 40) in message and "MAX_CPT_ROWS" in message


def test_tight_budgets_raise_dominance_undecided_naming_them(time_limit):
    net, best, worst = hard_query()
    with pytest.raises(DominanceUndecided, match="max_visited=3"):
        net.dominates(best, worst, max_visited=3)
    with pytest.raises(DominanceUndecided, match="max_seconds=1e-06"):
        net.dominates(best, worst, max_seconds=1e-6)
    assert net.compare(best, worst, max_visited=3) in ("undecided", "better")


def test_core_plus_independent_roots_answers(time_limit):
    net = core_and_roots()
    best = net.optimal_outcome()
    worst = dict(best)
    for k in range(32):
        worst[f"R{k}"] = 0
    stats = {}
    assert net.flipping_sequence(worst, best, stats=stats) is not None
    assert stats["parts"] == 32 and stats["expanded"] <= 2 * 32
    near = dict(best, R0=0)
    assert net.compare(near, worst) == "better" and net.compare(worst, near) == "worse"
