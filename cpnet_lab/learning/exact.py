"""Exact threshold tests: the learner's evidences and scores are ratios of counts.

Every quantity Alg. 2 compares with a threshold -- ``E(Pm) = |O_Pm| / |P|``,
``E(Pn=b|Pm)`` and ``g1 = max(N, 1 - N)`` -- is a ratio of two comparison
counts.  They are compared as :class:`fractions.Fraction`, never as floats,
so that equal ratios are equal (``2/3`` reached as ``1 - 1/3`` and as ``2/3``)
and the documented tie-break decides between them.

A threshold given as a float means the *simplest fraction that rounds to that
float* (the one with the smallest denominator in the float's rounding
interval).  For a decimal typed with up to 7 significant digits that is the
decimal itself -- ``0.7`` is ``7/10``, ``0.23`` is ``23/100`` -- and the float
of a ratio of counts reads back as the ratio: ``2/3`` in Python is the float
``0.6666666666666666`` and means ``Fraction(2, 3)``, so a threshold written
``2/3`` (or copied from a printed g3) sits exactly on the ratio and the strict
test decides the tie.  (A longer decimal may read as a fraction with a large
denominator that rounds to the same float; no ratio with a smaller
denominator lies between the two, so every count ratio compares the same.)
``Fraction`` and ``Decimal`` values are taken as they
are.  Strings and booleans are refused, not converted.

:class:`RatioScale` turns arrays of ratios into integer ranks, so that the
fast learner and the phase map test thresholds on whole arrays exactly: a
ratio passes ``alpha`` iff its rank is at least the rank ``alpha`` would take.
"""

from __future__ import annotations

import bisect
import math
from decimal import Decimal
from fractions import Fraction
from numbers import Integral

import numpy as np

from cpnet_lab.errors import LearningError

__all__ = ["exact_threshold", "check_alpha", "simplest_fraction", "exceeds", "ratio", "to_floats", "RatioScale"]


def exact_threshold(name: str, value) -> Fraction:
    """A threshold in [0, 1] as an exact fraction.

    Parameters
    ----------
    name : str
        How to call the value in an error message (``"alpha1"``).
    value : int, float, numpy number, fractions.Fraction or decimal.Decimal
        A float is read as the simplest fraction that rounds to it
        (:func:`simplest_fraction`).

    Returns
    -------
    fractions.Fraction

    Raises
    ------
    LearningError
        A string, a bool, None or another non-number; NaN or infinity; a
        value outside [0, 1].  The message names ``name`` and the value.

    Examples
    --------
    >>> from fractions import Fraction
    >>> exact_threshold("alpha2", 0.7)
    Fraction(7, 10)
    >>> exact_threshold("alpha2", 2 / 3)
    Fraction(2, 3)
    >>> exact_threshold("alpha1", "0.5")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.LearningError: alpha1 must be a number in [0, 1], got the str '0.5' (strings are not converted)
    """
    if isinstance(value, (bool, np.bool_)):
        raise LearningError(f"{name} must be a number in [0, 1], got the bool {value!r} "
                            f"(booleans are not numbers)")
    if isinstance(value, (str, bytes)):
        raise LearningError(f"{name} must be a number in [0, 1], got the {type(value).__name__} "
                            f"{value!r} (strings are not converted)")
    if isinstance(value, Fraction):
        exact = value
    elif isinstance(value, (Integral, np.integer)):
        exact = Fraction(int(value))
    elif isinstance(value, (float, np.floating, Decimal)):
        if not math.isfinite(value):
            raise LearningError(f"{name} must be a number in [0, 1], got {value!r}")
        exact = Fraction(value) if isinstance(value, Decimal) else simplest_fraction(value)
    else:
        raise LearningError(f"{name} must be a number in [0, 1], got {value!r} of type "
                            f"{type(value).__name__}")
    if not 0 <= exact <= 1:
        raise LearningError(f"{name} must be a number in [0, 1], got {value!r}")
    return exact


def check_alpha(name: str, value) -> float:
    """The one validator of a threshold alpha: :func:`exact_threshold`'s rules, the value as a float.

    Parameters
    ----------
    name : str
        How the message names the value (``"alpha1"``).
    value : int, float, fractions.Fraction or decimal.Decimal
        In [0, 1]; booleans, strings, NaN and infinities are refused.

    Returns
    -------
    float

    Raises
    ------
    LearningError
        Anything :func:`exact_threshold` refuses.

    Examples
    --------
    >>> check_alpha("alpha1", Fraction(1, 4))
    0.25
    >>> check_alpha("alpha2", 1.5)
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.LearningError: alpha2 must be a number in [0, 1], got 1.5
    """
    exact_threshold(name, value)
    return float(value)


def _simplest_between(low: Fraction, high: Fraction) -> Fraction:
    """The fraction with the smallest denominator in ``[low, high]``, ``0 <= low <= high``."""
    whole = math.floor(low)
    if whole == low:
        return Fraction(whole)
    if whole + 1 <= high:
        return Fraction(whole + 1)
    return whole + 1 / _simplest_between(1 / (high - whole), 1 / (low - whole))


