"""Budgets of the bounded dominance search: expanded outcomes and seconds."""

from __future__ import annotations

import math
import numbers
import time

import numpy as np

from cpnet_lab.errors import CPNetError, DominanceUndecided

__all__ = ["Budget", "RoundOver", "check_visited", "check_seconds"]


class Budget:
    """Counts expanded outcomes and watches the clock; raises DominanceUndecided when either runs out.

    Parameters
    ----------
    max_visited : int or None
        Most calls of :meth:`spend`; None for no bound.
    max_seconds : float or None
        Most seconds from construction; None for no bound.

    Examples
    --------
    >>> budget = Budget(2, None)
    >>> budget.spend(); budget.spend()
    >>> budget.spend()  # doctest: +IGNORE_EXCEPTION_DETAIL
    Traceback (most recent call last):
    cpnet_lab.errors.DominanceUndecided: the search expanded max_visited=2 outcomes
    """

    __slots__ = ("max_visited", "max_seconds", "deadline", "expanded", "cap")

    def __init__(self, max_visited, max_seconds):
        self.max_visited = check_visited(max_visited)
        self.max_seconds = check_seconds(max_seconds)
        self.deadline = None if self.max_seconds is None else time.perf_counter() + self.max_seconds
        self.expanded = 0
        self.cap = None           # end of the current round of an alternating search

    def spend(self):
        self.expanded += 1
        if self.cap is not None and self.expanded > self.cap:
            raise RoundOver
        if self.max_visited is not None and self.expanded > self.max_visited:
            raise DominanceUndecided(
                f"dominance query undecided: the search expanded max_visited={self.max_visited} outcomes "
                f"without an answer; pass a larger max_visited (or max_visited=None for no bound) to "
                f"dominates, flipping_sequence or compare")
        if self.deadline is not None and not self.expanded & 15 and time.perf_counter() > self.deadline:
            raise DominanceUndecided(
                f"dominance query undecided: the search ran past max_seconds={self.max_seconds} "
                f"({self.expanded} outcomes expanded); pass a larger max_seconds (or max_seconds=None "
                f"for no bound) to dominates, flipping_sequence or compare")


class RoundOver(Exception):
    """One direction's round of the alternating search used its share; the other direction goes next."""


def check_visited(value):
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise CPNetError(f"max_visited must be None or an int >= 1, got {value!r} ({type(value).__name__})")
    if value < 1:
        raise CPNetError(f"max_visited must be at least 1, got {value!r}")
    return int(value)


def check_seconds(value):
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise CPNetError(f"max_seconds must be None or a positive number, got {value!r} "
                         f"({type(value).__name__})")
    if not math.isfinite(value) or value <= 0:
        raise CPNetError(f"max_seconds must be a positive finite number, got {value!r}")
    return float(value)
