"""cpnet_lab.cpnet.network: construction, reasoning and presentation on textbook nets."""

import itertools
import json
from pathlib import Path

import matplotlib.pyplot as plt
import networkx as nx
import numpy as np
import pytest

import cpnet_lab
from cpnet_lab import errata
from cpnet_lab.cpnet import CPNet, random_cpnet
from cpnet_lab.rng import make_rng
from cpnet_lab.errors import CPNetError, CyclicCPNetError

DATA = Path(__file__).resolve().parents[1] / "data" / "cpnet"

DINNER = {"domains": {"S": ["f", "v"], "W": ["w", "r"]},
          "parents": {"S": [], "W": ["S"]},
          "cpt": {"S": [{"if": {}, "prefer": ["f", "v"]}],
                  "W": [{"if": {"S": "f"}, "prefer": ["w", "r"]},
                        {"if": {"S": "v"}, "prefer": ["r", "w"]}]}}


@pytest.fixture
def dinner():
    return CPNet.from_dict(DINNER)


@pytest.fixture
def dress():
    return CPNet.read_xml(DATA / "evening_dress.xml")


@pytest.fixture
def table2():
    return CPNet.read_json(DATA / "paper_table2.json")


def _o(net, *values):
    return dict(zip(net.variables, values))


# ---------------------------------------------------------------- structure
def test_exported_from_package(dinner):
    assert cpnet_lab.CPNet is CPNet


def test_structure_accessors(dinner):
    assert dinner.variables == ("S", "W")
    assert dinner.domains == {"S": ("f", "v"), "W": ("w", "r")}
    assert dinner.parents == {"S": (), "W": ("S",)}
    assert isinstance(dinner.graph, nx.DiGraph)
    assert list(dinner.graph.edges) == [("S", "W")]
    assert dinner.preference("W", {"S": "v"}) == ("r", "w")
    assert dinner.preference("W", ["f"]) == ("w", "r")
    assert dinner.preference("W", {"S": "v", "W": "w"}) == ("r", "w")   # a whole outcome works
    assert dinner.preference("S") == ("f", "v")
    assert dinner.is_acyclic() and dinner.is_consistent()
    assert dinner.missing_rows() == []
    assert dinner.n_outcomes == 4


def test_dict_round_trip_and_equality(dinner):
    assert dinner.to_dict() == DINNER
    again = CPNet.from_dict(dinner.to_dict())
    assert again == dinner
    # parent order and row order do not matter for equality
    shuffled = json.loads(json.dumps(DINNER))
    shuffled["cpt"]["W"].reverse()
    assert CPNet.from_dict(shuffled) == dinner
    other = json.loads(json.dumps(DINNER))
    other["cpt"]["W"][1]["prefer"] = ["w", "r"]
    assert CPNet.from_dict(other) != dinner


def test_input_is_not_mutated():
    d = json.loads(json.dumps(DINNER))
    before = json.dumps(d, sort_keys=True)
    net = CPNet.from_dict(d)
    out = net.to_dict()
    out["domains"]["S"].append("x")
    assert json.dumps(d, sort_keys=True) == before
    assert net.domains["S"] == ("f", "v")
    outcome = {"S": "v", "W": "w"}
    net.flipping_sequence(outcome, {"S": "f", "W": "w"})
    assert outcome == {"S": "v", "W": "w"}


def test_attributes_can_be_attached(dinner):
    dinner.diagnostics = {"alpha1": 0.1}
    assert dinner.diagnostics["alpha1"] == 0.1


def test_int_domains_and_sequences(table2):
    assert table2.domains["P1"] == (0, 1)
    best = table2.optimal_outcome()
    assert list(best.values()) == [0, 0, 0, 0, 0, 1, 1, 1, 1]
    assert all(type(v) is int for v in best.values())
    arr = np.array([0, 0, 0, 0, 0, 1, 1, 1, 1])
    assert table2.compare(arr, np.ones(9, dtype=np.int64)) == "better"
    assert table2.compare(tuple(arr), list(arr)) == "equal"


