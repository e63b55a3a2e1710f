"""Shared pytest set-up for the unit tests and the doctests of ``cpnet_lab``.

The non-interactive Agg backend is chosen here, for test runs only; nothing
outside pytest (``make lab``, a user's kernel) sees it.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    """Close every figure a test or doctest opened, so none leaks into the next one."""
    yield
    plt.close("all")


@pytest.fixture
def rng():
    """A seeded generator from the project's one RNG factory."""
    from cpnet_lab.rng import make_rng

    return make_rng(0)
