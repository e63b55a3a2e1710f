"""The α explorer in JupyterLab, in Chromium: sliders moved, readouts and picture follow.

A scratch notebook under ``notebooks/build/`` of the served copy (ignored by
git, so the suite's clean-``git status`` check is not affected) shows the
default explorer, ``widgets.alpha_explorer()``.  Each move is checked against
the package computed here: the readouts (α1, α2, structure, edge count,
optimum) and the very PNG bytes of the picture the page shows.
"""

from __future__ import annotations

import base64
import json
import warnings

import pytest

from lab_page import SHOTS, error_outputs, open_notebook, run_all, shutdown_kernel

from cpnet_lab.learning import EvidenceCounts
from cpnet_lab.reproduction import dataset
from cpnet_lab.reproduction import explorer_plots as plots

NOTEBOOK = "build/explorer_check.ipynb"
PANEL = ".jp-NotebookPanel:not(.lm-mod-hidden) .cpnet-alpha-explorer"
#: The visible picture of the explorer (the others are stacked under it, hidden).
_VISIBLE = ("const visible = s => Array.from(document.querySelectorAll(s + ' img'))"
            ".find(i => getComputedStyle(i).visibility === 'visible');")
#: The picture is decoded and laid out (an <img> in the DOM may still be empty or 0 px high).
_SHOWN = "s => { " + _VISIBLE + """ const i = visible(s);
    return !!i && i.complete && i.naturalWidth > 0 && i.getBoundingClientRect().height > 0; }"""
_PNG = "async s => { " + _VISIBLE + """ const i = visible(s);
    const bytes = new Uint8Array(await (await fetch(i.src)).arrayBuffer());
    let text = ''; for (let k = 0; k < bytes.length; k++) text += String.fromCharCode(bytes[k]);
    return btoa(text); }"""
_ARRIVED = "([s, a1, a2, src]) => { " + _VISIBLE + """ const box = document.querySelector(s), i = visible(s);
    return !box.querySelector('.cpnet-drawing') && box.querySelector('.cpnet-alpha1').textContent === a1 &&
           box.querySelector('.cpnet-alpha2').textContent === a2 &&
           !!i && (src === null || (i.src !== src && i.complete && i.naturalWidth > 0)); }"""
_SRC = "s => { " + _VISIBLE + " return visible(s).src; }"
_SIZE = "s => { " + _VISIBLE + " const i = visible(s); return [i.naturalWidth, i.naturalHeight]; }"


@pytest.fixture(scope="module")
def explorer_page(lab, browser_context):
    base, token, checkout = lab
    folder = checkout / "notebooks" / "build"
    folder.mkdir(exist_ok=True)
    source = "from cpnet_lab.reproduction import widgets\nexplorer = widgets.alpha_explorer()\nexplorer"
    (folder / "explorer_check.ipynb").write_text(json.dumps({
        "cells": [{"cell_type": "code", "execution_count": None, "id": "explorer", "metadata": {},
                   "outputs": [], "source": source}],
        "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
        "nbformat": 4, "nbformat_minor": 5}))
    page = open_notebook(browser_context, base, token, NOTEBOOK)
    run_all(page)
    assert not error_outputs(page), error_outputs(page)
    page.wait_for_function(_SHOWN, arg=PANEL, timeout=120_000)
    page.locator(PANEL).scroll_into_view_if_needed()
    yield page
    page.close()
    shutdown_kernel(base, token, "explorer_check.ipynb")


def _readouts(page) -> dict:
    box = page.locator(PANEL)
    return {name: box.locator(f".cpnet-{name}").inner_text()
            for name in ("alpha1", "alpha2", "structure", "edges", "optimum")}


def _expected(a1: float, a2: float) -> tuple[dict, bytes]:
    r = plots.learned_at(EvidenceCounts(dataset.database()), a1, a2)
    readouts = {"alpha1": f"{a1:.2f}", "alpha2": f"{a2:.2f}", "structure": r.structure,
                "edges": str(len(r.learned.structure.edges)), "optimum": r.optimum}
    return readouts, r.png()


def _shown_png(page) -> bytes:
    return base64.b64decode(page.evaluate(_PNG, PANEL))


def _src(page) -> str:
    return page.evaluate(_SRC, PANEL)


def _type_value(page, index: int, value: float):
    readout = page.locator(PANEL).locator(".widget-readout").nth(index)
    readout.click()
    readout.press("Control+a")
    readout.type(f"{value:.2f}")
    readout.press("Enter")