# ---------------------------------------------------------------- validation
@pytest.mark.parametrize("change, match", [
    (lambda d: d["domains"].__setitem__("S", []), "empty"),
    (lambda d: d.__setitem__("domains", {}), "at least one variable"),
    (lambda d: d["domains"].__setitem__("S", ["f", "f"]), "twice"),
    (lambda d: d["domains"].__setitem__("S", [True, False]), "bool"),
    (lambda d: d["domains"].__setitem__("S", [1.5, 2.5]), "int or a string"),
    (lambda d: d["parents"].__setitem__("W", ["X"]), "unknown variable 'X'"),
    (lambda d: d["parents"].__setitem__("W", ["W"]), "own parent"),
    (lambda d: d["cpt"]["S"][0].__setitem__("prefer", ["f"]), "not a permutation"),
    (lambda d: d["cpt"]["S"][0].__setitem__("prefer", ["f", "f"]), "not a permutation"),
    (lambda d: d["cpt"]["S"][0].__setitem__("prefer", ["f", "x"]), "unknown value 'x'"),
    (lambda d: d["cpt"]["W"][1].__setitem__("if", {"S": "z"}), "unknown value 'z' for 'S'"),
    (lambda d: d["cpt"]["W"][1].__setitem__("if", {}), "does not assign"),
    (lambda d: d["cpt"]["W"][1].__setitem__("if", {"S": "v", "W": "w"}), "not a parent"),
    (lambda d: d["cpt"]["W"].append({"if": {"S": "f"}, "prefer": ["w", "r"]}), "duplicate"),
    (lambda d: d["cpt"]["W"].append({"if": {"S": "f"}, "prefer": ["r", "w"]}), "contradictory"),
    (lambda d: d["cpt"]["W"].pop(), "no row for condition {S='v'}"),
    (lambda d: d["cpt"].__setitem__("Q", []), "unknown variable 'Q'"),
    (lambda d: d["cpt"]["S"].__setitem__(0, {"prefer": ["f", "v"]}), "exactly the keys"),
    (lambda d: d.__setitem__("extra", 1), "unknown key"),
])
def test_bad_definitions_raise(change, match):
    d = json.loads(json.dumps(DINNER))
    change(d)
    with pytest.raises(CPNetError, match=match):
        CPNet.from_dict(d)


def test_incomplete_nets_report_missing_rows():
    d = json.loads(json.dumps(DINNER))
    d["cpt"]["W"].pop()
    net = CPNet.from_dict(d, incomplete=True)
    assert net.missing_rows() == [("W", {"S": "v"})]
    assert net.to_dict()["incomplete"] is True
    assert CPNet.from_dict(net.to_dict()) == net
    with pytest.raises(CPNetError, match="no row"):
        net.preference("W", {"S": "v"})
    # no preference stated for W when S = v: no flip of W there
    assert not net.dominates(_o(net, "v", "r"), _o(net, "v", "w"))
    assert not net.dominates(_o(net, "v", "w"), _o(net, "v", "r"))
    assert net.dominates(_o(net, "f", "w"), _o(net, "v", "w"))


@pytest.mark.parametrize("outcome, match", [
    ({"S": "f"}, "missing variable"),
    ({"S": "f", "W": "w", "Z": 1}, "unknown variable 'Z'"),
    ({"S": "x", "W": "w"}, "unknown value 'x' for 'S'"),
    (("f",), "expected 2 values"),
    ("fw", "dict or a sequence"),
    (np.zeros((2, 2)), "1-D"),
])
def test_bad_outcomes_raise(dinner, outcome, match):
    with pytest.raises(CPNetError, match=match):
        dinner.dominates(outcome, {"S": "f", "W": "w"})


