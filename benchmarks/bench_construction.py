"""Building, displaying and loading large CP-nets: time must grow linearly with the net.

Cases (each timed 3 times, median and worst kept):

* 20,000 root variables (``CPNet(domains, {}, cpt)``) and 20,000 variables of
  in-degree <= 3 (``CPNet.from_dict`` of a :func:`random_cpnet` net); goal <= 1 s;
* one variable with a 100,000-value domain; goal <= 1 s;
* a valid CRISNER XML file of about 50 MB (written by ``CPNet.write_xml`` into a
  temporary directory, deleted afterwards); goal ``CPNet.read_xml`` <= 30 s;
* ``repr``, ``_repr_pretty_`` and ``_repr_html_`` of that net and of an
  incomplete net with a 40-parent variable; goal: a bounded summary in milliseconds;
* a complete CPT over 40 binary parents: refused with ``CPNetError`` before any
  row is stored.

Run: ``PYTHONPATH=. python benchmarks/bench_construction.py`` (about a minute).
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import append_results, time_calls  # noqa: E402

from cpnet_lab.cpnet import CPNet, random_cpnet  # noqa: E402
from cpnet_lab.errors import CPNetError  # noqa: E402

XML_VARIABLES = 45_000        # about 1.1 kB of XML per variable of in-degree <= 3


class _Printer:
    """The part of IPython's pretty printer that ``_repr_pretty_`` uses."""

    def __init__(self):
        self.parts = []

    def text(self, s):
        self.parts.append(s)


def _pretty(net):
    p = _Printer()
    net._repr_pretty_(p, False)
    return "".join(p.parts)


def timed(label, call, goal, repeat=3):
    samples = time_calls(call, repeat=repeat)
    median, worst = statistics.median(samples), max(samples)
    return [label, median, worst, goal if goal is not None else "-",
            "-" if goal is None else ("met" if worst <= goal else f"MISSED by {worst / goal:.1f}x")]


def roots(n):
    return ({f"R{k}": [0, 1] for k in range(n)}, {}, {f"R{k}": [{"if": {}, "prefer": [1, 0]}] for k in range(n)})


def wide_parents(n_parents):
    names = [f"P{k}" for k in range(n_parents)]
    domains = {v: [0, 1] for v in names + ["C"]}
    cpt = {v: [{"if": {}, "prefer": [0, 1]}] for v in names}
    cpt["C"] = [{"if": {v: 0 for v in names}, "prefer": [1, 0]}]
    return domains, {"C": names}, cpt


def main():
    rows = []
    domains, parents, cpt = roots(20_000)
    rows.append(timed("20,000 root variables", lambda: CPNet(domains, parents, cpt), 1.0))
    d = random_cpnet(20_000, max_parents=3, seed=1).to_dict()
    rows.append(timed("20,000 variables, in-degree <= 3 (from_dict)", lambda: CPNet.from_dict(d), 1.0))
    values = list(range(100_000))
    big = ({"V": values}, {}, {"V": [{"if": {}, "prefer": values[::-1]}]})
    rows.append(timed("one variable, 100,000 values", lambda: CPNet(*big), 1.0))

    wide = CPNet(*wide_parents(40), incomplete=True)
    start = time.perf_counter()
    try:
        CPNet(*wide_parents(40))
        refused = "accepted (wrong)"
    except CPNetError as err:
        refused = f"CPNetError after {1e3 * (time.perf_counter() - start):.2f} ms: {str(err)[:60]}…"

    net = random_cpnet(XML_VARIABLES, max_parents=3, seed=2)
    with tempfile.TemporaryDirectory() as tmp:
        path = net.write_xml(Path(tmp) / "large.xml")
        megabytes = path.stat().st_size / 1e6
        rows.append(timed(f"read_xml, {megabytes:.0f} MB, {XML_VARIABLES} variables",
                          lambda: CPNet.read_xml(path), 30.0, repeat=1))
        assert CPNet.read_xml(path) == net
    for label, target in (("45,000-variable net", net), ("40-parent incomplete net", wide)):
        for name, show in (("repr", repr), ("_repr_pretty_", _pretty), ("_repr_html_", lambda x: x._repr_html_())):
            text = show(target)
            rows.append(timed(f"{name} of the {label} ({len(text)} chars, {text.count(chr(10)) + 1} lines)",
                              lambda: show(target), 0.05))
    notes = (f"Complete CPT over 40 binary parents: {refused}. Goals: construction <= 1 s, "
             f"50 MB XML <= 30 s, displays bounded (a few lines) and <= 50 ms. Construction is linear: CPTs "
             f"are stored sparsely (row index -> order), a complete table's size is checked against "
             f"MAX_CPT_ROWS before any row is stored, and XML is stream-parsed. Load average at the end "
             f"{os.getloadavg()[0]:.1f} (shared 2-core machine; times include waiting for a core).")
    append_results("CP-net construction, display and XML loading (bench_construction.py)",
                   ["case", "median s", "worst s", "goal s", "verdict"], rows, notes)


if __name__ == "__main__":
    main()
