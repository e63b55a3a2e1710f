"""Fixtures shared by the unit tests (the root conftest.py sets the backend and closes figures)."""

from __future__ import annotations

import signal

import pytest

#: Seconds a bad-input case may take before it counts as a hang.
CASE_LIMIT_S = 20


@pytest.fixture
def time_limit():
    """Fail a case that runs longer than :data:`CASE_LIMIT_S` instead of hanging the suite (SIGALRM)."""
    def expire(signum, frame):
        raise TimeoutError(f"bad-input case did not answer within {CASE_LIMIT_S} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(CASE_LIMIT_S)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)
