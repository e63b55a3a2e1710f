"""A documented synthetic subject: a human-likeness score per reach and noisy pairwise judgments.

Human-likeness
    Flash & Hogan (1985, *J. Neurosci.* 5:1688-1703) showed that unconstrained
    point-to-point reaches follow the minimum-jerk trajectory: a straight hand
    path with the progress profile ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5``.
    :func:`human_likeness` scores a recorded reach by its deviation from the
    minimum-jerk reach *to the same target*: the RMS distance, in millimetres,
    between the nine passing points of its 11-point trajectory (resampled at
    equal time fractions ``i/10``) and the minimum-jerk points
    ``s(i/10) * target``, negated (higher = more human-like).  The straight
    minimum-jerk reach itself encodes (Fig. 5) as ``0000?1111``: its P5 lies on
    the reference.

Judgments
    :class:`Subject` is a Bradley-Terry model (Bradley & Terry 1952) over that
    score with one noise parameter ``scale`` (mm):
    ``P(i judged better than j) = 1 / (1 + exp(-(h_i - h_j) / scale))``.
    The 45 comparisons of the data set are such judgments, one per pair; the
    model gives the log-likelihood of any set of judgments and simulates new
    subjects.

Examples
--------
>>> import numpy as np
>>> from cpnet_lab.reproduction.subject import Subject, minimum_jerk_points
>>> subject = Subject(scale=10.0)
>>> h = np.array([-20.0, -30.0, -60.0])
>>> judgments = [(0, 1), (0, 2), (1, 2)]
>>> round(subject.log_likelihood(h, judgments), 3)
-0.38
>>> subject.agreement(h, judgments)
1.0
>>> minimum_jerk_points(np.array([1.0, 0.0, 0.0]))[5].round(3).tolist()
[0.5, 0.0, 0.0]
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Real
from typing import Sequence

import numpy as np
from scipy import special, stats

from cpnet_lab.arm.minimum_jerk import minimum_jerk_progress
from cpnet_lab.errors import InputError
from cpnet_lab.rng import make_rng

__all__ = ["minimum_jerk_progress", "minimum_jerk_points", "human_likeness", "Subject",
           "JudgmentSummary", "summarise"]


def minimum_jerk_points(target, n_points: int = 11) -> np.ndarray:
    """The straight minimum-jerk reach from D0 to ``target`` at ``n_points`` equal time fractions.

    Parameters
    ----------
    target : array_like, shape (3,)
        End point relative to D0, m.
    n_points : int

    Returns
    -------
    numpy.ndarray, shape (n_points, 3)
        m.
    """
    target = np.asarray(target, dtype=float)
    return minimum_jerk_progress(np.linspace(0, 1, n_points))[:, None] * target[None, :]


def human_likeness(trajectory) -> float:
    """Negated RMS deviation (mm) of a reach's passing points from the minimum-jerk reach.

    Parameters
    ----------
    trajectory : array_like, shape (11, 3)
        The §2.3 chain's output: m, D0-relative, resampled at equal time
        fractions (row 10 is the target).

    Returns
    -------
    float
        ``-sqrt(mean_i |p_i - s(i/10) p_10|^2)`` over i = 1..9, in mm (0 for the
        minimum-jerk reach itself; more negative is less human-like).

    Examples
    --------
    >>> reach = minimum_jerk_points([0.3, 0.0, 0.2])
    >>> human_likeness(reach) == 0
    True
    >>> reach[1:10, 2] += 0.01                     # every passing point 1 cm higher
    >>> round(human_likeness(reach), 6)
    -10.0
    """
    points = np.asarray(trajectory, dtype=float)
    if points.shape != (11, 3) or not np.all(np.isfinite(points)):
        raise InputError(f"human_likeness needs a finite (11, 3) trajectory, got shape {points.shape}")
    reference = minimum_jerk_points(points[-1])
    deviation = np.linalg.norm(points[1:10] - reference[1:10], axis=1)
    return -1000.0 * float(np.sqrt(np.mean(deviation ** 2)))


def _scores(h) -> np.ndarray:
    if isinstance(h, (str, bytes)):
        raise InputError(f"human-likeness scores must be numbers, got {h!r}")
    values = np.asarray(h)
    if values.dtype.kind not in "iuf" or values.ndim != 1 or len(values) < 2:
        raise InputError(f"human-likeness scores must be a 1-D numeric array of at least 2, got {h!r}")
    values = values.astype(float)
    if not np.all(np.isfinite(values)):
        raise InputError(f"human-likeness scores must be finite, got {values.tolist()}")
    return values


def _judgments(judgments, k: int) -> np.ndarray:
    pairs = np.asarray(judgments)
    if pairs.ndim != 2 or pairs.shape[1] != 2 or pairs.dtype.kind not in "iu":
        raise InputError(f"judgments must be (winner, loser) index pairs, got {judgments!r}"[:200])
    if pairs.size and (pairs.min() < 0 or pairs.max() >= k or np.any(pairs[:, 0] == pairs[:, 1])):
        raise InputError(f"judgments must pair distinct indices in 0..{k - 1}")
    return pairs


@dataclass(frozen=True)
class Subject:
    """Bradley-Terry judge over human-likeness scores, one noise parameter.

    Attributes
    ----------
    scale : float
        Noise, mm of human-likeness: a difference of ``scale`` is judged the
        human-like way with probability ``1 / (1 + e^-1)`` = 0.73.

    Examples
    --------
    >>> subject = Subject(scale=5.0)
    >>> round(float(subject.probability(-10.0, -15.0)), 3)
    0.731
    >>> subject.judge([0.0, -3.0, -8.0], rng=0).tolist()     # pairs (0, 1), (0, 2), (1, 2)
    [True, True, True]
    >>> Subject(scale=0)
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: Subject scale must be a positive finite number of mm, got 0
    """

    scale: float

    def __post_init__(self):
        if isinstance(self.scale, bool) or not isinstance(self.scale, Real) \
                or not np.isfinite(self.scale) or self.scale <= 0:
            raise InputError(f"Subject scale must be a positive finite number of mm, got {self.scale!r}")

    def probability(self, h_better, h_worse):
        """P(the first is judged better than the second)."""
        return special.expit((np.asarray(h_better) - np.asarray(h_worse)) / self.scale)

    def log_likelihood(self, h, judgments) -> float:
        """Log-likelihood (natural log) of judgments ``[(winner, loser), ...]`` given scores ``h``.

        Parameters
        ----------
        h : array_like, shape (K,)
            Human-likeness scores, mm.
        judgments : sequence of (int, int)
            Indices into ``h``, the winner first.

        Returns
        -------
        float
        """
        h = _scores(h)
        pairs = _judgments(judgments, len(h))
        return float(special.log_expit((h[pairs[:, 0]] - h[pairs[:, 1]]) / self.scale).sum())

    def agreement(self, h, judgments) -> float:
        """Share of the judgments whose winner has the higher human-likeness (ties count half)."""
        h = _scores(h)
        pairs = _judgments(judgments, len(h))
        d = h[pairs[:, 0]] - h[pairs[:, 1]]
        return float((np.sum(d > 0) + 0.5 * np.sum(d == 0)) / len(pairs))

    def judge(self, h, rng=None, draws: int | None = None) -> np.ndarray:
        """Simulated judgments of every pair ``i < j``.

        Parameters
        ----------
        h : array_like, shape (K,)
        rng : numpy.random.Generator or int, optional
            A generator or a seed for :func:`cpnet_lab.rng.make_rng`.
        draws : int, optional
            Number of independent subjects; None for one.

        Returns
        -------
        numpy.ndarray of bool
            Shape (K(K-1)/2,) or (draws, K(K-1)/2): True where ``i`` (the lower
            index) is judged better, pairs in ``numpy.triu_indices`` order.
        """
        h = _scores(h)
        rng = rng if isinstance(rng, np.random.Generator) else make_rng(rng)
        i, j = np.triu_indices(len(h), 1)
        p = self.probability(h[i], h[j])
        shape = p.shape if draws is None else (int(draws), len(p))
        return rng.random(shape) < p

    def simulated_log_likelihoods(self, h, draws: int = 2000, seed: int = 0) -> np.ndarray:
        """Log-likelihoods of ``draws`` subjects simulated from this model on scores ``h``."""
        h = _scores(h)
        i, j = np.triu_indices(len(h), 1)
        first = self.judge(h, seed, draws)
        d = (h[i] - h[j]) / self.scale
        return np.where(first, special.log_expit(d), special.log_expit(-d)).sum(axis=1)

    def percentile(self, h, judgments, draws: int = 2000, seed: int = 0) -> float:
        """Percentile (0-100) of the judgments' log-likelihood among simulated subjects."""
        value = self.log_likelihood(h, judgments)
        return float(stats.percentileofscore(self.simulated_log_likelihoods(h, draws, seed), value,
                                             kind="weak"))

    def fit(self, h, judgments, bounds=(0.5, 500.0)) -> "Subject":
        """The maximum-likelihood noise scale for these judgments (scipy.optimize, bounded, mm)."""
        from scipy.optimize import minimize_scalar

        h = _scores(h)
        pairs = _judgments(judgments, len(h))
        d = h[pairs[:, 0]] - h[pairs[:, 1]]
        result = minimize_scalar(lambda log_s: -special.log_expit(d / np.exp(log_s)).sum(),
                                 bounds=np.log(bounds), method="bounded")
        return Subject(float(np.exp(result.x)))


