"""The series in JupyterLab, in Chromium: Run All, figures inline, the explorer, the gallery, the animation.

One JupyterLab (``make lab`` in a committed copy of the working tree, see
conftest.py) serves every test; each notebook is run once, in series order,
and the pages of notebooks 00, 04 and 07 stay open for the scenario tests.
"""

from __future__ import annotations

import subprocess
import time

import pytest


from lab_page import (SHOTS, animation_frames, code_cells, error_outputs, figure_cells, images_per_cell, open_notebook, run_all,
                      save, shutdown_kernel)

from cpnet_lab import paths

NOTEBOOKS = sorted(p.name for p in paths.notebooks_dir().glob("[0-9][0-9]_*.ipynb"))
KEEP_OPEN = {"00_overview.ipynb", "04_cpnet_structure_learning.ipynb", "07_ik_replay.ipynb"}


@pytest.fixture(scope="session")
def pages():
    """Notebook name -> its page after Run All (only those of KEEP_OPEN stay open)."""
    return {}


def _status(checkout, *paths_):
    return subprocess.run(["git", "status", "--porcelain", "--", *paths_], cwd=checkout,
                          capture_output=True, text=True, check=True).stdout


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_run_all_shows_figures_and_no_error(lab, browser_context, pages, name):
    """Run All in the browser: no error output, an image in every cell that makes a figure, saved clean."""
    base, token, checkout = lab
    opened = time.monotonic()
    page = open_notebook(browser_context, base, token, name)
    seconds = run_all(page)
    print(f"{name}: kernel ready in {time.monotonic() - opened - seconds:.1f} s, Run All {seconds:.1f} s")
    errors = error_outputs(page)
    makes_figure = figure_cells(checkout / "notebooks" / name)
    images = images_per_cell(page)
    assert len(images) == len(makes_figure)
    first = next((k for k, m in enumerate(makes_figure) if m), None)
    if first is not None:
        code_cells(page).nth(first).scroll_into_view_if_needed()
    page.screenshot(path=str(SHOTS / f"{name[:2]}_run_all.png"))
    assert not errors, errors
    missing = [k for k, (m, n) in enumerate(zip(makes_figure, images)) if m and n == 0]
    assert not missing, f"code cells {missing} make a figure but show no image"
    saving = time.monotonic()
    save(page)
    print(f"{name}: saved in {time.monotonic() - saving:.1f} s")
    status = _status(checkout, "notebooks")
    diff = subprocess.run(["git", "diff", "--no-textconv", "--", "notebooks"], cwd=checkout,
                          capture_output=True, text=True).stdout
    assert status == "", f"the saved notebook differs from the committed one:\n{diff[:3000]}"
    if name in KEEP_OPEN:
        pages[name] = page
    else:
        page.close()
        shutdown_kernel(base, token, name)


def test_git_status_clean_after_run_all_and_autosave(lab, pages):
    """nbstripout, installed as the git filter by make lab, keeps every autosaved notebook clean."""
    base, token, checkout = lab
    if len(pages) < len(KEEP_OPEN):
        pytest.skip("needs the Run All tests")
    time.sleep(12)                                   # one autosave interval (10 s in the test settings)
    assert "filter=nbstripout" in (checkout / ".gitattributes").read_text()
    config = subprocess.run(["git", "config", "filter.nbstripout.clean"], cwd=checkout,
                            capture_output=True, text=True).stdout
    assert "nbstripout" in config
    assert _status(checkout, "notebooks") == ""
    dirty = [line for line in _status(checkout).splitlines()
             if not line[3:].startswith(("figures/", "data/derived/"))]
    assert dirty == [], dirty


def _page(pages, name):
    if name not in pages:
        pytest.skip(f"{name} was not run (see test_run_all_shows_figures_and_no_error)")
    return pages[name]


def test_gallery_shows_its_images(pages):
    from cpnet_lab.series import PAPER_FIGURES

    page = _page(pages, "00_overview.ipynb")
    expected = sum((paths.figures_dir() / f"{n}.png").exists() for n in PAPER_FIGURES)
    gallery = page.locator(".jp-CodeCell", has_text="Image(filename=").first
    gallery.scroll_into_view_if_needed()
    count = gallery.evaluate("c => Array.from(c.querySelectorAll('.jp-OutputArea img'))"
                             ".filter(i => i.naturalWidth > 100).length")
    page.screenshot(path=str(SHOTS / "00_gallery.png"))
    assert expected > 0 and count == expected