def test_cyclic_nets_are_representable_but_reasoning_raises():
    d = {"domains": {"A": [0, 1], "B": [0, 1]},
         "parents": {"A": ["B"], "B": ["A"]},
         "cpt": {"A": [{"if": {"B": 0}, "prefer": [0, 1]}, {"if": {"B": 1}, "prefer": [1, 0]}],
                 "B": [{"if": {"A": 0}, "prefer": [1, 0]}, {"if": {"A": 1}, "prefer": [0, 1]}]}}
    net = CPNet.from_dict(d)
    assert not net.is_acyclic()
    # 00 -> 01 (B) -> 11 (A) -> 10 (B) -> 00 (A): an improving cycle
    assert net.is_consistent() is False
    for call in (lambda: net.optimal_outcome(), lambda: net.dominates((0, 0), (1, 1)),
                 lambda: net.compare((0, 0), (1, 1)), lambda: net.rank_outcomes(),
                 lambda: net.flipping_sequence((0, 0), (1, 1))):
        with pytest.raises(CyclicCPNetError, match="cycle"):
            call()
    d["cpt"]["B"] = [{"if": {"A": 0}, "prefer": [0, 1]}, {"if": {"A": 1}, "prefer": [1, 0]}]
    assert CPNet.from_dict(d).is_consistent() is True   # cyclic graph, acyclic flip graph


# ---------------------------------------------------------------- Boutilier et al. 2004 examples
def test_dinner_is_a_total_order(dinner):
    """Example 1: fw > fr > vr > vw."""
    chain = [("f", "w"), ("f", "r"), ("v", "r"), ("v", "w")]
    for (i, a), (j, b) in itertools.combinations(enumerate(chain), 2):
        assert dinner.dominates(a, b) and not dinner.dominates(b, a)
        assert dinner.compare(a, b) == "better" and dinner.compare(b, a) == "worse"
    assert [tuple(o.values()) for o in dinner.rank_outcomes()] == chain
    seq = dinner.flipping_sequence(("v", "w"), ("f", "w"))
    assert seq == [{"S": "v", "W": "w"}, {"S": "f", "W": "w"}]
    seq = dinner.flipping_sequence(("v", "w"), ("f", "r"))
    assert seq[0] == {"S": "v", "W": "w"} and seq[-1] == {"S": "f", "W": "r"}
    assert dinner.flipping_sequence(("f", "w"), ("v", "w")) is None
    assert dinner.flipping_sequence(("f", "w"), ("f", "w")) is None


def test_dinner_optimal_completion(dinner):
    assert dinner.optimal_outcome() == {"S": "f", "W": "w"}
    assert dinner.optimal_outcome(given={"S": "v"}) == {"S": "v", "W": "r"}
    assert dinner.optimal_outcome(given={"W": "r"}) == {"S": "f", "W": "r"}
    with pytest.raises(CPNetError, match="unknown value"):
        dinner.optimal_outcome(given={"S": "q"})


def test_evening_dress(dress):
    """Example 2: jacket and pants unconditional, shirt depends on both."""
    assert dress.parents["S"] == ("J", "P")
    assert dress.optimal_outcome() == {"J": "black", "P": "black", "S": "red"}
    assert dress.optimal_outcome(given={"P": "white"}) == {"J": "black", "P": "white", "S": "white"}
    b, w = "black", "white"
    # pants must get worse to go from (w,b,.) to (b,w,.): never with improving flips
    assert dress.compare((b, w, w), (w, b, w)) == "incomparable"
    assert dress.compare((b, w, "red"), (w, b, w)) == "incomparable"
    assert dress.dominates((b, b, w), (w, w, w))
    worst = (w, w, w)
    assert all(dress.dominates(o, worst) for o in itertools.product((b, w), (b, w), ("red", w))
               if o != worst)
    ranked = dress.rank_outcomes()
    assert ranked[0] == dress.optimal_outcome() and tuple(ranked[-1].values()) == worst


def test_witness_sequences_are_improving_flips(dress):
    seq = dress.flipping_sequence(("white", "white", "white"), ("black", "black", "red"))
    assert seq[0] == {"J": "white", "P": "white", "S": "white"}
    assert seq[-1] == {"J": "black", "P": "black", "S": "red"}
    for a, b in zip(seq, seq[1:]):
        changed = [v for v in dress.variables if a[v] != b[v]]
        assert len(changed) == 1
        var = changed[0]
        order = dress.preference(var, a)
        assert order.index(b[var]) < order.index(a[var])


