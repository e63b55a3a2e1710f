"""The α explorer as a user meets it: time from a slider release to the new picture, in Chromium.

A committed copy of this working tree is served by ``make lab`` (as in
``tests/browser``, settings and workspace in a temporary directory, a free
port, a random token); a scratch notebook in the copy shows
``widgets.alpha_explorer(precompute=False)``, so that pictures are drawn only
when the sliders reach them.  Playwright drags the α2 handle with the mouse
(α1 stays at the data set's ``ALPHA1``) to the middle of each α2 interval with
its own picture, first to pictures not drawn yet ("first draw"), then back to
pictures drawn before ("cached"), in ``ROUNDS`` rounds, each on a fresh
explorer (the cell is run again).  In the page, a capture listener stamps the
``pointerup``; the new picture is stamped when it is visible and loaded (the
explorer stacks the pictures it has sent and shows one: a style change for a
picture sent before, an image ``load`` event for a new one) and a mutation
observer stamps the readouts beside it, so the time is what the user waits
(kernel round trip, learning, drawing, PNG, transfer and decoding if needed).
Whether a move needed a drawing is decided here from the readouts, with the
explorer's own key (:func:`cpnet_lab.reproduction.explorer_plots.picture_key`).
The time the explorer needs to draw ahead (``precompute``) is measured in
this process.  Goal: median ≤ 100 ms for cached pictures.

Needs Chromium (``CPNET_LAB_CHROMIUM``, default ``/usr/bin/chromium``) and
the venv's JupyterLab (``CPNET_LAB_PYTHON``, default this interpreter).
"""

from __future__ import annotations

import json
import os
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))                    # this tree's cpnet_lab, as the served copy
sys.path.insert(0, str(HERE.parent / "tests" / "browser"))
sys.path.insert(0, str(HERE))

from common import RESULTS, append_results, machine  # noqa: E402
from lab_page import chromium, open_notebook, run_all, running_lab, snapshot  # noqa: E402

#: Rounds, each on a fresh explorer.
ROUNDS = 3
#: α2 intervals narrower than this (in slider steps of 0.01) are not targeted: a mouse drag may miss them.
MIN_STEPS = 3
NOTEBOOK = "bench_explorer.ipynb"
PANEL = ".jp-NotebookPanel:not(.lm-mod-hidden) .cpnet-alpha-explorer"

_VISIBLE = ("const visible = s => Array.from(document.querySelectorAll(s + ' img'))"
            ".find(i => getComputedStyle(i).visibility === 'visible');")
#: The explorer's picture in the notebook in front, decoded and laid out (not merely in the DOM), and new.
_SHOWN = "s => { " + _VISIBLE + """ const i = visible(s);
    return !!i && i.complete && i.naturalWidth > 0 && i.getBoundingClientRect().height > 0 &&
           i !== window.__img; }"""
#: Stamps: the pointerup, the readouts' update, the moment another picture is visible and loaded
#: (a picture sent before is shown by a style change; a new one also waits for its load event).
_WATCH = "s => { " + _VISIBLE + """
    const box = document.querySelector(s);
    window.__img = visible(s); window.__shown = window.__img;
    window.__up = 0; window.__loaded = 0; window.__info = 0;
    if (!window.__watching) {
        document.addEventListener('pointerup', () => { window.__up = performance.now(); }, true);
        window.__watching = true;
    }
    const check = () => { const i = visible(s);
        if (i && i !== window.__shown && i.complete && i.naturalWidth > 0) {
            window.__shown = i; window.__loaded = performance.now(); } };
    document.addEventListener('load', check, true);
    new MutationObserver(check).observe(box.querySelector('.cpnet-pictures'),
        {attributes: true, attributeFilter: ['style'], subtree: true, childList: true});
    const info = box.querySelector('.cpnet-alpha2').closest('.widget-html');
    new MutationObserver(() => { window.__info = performance.now(); })
        .observe(info, {childList: true, subtree: true, characterData: true});
}"""