def simplest_fraction(x: float) -> Fraction:
    """The simplest fraction (smallest denominator) that rounds to the float ``x``.

    Parameters
    ----------
    x : float
        Finite and non-negative.  A numpy float other than float64 is read as
        the decimal it prints as.

    Returns
    -------
    fractions.Fraction
        ``float(result) == x``.

    Examples
    --------
    >>> simplest_fraction(0.7), simplest_fraction(2 / 3)
    (Fraction(7, 10), Fraction(2, 3))
    >>> simplest_fraction(0.3333333)
    Fraction(3333333, 10000000)
    """
    if isinstance(x, np.floating) and not isinstance(x, np.float64):
        return Fraction(str(x))
    x = float(x)
    if x == 0.0:
        return Fraction(0)
    exact = Fraction(x)
    low = (exact + Fraction(math.nextafter(x, -math.inf))) / 2
    high = (exact + Fraction(math.nextafter(x, math.inf))) / 2
    candidate = _simplest_between(max(low, Fraction(0)), high)
    return candidate if float(candidate) == x else Fraction(repr(x))


def ratio(numerator: int, denominator: int) -> Fraction | None:
    """``numerator / denominator`` exactly; None when the denominator is 0 (undefined).

    Examples
    --------
    >>> ratio(2, 3), ratio(0, 0)
    (Fraction(2, 3), None)
    """
    return Fraction(int(numerator), int(denominator)) if denominator else None


def exceeds(value: Fraction | None, threshold: Fraction, strict: bool) -> bool:
    """``value > threshold`` (strict) or ``>=``; False for an undefined value (None).

    Examples
    --------
    >>> from fractions import Fraction
    >>> exceeds(Fraction(2, 3), Fraction(2, 3), True), exceeds(Fraction(2, 3), Fraction(2, 3), False)
    (False, True)
    """
    if value is None:
        return False
    return value > threshold if strict else value >= threshold


def to_floats(values) -> np.ndarray:
    """An array of Fraction/None as floats with NaN for None (for display).

    Examples
    --------
    >>> to_floats([Fraction(1, 4), None]).tolist()
    [0.25, nan]
    """
    return np.array([np.nan if v is None else float(v) for v in np.ravel(values)],
                    dtype=float).reshape(np.shape(values))


def _increasing(pairs: np.ndarray) -> list[int]:
    """Indices that sort distinct reduced fractions ``pairs[:, 0] / pairs[:, 1]`` increasingly.

    Two distinct fractions in [0, 1] with denominators below ``D`` differ by
    at least ``1 / D**2``, more than the rounding of a float quotient while
    ``D < 2**26``: then the float order is the exact order.
    """
    if len(pairs) and int(pairs[:, 1].max()) < 2 ** 26:
        return np.argsort(pairs[:, 0] / pairs[:, 1], kind="stable").tolist()
    return sorted(range(len(pairs)), key=lambda k: Fraction(int(pairs[k, 0]), int(pairs[k, 1])))


class RatioScale:
    """The distinct values of several arrays of ratios, in increasing order, and their ranks.

    Parameters
    ----------
    **arrays : (numerator, denominator) pairs of int arrays
        Equal shapes within a pair; a zero denominator is an undefined ratio.

    Attributes
    ----------
    values : list of fractions.Fraction
        The distinct defined ratios, increasing.
    ranks : dict of numpy.ndarray of int
        Per name, the index of each ratio in ``values``; -1 where undefined.

    Examples
    --------
    >>> import numpy as np
    >>> scale = RatioScale(g=(np.array([2, 1, 0]), np.array([3, 3, 0])))
    >>> scale.values, scale.ranks["g"].tolist()
    ([Fraction(1, 3), Fraction(2, 3)], [1, 0, -1])
    >>> from fractions import Fraction
    >>> scale.passes("g", Fraction(2, 3), strict=False).tolist()
    [True, False, False]
    """

    def __init__(self, **arrays):
        reduced = {}
        for name, (num, den) in arrays.items():
            num = np.asarray(num, dtype=np.int64)
            den = np.asarray(den, dtype=np.int64)
            g = np.gcd(num, den)
            g = np.where(g > 0, g, 1)
            reduced[name] = (num // g, den // g, den > 0)
        defined = [np.stack([n[d], m[d]], axis=1) for n, m, d in reduced.values()]
        stacked = np.concatenate(defined + [np.empty((0, 2), np.int64)])
        pairs, inverse = np.unique(stacked, axis=0, return_inverse=True)
        order = _increasing(pairs)
        position = np.empty(len(pairs), dtype=np.int64)
        position[order] = np.arange(len(pairs))
        self.values = [Fraction(int(pairs[k, 0]), int(pairs[k, 1])) for k in order]
        self.ranks = {}
        start = 0
        for name, (num, _, ok) in reduced.items():
            rank = np.full(num.shape, -1, dtype=np.int64)
            count = int(ok.sum())
            rank[ok] = position[inverse.reshape(-1)[start:start + count]]
            start += count
            self.ranks[name] = rank

    def level(self, threshold: Fraction, strict: bool) -> int:
        """The smallest rank whose ratio passes ``threshold`` (``len(values)`` if none does)."""
        if strict:
            return bisect.bisect_right(self.values, threshold)
        return bisect.bisect_left(self.values, threshold)

    def passes(self, name: str, threshold: Fraction, strict: bool) -> np.ndarray:
        """Bool array: which ratios of ``name`` pass the threshold (undefined ones never)."""
        rank = self.ranks[name]
        return (rank >= 0) & (rank >= self.level(threshold, strict))

    def value(self, rank: int) -> Fraction | None:
        """The ratio of a rank; None for -1."""
        return None if rank < 0 else self.values[int(rank)]
