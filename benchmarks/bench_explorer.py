"""The α explorer as a user meets it: time from a slider release to the updated picture, in Chromium.

A committed copy of the working tree is served by ``make lab`` (as in
``tests/browser``); two scratch notebooks in the copy show the explorer, one
redrawing its figure in place (the default), one drawing a fresh figure per
update.  Playwright drags the α2 handle with the mouse to a sequence of values
covering the phase map's classes; in the page, a capture listener stamps the
``pointerup`` and the image's ``load`` event stamps the new picture, so the
time is what the user waits (kernel round trip, learning, drawing, PNG, transfer
and decoding).  Goal: median ≤ 300 ms.  Needs Chromium (``/usr/bin/chromium``).
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "browser"))
sys.path.insert(0, str(HERE))

from common import append_results, machine  # noqa: E402
from lab_page import chromium, open_notebook, run_all, running_lab, snapshot  # noqa: E402

#: α2 targets of the drags (α1 stays at the reconstruction's value): Fig. 6, no edge, extra edges...
TARGETS = [0.80, 0.70, 0.50, 0.90, 0.60, 0.75, 0.40, 0.85, 0.65, 0.30, 0.72, 0.55, 0.95, 0.45, 0.68,
           0.35, 0.78, 0.58, 0.88, 0.62]

_WATCH = """() => {
    const img = document.querySelector('.cpnet-alpha-explorer img');
    window.__up = 0; window.__loaded = 0;
    document.addEventListener('pointerup', () => { window.__up = performance.now(); }, true);
    img.addEventListener('load', () => { window.__loaded = performance.now(); });
}"""


def _notebook(path: Path, reuse: bool):
    cells = [{"cell_type": "code", "execution_count": None, "id": "c1", "metadata": {}, "outputs": [],
              "source": "from cpnet_lab.reproduction import explorer\n"
                        f"e = explorer.alpha_explorer(reuse_figure={reuse})\ne"}]
    path.write_text(json.dumps({"cells": cells, "metadata": {"kernelspec": {"name": "python3",
                     "display_name": "Python 3", "language": "python"}}, "nbformat": 4, "nbformat_minor": 5}))


def _drag(page, value: float) -> bool:
    """Drag the α2 handle to ``value``; False when the slider did not move."""
    box = page.locator(".cpnet-alpha-explorer")
    readout = box.locator(".widget-readout").nth(1)
    before = readout.inner_text()
    track = box.locator(".noUi-target").nth(1).bounding_box()
    handle = box.locator(".noUi-handle").nth(1).bounding_box()
    y = handle["y"] + handle["height"] / 2
    page.mouse.move(handle["x"] + handle["width"] / 2, y)
    page.mouse.down()
    page.mouse.move(track["x"] + value * track["width"], y, steps=4)
    page.mouse.up()
    page.wait_for_timeout(50)
    return readout.inner_text() != before


def _latencies(page, targets) -> list[float]:
    page.evaluate(_WATCH)
    samples = []
    for value in targets:
        page.evaluate("() => { window.__loaded = 0; }")
        if not _drag(page, value):
            continue
        page.wait_for_function("() => window.__loaded > window.__up", timeout=30_000)
        samples.append(page.evaluate("() => window.__loaded - window.__up") / 1000.0)
        page.wait_for_timeout(150)
    return samples


def main():
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        checkout = snapshot(tmp / "cpnet_lab")
        for reuse in (True, False):
            _notebook(checkout / "notebooks" / f"bench_{'inplace' if reuse else 'fresh'}.ipynb", reuse)
        (tmp / "jupyter").mkdir()
        with running_lab(checkout, tmp / "jupyter") as (base, token), chromium(tmp / "profile") as context:
            for name in ("bench_inplace.ipynb", "bench_fresh.ipynb"):
                page = open_notebook(context, base, token, name)
                run_all(page)
                page.locator(".cpnet-alpha-explorer img").first.wait_for()
                _latencies(page, TARGETS[:3])                      # warm-up
                results[name] = _latencies(page, TARGETS)
                page.close()
    rows = []
    for name, label in (("bench_inplace.ipynb", "in-place redraw (default)"),
                        ("bench_fresh.ipynb", "fresh figure per update")):
        s = results[name]
        rows.append([label, len(s), statistics.median(s) * 1000, max(s) * 1000, min(s) * 1000])
    ratio = rows[1][2] / rows[0][2]
    goal = "met" if rows[0][2] <= 300 else f"missed by {rows[0][2] - 300:.0f} ms"
    append_results(
        "α explorer: slider release to updated image, in Chromium",
        ["redraw", "drags", "median ms", "worst ms", "best ms"], rows,
        notes=(f"Playwright drags the α2 handle of `alpha_explorer()` (α1 = 0.23) to {len(TARGETS)} values "
               "0.30–0.95; time from the page's pointerup to the new image's load event. "
               f"Fresh / in-place median ratio {ratio:.2f}; the explorer keeps the in-place redraw. "
               f"Goal median ≤ 300 ms: {goal}. Load average at the end {os.getloadavg()[0]:.1f} "
               f"(machine shared with other jobs; {machine()})."))


if __name__ == "__main__":
    start = time.monotonic()
    main()
    print(f"({time.monotonic() - start:.0f} s)")