#: The explorer of the notebook in front (a restored workspace may hold other notebooks' tabs, hidden).
EXPLORER = ".jp-NotebookPanel:not(.lm-mod-hidden) .cpnet-alpha-explorer"


def _explorer(page):
    box = page.locator(EXPLORER).first
    box.scroll_into_view_if_needed()
    return box


def _visible_image(box):
    """The picture shown (the explorer stacks the pictures it has sent, all others hidden)."""
    return box.locator("img").filter(visible=True).first


def _picture(box) -> str:
    return _visible_image(box).get_attribute("src")


def _optimum(box) -> str:
    return box.locator(".cpnet-optimum").first.inner_text()


def _set_slider(box, index: int, value: float):
    readout = box.locator(".widget-readout").nth(index)
    readout.click()
    readout.press("Control+a")
    readout.type(f"{value:.2f}")
    readout.press("Enter")


def _wait_change(box, before_src, seconds=30):
    deadline = time.monotonic() + seconds
    while _picture(box) == before_src:
        if time.monotonic() > deadline:
            raise TimeoutError("the explorer's picture did not change")
        time.sleep(0.05)


def test_explorer_renders_and_follows_alpha2(pages):
    from cpnet_lab.learning import EvidenceCounts
    from cpnet_lab.reproduction import dataset
    from cpnet_lab.reproduction import explorer_plots as plots

    page = _page(pages, "04_cpnet_structure_learning.ipynb")
    box = _explorer(page)
    img = _visible_image(box)
    assert img.evaluate("i => i.naturalWidth") == int(plots.FIGSIZE[0] * 100)
    counts = EvidenceCounts(dataset.database())
    at_08 = plots.learned_at(counts, dataset.ALPHA1, 0.8).optimum
    assert _optimum(box) == dataset.PAPER_OPTIMUM
    box.screenshot(path=str(SHOTS / "04_explorer_default.png"))
    side = box.locator(".cpnet-optimum").first.bounding_box()
    frame = box.bounding_box()
    assert side["x"] + side["width"] <= frame["x"] + frame["width"] + 1, "readout cut off"
    start = _picture(box)
    _set_slider(box, 1, 0.8)
    _wait_change(box, start)
    page.wait_for_function("([s, o]) => document.querySelector(s).textContent === o",
                           arg=[f"{EXPLORER} .cpnet-optimum", at_08])
    assert "0.80" in box.locator(".cpnet-alpha2").inner_text()
    box.screenshot(path=str(SHOTS / "04_explorer_alpha2_0.8.png"))
    moved = _picture(box)
    _set_slider(box, 1, dataset.ALPHA2)
    _wait_change(box, moved)
    page.wait_for_function("([s, o]) => document.querySelector(s).textContent === o",
                           arg=[f"{EXPLORER} .cpnet-optimum", dataset.PAPER_OPTIMUM])
    assert img.evaluate("i => [i.naturalWidth, i.naturalHeight]") == [int(v * 100) for v in plots.FIGSIZE]


def test_explorer_export_shows_what_it_wrote(pages, lab):
    base, token, checkout = lab
    page = _page(pages, "04_cpnet_structure_learning.ipynb")
    box = _explorer(page)
    box.get_by_role("button", name="Export").click()
    note = box.get_by_text("fig6_cpnet_a1-")
    note.first.wait_for()
    text = box.inner_text()
    from cpnet_lab.reproduction import dataset

    stem = f"fig6_cpnet_a1-{dataset.ALPHA1:.2f}_a2-{dataset.ALPHA2:.2f}"    # the explorer's defaults
    assert f"figures/explorer/{stem}.png" in text
    assert (checkout / "figures" / "explorer" / f"{stem}.pdf").is_file()
    box.screenshot(path=str(SHOTS / "04_explorer_export.png"))


def test_animation_is_inline_and_plays(pages):
    """Notebook 07's animation: a JavaScript animation (to_jshtml) or an <img> GIF, whose pixels change."""
    page = _page(pages, "07_ik_replay.ipynb")
    frames = animation_frames(page, SHOTS / "07_animation")
    assert frames, "no inline animation in notebook 07"
    assert len(set(frames)) > 1, "the animation shows one still frame"