@dataclass(frozen=True)
class JudgmentSummary:
    """The three targets of a judged data set, computed.

    Attributes
    ----------
    optimum_wins : int
        Comparisons the optimum wins (of ``K - 1``).
    agreement : float
        Share of pairs judged the human-likeness way.
    log_likelihood : float
        Under the subject.
    percentile : float
        Of that log-likelihood among simulated subjects (0-100).
    kendall_tau : float
        scipy.stats.kendalltau between wins and human-likeness.
    """

    optimum_wins: int
    agreement: float
    log_likelihood: float
    percentile: float
    kendall_tau: float


def summarise(subject: Subject, h, judgments, optimum: int, draws: int = 2000,
              seed: int = 0) -> JudgmentSummary:
    """The targets of a judged set: optimum wins, agreement, log-likelihood and its percentile.

    Parameters
    ----------
    subject : Subject
    h : array_like, shape (K,)
    judgments : sequence of (int, int)
    optimum : int
        Index of the optimum.
    draws, seed : int
        Simulated subjects for the percentile.

    Returns
    -------
    JudgmentSummary
    """
    h = _scores(h)
    pairs = _judgments(judgments, len(h))
    wins = np.bincount(pairs[:, 0], minlength=len(h))
    tau = stats.kendalltau(wins, h).statistic
    return JudgmentSummary(int(wins[optimum]), subject.agreement(h, pairs),
                           subject.log_likelihood(h, pairs), subject.percentile(h, pairs, draws, seed),
                           float(tau))