def test_paper_table2(table2):
    """Table 2 / Fig. 6: optimum [0,0,0,0,0,1,1,1,1] (the paper prints eight digits)."""
    assert table2.incomplete
    assert len(table2.missing_rows()) == 5 + 7
    assert ("P6", {"P7": 0, "P8": 0, "P9": 0}) in table2.missing_rows()
    table = table2.cpt_table()
    assert list(table.columns) == ["Variable", "Condition", "Preference", "printed"]
    assert list(table["Variable"]) == ["P7", "P8", "P9", "P6", "P1", "P2", "P3", "P4", "P5"]
    assert table["Condition"].tolist()[:4] == ["/", "/", "/", "P7 = 1 ∧ P8 = 1 ∧ P9 = 1"]
    assert table["Preference"].tolist()[3] == "P6 = 1 ≻ P6 = 0"
    assert table["Condition"].tolist()[4] == "P6 = 1"
    assert table["Preference"].tolist()[0] == "P7 = 1 ≻ P7 = 0"
    assert list(table2.cpt_table(order="variables")["Variable"])[0] == "P1"
    # Table 1's good trajectories against bad ones
    tg1 = [0, 0, 0, 0, 0, 0, 1, 1, 1]
    tb1 = [1, 1, 1, 1, 1, 1, 1, 1, 1]
    assert table2.compare([0, 0, 0, 0, 0, 1, 1, 1, 1], tb1) == "better"
    assert table2.compare(tg1, tb1) == "incomparable"   # P6 = 0 leaves P1..P5 without preference
    with pytest.raises(CPNetError, match="no row"):
        table2.optimal_outcome(given={"P7": 0})
    first = table2.optimal_outcome(given={"P7": 0}, missing="first")
    assert first["P6"] == 0 and first["P7"] == 0


def test_rank_outcomes_is_a_linear_extension(table2):
    ranked = table2.rank_outcomes()
    assert len(ranked) == 512
    assert ranked[0] == table2.optimal_outcome()
    position = {tuple(o.values()): k for k, o in enumerate(ranked)}
    assert len(position) == 512
    rng = make_rng(0)
    for _ in range(300):
        a, b = (tuple(int(x) for x in rng.integers(0, 2, 9)) for _ in range(2))
        if table2.dominates(a, b):
            assert position[a] < position[b]
    with pytest.raises(CPNetError, match="limit"):
        table2.rank_outcomes(limit=100)


def test_penalty(dinner):
    assert dinner.penalty(("f", "w")) == 0
    # w(W) = 1, w(S) = 1 + 1 = 2
    assert dinner.penalty(("v", "w")) == 2 + 1
    assert dinner.penalty(("f", "r")) == 1


def test_max_visited_stops_instead_of_guessing(dress):
    with pytest.raises(CPNetError, match="max_visited"):
        dress.dominates(("black", "black", "red"), ("white", "white", "white"), max_visited=1)


def test_stats_are_filled(dress):
    stats = {}
    dress.flipping_sequence(("white", "white", "white"), ("black", "black", "red"), stats=stats)
    assert stats["expanded"] >= 1 and set(stats) >= {"pruned_penalty", "pruned_forward", "parts", "relevant"}


def test_random_cpnet_is_reproducible():
    a, b = random_cpnet(12, seed=3), random_cpnet(12, seed=3)
    assert a == b and a.is_acyclic()
    assert max(len(p) for p in a.parents.values()) <= 3
    assert random_cpnet(12, seed=4) != a
    with pytest.raises(CPNetError):
        random_cpnet(0)


