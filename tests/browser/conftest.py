"""The notebooks in JupyterLab, driven in a real Chromium by Playwright.

Collected only when ``CPNET_LAB_BROWSER=1`` (``make browser-test`` sets it), so
``pytest tests`` stays a fast unit run.  Set-up, once per session
(:mod:`lab_page` does the work):

* a copy of the checkout (the working tree, uncommitted changes included)
  committed into a fresh git repository, so Run All and autosave can be
  checked against ``git status`` without touching the real checkout;
* ``make lab`` in that copy (which installs the nbstripout git filter and the
  pre-save hook), on 127.0.0.1 at a free port with a random token, settings in
  a temporary directory; stopped at the end by its own process group;
* Chromium (``CPNET_LAB_CHROMIUM``, default ``/usr/bin/chromium``) launched by
  Playwright through ``executable_path`` with a fresh user-data directory.

Screenshots go to ``build/browser/`` of the real checkout.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from lab_page import CHROMIUM, SHOTS, chromium, running_lab, snapshot

if os.environ.get("CPNET_LAB_BROWSER") != "1":
    collect_ignore_glob = ["test_*.py"]


@pytest.fixture(scope="session")
def checkout(tmp_path_factory) -> Path:
    """A committed copy of the working tree, with nothing stale in it."""
    if not Path(CHROMIUM).is_file():
        pytest.skip(f"no Chromium at {CHROMIUM}: apt-get install chromium")
    return snapshot(tmp_path_factory.mktemp("lab") / "cpnet_lab")


@pytest.fixture(scope="session")
def lab(checkout, tmp_path_factory):
    """``make lab`` in the copy; yields (base URL, token, checkout)."""
    with running_lab(checkout, tmp_path_factory.mktemp("jupyter")) as (base, token):
        yield base, token, checkout


@pytest.fixture(scope="session")
def browser_context(tmp_path_factory):
    """A Chromium context of Playwright (Debian's chromium, fresh profile)."""
    if not Path(CHROMIUM).is_file():
        pytest.skip(f"no Chromium at {CHROMIUM}: apt-get install chromium")
    SHOTS.mkdir(parents=True, exist_ok=True)
    with chromium(tmp_path_factory.mktemp("chromium-profile")) as context:
        yield context