def _notebook(path: Path):
    source = "from cpnet_lab.reproduction import widgets\nexplorer = widgets.alpha_explorer(precompute=False)\nexplorer"
    cells = [{"cell_type": "code", "execution_count": None, "id": "bench", "metadata": {}, "outputs": [],
              "source": source}]
    path.write_text(json.dumps({"cells": cells, "metadata": {"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}}, "nbformat": 4,
        "nbformat_minor": 5}))


def targets(counts, alpha1: float, start: float, seed: int = 1):
    """α2 values: the middle of each interval of the α2 slider with its own picture.

    Returns (first pass: every picture but the start's, once; second pass: every
    picture again, shuffled, never the same picture twice in a row).
    """
    from cpnet_lab.reproduction import explorer_plots as plots

    grid = [k / 100 for k in range(101)]
    runs = []                                          # [key, first α2, last α2]
    for a2 in grid:
        key = plots.learned_at(counts, alpha1, a2).key
        if runs and runs[-1][0] == key:
            runs[-1][2] = a2
        else:
            runs.append([key, a2, a2])
    start_key = plots.learned_at(counts, alpha1, start).key
    wide = [(key, round((lo + hi) / 2, 2)) for key, lo, hi in runs if round((hi - lo) * 100) + 1 >= MIN_STEPS]
    first = [(k, v) for k, v in wide if k != start_key]
    first = list({k: (k, v) for k, v in first}.values())
    again = list({k: (k, v) for k, v in wide}.values())
    rng = random.Random(seed)
    while True:
        rng.shuffle(again)
        keys = [first[-1][0]] + [k for k, _ in again]
        if all(a != b for a, b in zip(keys, keys[1:])):
            return [v for _, v in first], [v for _, v in again]


def _drag(page, value: float):
    """Drag the α2 handle to ``value``; returns the slider's readout after the release."""
    box = page.locator(PANEL)
    track = box.locator(".noUi-target").nth(1).bounding_box()
    handle = box.locator(".noUi-handle").nth(1).bounding_box()
    y = handle["y"] + handle["height"] / 2
    page.mouse.move(handle["x"] + handle["width"] / 2, y)
    page.mouse.down()
    page.mouse.move(track["x"] + value * track["width"], y, steps=4)
    page.mouse.up()
    return float(box.locator(".widget-readout").nth(1).inner_text())


def _readouts(page):
    box = page.locator(PANEL)
    return float(box.locator(".cpnet-alpha1").inner_text()), float(box.locator(".cpnet-alpha2").inner_text())


def _moves(page, counts, values, seen: set, current: list, samples: dict):
    from cpnet_lab.reproduction import explorer_plots as plots

    for value in values:
        page.evaluate("() => { window.__loaded = 0; window.__info = 0; window.__up = 0; }")
        before = _readouts(page)
        slider = _drag(page, value)
        if abs(slider - before[1]) < 1e-9:
            continue                                   # the handle did not move: no update asked for
        page.wait_for_function("() => window.__info > window.__up && window.__up > 0", timeout=60_000)
        a1, a2 = _readouts(page)
        assert abs(a2 - slider) < 1e-9, (a2, slider)
        key = plots.learned_at(counts, a1, a2).key
        readout = page.evaluate("() => window.__info - window.__up")
        if key == current[0]:
            samples["same picture"].append((None, readout))
        else:
            page.wait_for_function("() => window.__loaded > window.__up", timeout=60_000)
            image = page.evaluate("() => window.__loaded - window.__up")
            samples["cached" if key in seen else "first draw"].append((image, readout))
        seen.add(key)
        current[0] = key
        page.wait_for_timeout(150)


def _fresh_explorer(page, first: bool):
    """Run the cell (again) and wait until the new explorer's picture is shown."""
    if first:
        run_all(page)
    else:
        page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-CodeCell .jp-InputArea-editor").first.click()
        page.keyboard.press("Control+Enter")
    page.wait_for_function(_SHOWN, arg=PANEL, timeout=120_000)
    page.locator(PANEL).scroll_into_view_if_needed()
    page.evaluate(_WATCH, PANEL)


def _precompute_seconds():
    from cpnet_lab.reproduction import widgets

    explorer = widgets.alpha_explorer(precompute=False)
    start = time.perf_counter()
    drawn = explorer.precompute()
    return time.perf_counter() - start, drawn


def _update_summary(text: str):
    """Replace this benchmark's row of the summary table at the top of RESULTS.md."""
    lines = RESULTS.read_text(encoding="utf-8").splitlines(keepends=True)
    row = f"| `bench_explorer.py` | {text} | ≤ 100 ms (cached) |\n"
    for k, line in enumerate(lines):
        if line.startswith("| `bench_explorer.py` |"):
            lines[k] = row
            RESULTS.write_text("".join(lines), encoding="utf-8")
            return


def main():
    from cpnet_lab.learning import EvidenceCounts
    from cpnet_lab.reproduction import dataset
    from cpnet_lab.reproduction import explorer_plots as plots

    counts = EvidenceCounts(dataset.database())
    first_pass, second_pass = targets(counts, dataset.ALPHA1, dataset.ALPHA2)
    samples = {"first draw": [], "cached": [], "same picture": []}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        checkout = snapshot(tmp / "cpnet_lab")
        _notebook(checkout / "notebooks" / NOTEBOOK)
        (tmp / "jupyter").mkdir()
        with running_lab(checkout, tmp / "jupyter") as (base, token), chromium(tmp / "profile") as context:
            page = open_notebook(context, base, token, NOTEBOOK)
            for round_ in range(ROUNDS):
                _fresh_explorer(page, round_ == 0)
                start = _readouts(page)
                current = [plots.learned_at(counts, *start).key]
                seen = {current[0]}
                _moves(page, counts, first_pass, seen, current, samples)
                _moves(page, counts, second_pass, seen, current, samples)
            page.close()
    seconds, drawn = _precompute_seconds()
    rows = []
    for label in ("first draw", "cached"):
        image = [s[0] for s in samples[label]]
        readout = [s[1] for s in samples[label]]
        rows.append([label, len(image), statistics.median(image), max(image), min(image),
                     statistics.median(readout)])
    same = [s[1] for s in samples["same picture"]]
    cached = rows[1][2]
    goal = "met" if cached <= 100 else f"missed by {cached - 100:.0f} ms"
    moves = len(samples["first draw"]) + len(samples["cached"]) + len(same)
    append_results(
        "α explorer: slider release to new image, in Chromium, cached and first-drawn pictures",
        ["picture", "moves", "median ms", "worst ms", "best ms", "readouts median ms"], rows,
        notes=(f"Playwright drags the α2 handle of `widgets.alpha_explorer(precompute=False)` "
               f"(α1 = {dataset.ALPHA1:g}, the data set's `ALPHA1`) with the mouse, {moves} moves in "
               f"{ROUNDS} rounds on a fresh explorer each: first to the middle of each α2 interval with its "
               f"own picture ({len(first_pass)} values), then back to all {len(second_pass)} in shuffled "
               "order; time from the page's pointerup until the new picture is visible and loaded (a "
               "picture sent before is shown by a style change, a new one after its image's load event; "
               "readouts: to the readout widget's update). 'first draw' moves reach a network not drawn yet by that "
               "explorer, 'cached' ones a network drawn before"
               + (f"; {len(same)} moves kept the same picture (readouts only, median "
                  f"{statistics.median(same):.0f} ms)" if same else "")
               + f". Drawing ahead (`explorer.precompute()`, one picture per structure on the sliders' "
               f"0.01 grid, what the default explorer does while the kernel is idle): {drawn} pictures "
               f"in {seconds:.1f} s, in this process. Goal median ≤ 100 ms (cached): {goal}. Load "
               f"average at the end {os.getloadavg()[0]:.1f} (machine shared with other jobs)."))
    _update_summary(f"slider release to new image in Chromium: median {cached:.0f} ms cached, "
                    f"{rows[0][2]:.0f} ms first draw ({time.strftime('%Y-%m-%d', time.gmtime())})")


if __name__ == "__main__":
    start = time.monotonic()
    main()
    print(f"({time.monotonic() - start:.0f} s)")