def test_twenty_variable_queries_answer():
    net = random_cpnet(22, seed=11)
    rng = make_rng(5)
    for _ in range(20):
        worse = tuple(int(x) for x in rng.integers(0, 2, 22))
        # a random improving walk from `worse` gives a dominating outcome
        state = dict(zip(net.variables, worse))
        for _ in range(15):
            var = net.variables[int(rng.integers(22))]
            order = net.preference(var, state)
            k = order.index(state[var])
            if k:
                state[var] = order[0]
        if tuple(state.values()) != worse:
            assert net.dominates(state, worse)
            assert not net.dominates(worse, state)


# ---------------------------------------------------------------- presentation
def test_draw_returns_axes(table2, dress):
    fig, ax = plt.subplots()
    assert table2.draw(ax=ax) is ax
    texts = [t.get_text() for t in ax.texts]
    assert "P6" in texts and any("P7=1,P8=1,P9=1: 1 ≻ 0" in t for t in texts)
    plt.close(fig)
    ax = dress.draw(max_rows=2)
    assert any("more" in t.get_text() for t in ax.texts)
    plt.close(ax.figure)


def test_errata_declared():
    keys = set(errata.table("cpnet").index)
    assert {"cpnet-table2-incomplete-cpt", "cpnet-dominance-strict", "cpnet-xml-value-types"} <= keys


def test_cpt_table_marks_the_rows_on_the_optimal_sweep(table2, dinner):
    frame = table2.cpt_table()
    assert list(frame.columns) == ["Variable", "Condition", "Preference", "printed"]
    best = table2.optimal_outcome(missing="first")
    printed = frame[frame.printed]
    # one printed row per variable, the one whose condition the optimum satisfies
    assert sorted(printed.Variable) == sorted(table2.variables)
    p6 = printed[printed.Variable == "P6"].iloc[0]
    assert p6.Condition == " ∧ ".join(f"{p} = {best[p]}" for p in table2.parents["P6"])
    d = dinner.cpt_table()
    assert d[d.printed].Condition.tolist() == ["/", "S = f"]
    assert d.printed.tolist() == [True, True, False]


def test_draw_lists_the_printed_row_first():
    net = CPNet.from_dict({"domains": {"A": [0, 1], "B": [0, 1]}, "parents": {"A": [], "B": ["A"]},
                           "cpt": {"A": [{"if": {}, "prefer": [1, 0]}],
                                   "B": [{"if": {"A": 0}, "prefer": [0, 1]},
                                         {"if": {"A": 1}, "prefer": [1, 0]}]}})
    ax = net.draw(max_rows=1)
    texts = [t.get_text() for t in ax.texts]
    plt.close(ax.figure)
    # the optimum has A = 1, so B's row "A=1" is shown and "A=0" is the one cut
    assert any(t.startswith("A=1: 1 ≻ 0") and "(1 more)" in t for t in texts)
    assert not any("A=0" in t for t in texts)


def _segment_hits_box(p0, p1, box, steps=200):
    (x0, y0), (x1, y1) = p0, p1
    for t in np.linspace(0.0, 1.0, steps):
        x, y = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
        if box.x0 <= x <= box.x1 and box.y0 <= y <= box.y1:
            return True
    return False


def test_draw_keeps_cpt_boxes_off_the_arrows(table2):
    """Fig. 6: no CPT box (P6's five rows above all) sits on an arrow."""
    from cpnet_lab.cpnet.draw import _layout

    ax = table2.draw(max_rows=8)
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    _, pos = _layout(table2)
    to_data = ax.transData.inverted()
    boxes = [t.get_bbox_patch().get_window_extent(renderer).transformed(to_data)
             for t in ax.texts if t.get_bbox_patch() is not None]
    plt.close(fig)
    assert len(boxes) == len(table2.variables)
    for u, v in table2.graph.edges:
        for box in boxes:
            assert not _segment_hits_box(pos[u], pos[v], box), (u, v)