#: The kernel has heard slider ``i``: the explorer's readout equals the slider's own.
_SETTLED = """([s, i]) => { const box = document.querySelector(s);
    const slider = box.querySelectorAll('.widget-readout')[i].textContent;
    return box.querySelector(i === 0 ? '.cpnet-alpha1' : '.cpnet-alpha2').textContent === slider; }"""


def _drag(page, index: int, value: float) -> float:
    """Drag slider ``index``'s handle to ``value`` of its track, as a person does; returns the readout.

    The kernel must hear the release: the explorer's own readout (kernel side) must come to equal
    the slider's readout (browser side).  A drag whose release the kernel never hears is retried
    once, with a warning; twice is a failure, with a screenshot in ``build/browser/``.
    """
    box = page.locator(PANEL)
    for attempt in (1, 2):
        page.evaluate("() => document.activeElement && document.activeElement.blur()")
        box.scroll_into_view_if_needed()
        track = box.locator(".noUi-target").nth(index).bounding_box()
        handle = box.locator(".noUi-handle").nth(index).bounding_box()
        y = handle["y"] + handle["height"] / 2
        page.mouse.move(handle["x"] + handle["width"] / 2, y)
        page.mouse.down()
        page.mouse.move(track["x"] + value * track["width"], y, steps=5)
        page.mouse.up()
        landed = box.locator(".widget-readout").nth(index).inner_text()
        try:
            page.wait_for_function(_SETTLED, arg=[PANEL, index], timeout=20_000)
            return float(landed)
        except Exception:
            shown = _readouts(page)
            page.screenshot(path=str(SHOTS / f"explorer_drag_unheard_{attempt}.png"))
            if attempt == 2:
                raise AssertionError(f"the kernel never heard the drag: slider reads {landed}, "
                                     f"the explorer shows {shown}") from None
            warnings.warn(f"drag of slider {index} to {landed} not heard by the kernel "
                          f"(explorer shows {shown}); dragging again", stacklevel=2)


def _arrive(page, a1: float, a2: float, old_src: str | None):
    try:
        page.wait_for_function(_ARRIVED, arg=[PANEL, f"{a1:.2f}", f"{a2:.2f}", old_src], timeout=60_000)
    except Exception:
        page.screenshot(path=str(SHOTS / "explorer_not_arrived.png"))
        raise AssertionError(f"the explorer never showed α1 = {a1:.2f}, α2 = {a2:.2f} with a new picture: "
                             f"it shows {_readouts(page)} (screenshot explorer_not_arrived.png)") from None


def test_sliders_move_readouts_and_picture(explorer_page):
    page = explorer_page
    readouts, png = _expected(dataset.ALPHA1, dataset.ALPHA2)
    assert readouts["structure"] == "Fig. 6" and readouts["optimum"] == dataset.PAPER_OPTIMUM
    assert _readouts(page) == readouts
    assert _shown_png(page) == png
    size = page.evaluate(_SIZE, PANEL)
    assert size == [int(v * 100) for v in plots.FIGSIZE]
    page.locator(PANEL).screenshot(path=str(SHOTS / "explorer_default.png"))

    # α2 up: no edge, a new picture
    before = _src(page)
    _type_value(page, 1, 0.80)
    _arrive(page, dataset.ALPHA1, 0.80, before)
    readouts, png = _expected(dataset.ALPHA1, 0.80)
    assert _readouts(page) == readouts and readouts["structure"] == "no edge"
    assert _shown_png(page) == png

    # α1 up at α2 = 0.80: still no edge, so the same picture, and the readouts follow
    before = _src(page)
    _type_value(page, 0, 0.40)
    _arrive(page, 0.40, 0.80, None)
    assert _readouts(page) == _expected(0.40, 0.80)[0]
    assert _src(page) == before

    # α2 down with the mouse, to dense networks: whatever value the drag lands on, picture and readouts match it
    before = _src(page)
    landed = _drag(page, 1, 0.45)
    assert landed < 0.6
    _arrive(page, 0.40, landed, before)
    readouts, png = _expected(0.40, landed)
    assert _readouts(page) == readouts and int(readouts["edges"]) > 8
    assert _shown_png(page) == png
    page.locator(PANEL).screenshot(path=str(SHOTS / "explorer_moved.png"))

    # back to the defaults: Fig. 6 again (from the cache)
    _type_value(page, 0, dataset.ALPHA1)
    _arrive(page, dataset.ALPHA1, landed, None)
    before = _src(page)
    _type_value(page, 1, dataset.ALPHA2)
    _arrive(page, dataset.ALPHA1, dataset.ALPHA2, before)
    readouts, png = _expected(dataset.ALPHA1, dataset.ALPHA2)
    assert _readouts(page) == readouts
    assert _shown_png(page) == png
    assert not error_outputs(page)