# ---------------------------------------------------------------- large nets (small sizes; speed is benchmarked)
def _wide(n_parents, incomplete):
    names = [f"P{k}" for k in range(n_parents)]
    domains = {v: [0, 1] for v in names + ["C"]}
    cpt = {v: [{"if": {}, "prefer": [0, 1]}] for v in names}
    cpt["C"] = [{"if": {v: 0 for v in names}, "prefer": [1, 0]}]
    return CPNet(domains, {"C": names}, cpt, incomplete=incomplete)


def test_incomplete_tables_are_sparse_and_counted():
    net = _wide(40, incomplete=True)
    assert net.n_missing_rows() == 2 ** 40 - 1
    assert net.preference("C", {f"P{k}": 0 for k in range(40)}) == (1, 0)
    assert net.optimal_outcome()["C"] == 1
    assert repr(net) == f"<CPNet: 41 variables, 40 edges, acyclic, {2 ** 40 - 1} missing rows>"
    with pytest.raises(CPNetError, match="n_missing_rows"):
        net.missing_rows()
    small = _wide(3, incomplete=True)
    assert len(small.missing_rows()) == small.n_missing_rows() == 7


def test_complete_tables_past_the_limit_are_refused():
    from cpnet_lab.cpnet import MAX_CPT_ROWS
    n = MAX_CPT_ROWS.bit_length()          # 2 ** (n - 1) == MAX_CPT_ROWS < 2 ** n
    with pytest.raises(CPNetError, match=f"{2 ** n} rows, more than MAX_CPT_ROWS"):
        _wide(n, incomplete=False)


def test_displays_of_large_nets_are_bounded():
    from cpnet_lab.cpnet.display import SHOWN_VARIABLES

    class Printer:
        def __init__(self):
            self.parts = []

        def text(self, s):
            self.parts.append(s)

    net = random_cpnet(3000, max_parents=2, seed=1)
    p = Printer()
    net._repr_pretty_(p, False)
    text = "".join(p.parts)
    assert text.count("\n") == SHOWN_VARIABLES + 1 and text.endswith(f"… {3000 - SHOWN_VARIABLES} more variables")
    html = net._repr_html_()
    assert html.count("<tr>") == SHOWN_VARIABLES + 1 and "2988 more variables" in html
    assert len(repr(net)) < 80
    many = CPNet({"C": [0, 1], **{f"P{k}": [0, 1] for k in range(30)}}, {"C": [f"P{k}" for k in range(30)]},
                 {"C": [], **{f"P{k}": [{"if": {}, "prefer": [0, 1]}] for k in range(30)}}, incomplete=True)
    assert "P5, … (30 parents)" in many._repr_html_() and f"0/{2 ** 30}" in many._repr_html_()


def test_html_display_escapes_names():
    net = CPNet({"<b>": ["x&y", "z"]}, {}, {"<b>": [{"if": {}, "prefer": ["z", "x&y"]}]}, name="<i>n</i>")
    html = net._repr_html_()
    assert "&lt;b&gt;" in html and "x&amp;y" in html and "&lt;i&gt;" in html


def test_many_root_variables_build_and_answer():
    net = CPNet({f"R{k}": [0, 1] for k in range(2000)}, {},
                {f"R{k}": [{"if": {}, "prefer": [1, 0]} for _ in range(1)] for k in range(2000)})
    best = net.optimal_outcome()
    worse = dict(best, R7=0, R1999=0)
    stats = {}
    assert net.flipping_sequence(worse, best, stats=stats)[-1] == best
    assert stats["parts"] == 2 and stats["relevant"] == 2


def test_topological_order_uses_networkx_ties_by_variable_order():
    net = CPNet({"C": [0, 1], "B": [0, 1], "A": [0, 1]}, {"A": ["C"], "B": []},
                {"C": [{"if": {}, "prefer": [0, 1]}], "B": [{"if": {}, "prefer": [0, 1]}],
                 "A": [{"if": {"C": 0}, "prefer": [0, 1]}, {"if": {"C": 1}, "prefer": [1, 0]}]})
    assert net.topological_order() == ("C", "B", "A")
    assert list(net.graph.edges) == [("C", "A")] and list(net.graph.nodes) == ["C", "B", "A"]
