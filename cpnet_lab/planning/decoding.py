"""Rank-weighted decoding of a 9-bit outcome from the recorded trajectories (Fig. 7), and input checks.

:func:`decode_outcome` builds an 11-point path whose Fig. 5 code is the
outcome from the recordings that agree with it bit by bit, then a smooth timed
path through it (:func:`cpnet_lab.planning.metrics.smooth_path`).  The
smoothest path with a code is :func:`cpnet_lab.planning.jerk_decoding.decode_minimum_jerk`.

Coordinates: m, relative to D0, Kinect axes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from cpnet_lab._checks import as_float_array
from cpnet_lab.errors import EncodingError, PlanningError
from cpnet_lab.errata import Erratum
from cpnet_lab.planning.metrics import DEFAULT_DURATION, DEFAULT_RATE, SmoothPath, smooth_path
from cpnet_lab.recordings.encoding import N_BITS, N_POINTS, check_trajectory, encode

__all__ = ["DEFAULT_MARGIN", "RULES", "DecodedPath", "check_outcome", "check_trajectory_set", "rank_weights", "hamming",
           "decode_outcome", "find_outcome", "ERRATA"]

#: Least distance of a decoded passing point from its Fig. 5 reference, m.
DEFAULT_MARGIN = 0.005
#: Passing-point rules of :func:`decode_outcome`.
RULES = ("rank_weighted", "mean", "best_ranked")

def check_outcome(outcome, name: str = "outcome") -> np.ndarray:
    """Validate a 9-bit outcome; return it as an int array (a copy).

    Parameters
    ----------
    outcome : array_like of 0/1, shape (9,), or str of 9 digits
        P1..P9, e.g. ``"000001111"`` or ``[0, 0, 0, 0, 0, 1, 1, 1, 1]``.

    Raises
    ------
    PlanningError
        Wrong length, values outside {0, 1}, or not numeric.
    """
    if isinstance(outcome, str):
        text = outcome.strip().replace(" ", "").replace(",", "")
        if len(text) != N_BITS or set(text) - {"0", "1"}:
            raise PlanningError(f"{name} {outcome!r} must be {N_BITS} digits 0/1 (P1..P9)")
        return np.array([int(c) for c in text], dtype=int)
    raw = np.asarray(outcome, dtype=object) if not isinstance(outcome, np.ndarray) else outcome
    if raw.dtype == bool or any(isinstance(v, (bool, np.bool_, str)) for v in np.ravel(raw).tolist()):
        raise PlanningError(f"{name} must be 0/1 integers (P1..P9), not booleans or strings: {outcome!r}")
    array = as_float_array(outcome, name, error=PlanningError)
    if array.shape != (N_BITS,):
        raise PlanningError(f"{name} must have {N_BITS} values (P1..P9), got shape {array.shape}: "
                            f"{np.asarray(outcome).tolist()}")
    if not np.all((array == 0) | (array == 1)):
        bad = array[~((array == 0) | (array == 1))]
        raise PlanningError(f"{name} must contain only 0 and 1, got {bad.tolist()}")
    return array.astype(int)


def check_trajectory_set(trajectories, ranks=None, names: Sequence[str] | None = None):
    """Validate recorded trajectories and ranks.

    Parameters
    ----------
    trajectories : array_like, shape (K, 11, 3)
        K >= 1 trajectories, m, relative to D0 (each checked by
        :func:`cpnet_lab.recordings.encoding.check_trajectory`).
    ranks : array_like of int, shape (K,), optional
        1 = best; ties allowed.  None: all equal.
    names : sequence of str, optional
        Used in messages.

    Returns
    -------
    (numpy.ndarray (K, 11, 3), numpy.ndarray (K,) of int)
        Copies.

    Raises
    ------
    PlanningError
        Empty set, wrong shape, ranks of the wrong length or not positive integers.
    """
    try:
        array = np.array(trajectories, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PlanningError(f"trajectories are not numeric ({exc})") from exc
    if array.ndim == 2:
        array = array[None]
    if array.ndim != 3 or array.shape[0] == 0:
        raise PlanningError(f"need a non-empty set of trajectories of shape (K, 11, 3), got {array.shape}")
    if array.shape[1:] != (N_POINTS, 3):
        raise PlanningError(f"each trajectory must have shape (11, 3), got {array.shape[1:]}")
    k = array.shape[0]
    names = list(names) if names is not None else [f"trajectory {i}" for i in range(k)]
    if len(names) != k:
        raise PlanningError(f"{len(names)} names for {k} trajectories")
    for i in range(k):
        try:
            check_trajectory(array[i], name=names[i])
        except EncodingError as exc:
            raise PlanningError(str(exc)) from exc
    if ranks is None:
        rank_array = np.ones(k, dtype=int)
    else:
        rank_array = np.asarray(ranks)
        if rank_array.shape != (k,):
            raise PlanningError(f"ranks must have shape ({k},) for {k} trajectories, got {rank_array.shape}")
        if not np.issubdtype(rank_array.dtype, np.number) or not np.all(np.isfinite(rank_array)) \
                or np.any(rank_array != np.round(rank_array)) or np.any(rank_array < 1):
            raise PlanningError(f"ranks must be positive integers (1 = best), got {rank_array.tolist()}")
        rank_array = rank_array.astype(int)
    return array, rank_array


def rank_weights(ranks) -> np.ndarray:
    """Borda weights ``max(rank) + 1 - rank`` of ranks (1 = best), shape (K,)."""
    ranks = np.asarray(ranks, dtype=int)
    return (ranks.max() + 1 - ranks).astype(float)


def hamming(a, b) -> int:
    """Number of differing bits of two 9-bit outcomes."""
    return int(np.sum(check_outcome(a, "a") != check_outcome(b, "b")))


# --- Decoding ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DecodedPath:
    """A decoded outcome: the 11 points and the smooth timed path through them.

    Attributes
    ----------
    outcome : numpy.ndarray of int, shape (9,)
    points : numpy.ndarray, shape (11, 3)
        Start (D0), P1..P9, target; m, Kinect axes; ``encode(points) == outcome``.
    path : SmoothPath
        The smooth path through ``points``.
    donors : tuple of tuple of int
        For each passing point, the indices of the recordings it was built from.
    fallback : numpy.ndarray of bool, shape (9,)
        Points with no recording sharing the bit (built from all recordings).
    repaired : numpy.ndarray of bool, shape (9,)
        Points moved radially to respect the bit with the margin.
    rule : str
    """

    outcome: np.ndarray
    points: np.ndarray
    path: SmoothPath
    donors: tuple
    fallback: np.ndarray
    repaired: np.ndarray
    rule: str = "rank_weighted"


def _weights_for(rule, ranks, members):
    if rule == "mean":
        w = np.ones(len(members))
    elif rule == "rank_weighted":
        w = rank_weights(ranks)[members]
    else:  # best_ranked: the best-ranked member only (first on ties)
        w = np.zeros(len(members))
        w[int(np.argmin(ranks[members]))] = 1.0
    return w / w.sum()


def decode_outcome(outcome, trajectories, ranks=None, *, rule: str = "rank_weighted", margin: float = DEFAULT_MARGIN,
                   duration: float = DEFAULT_DURATION, rate: float = DEFAULT_RATE,
                   timing: str = "minimum_jerk") -> DecodedPath:
    """Turn a 9-bit outcome into an 11-point wrist path and a smooth timed path (Fig. 7).

    Rule (see :data:`ERRATA`, ``planning-decode-rule``): the target is the
    weighted mean of the recorded targets; passing point P_i is the weighted
    mean of the recorded P_i of the trajectories whose bit i equals
    ``outcome[i]``; a point within ``margin`` of its reference distance
    ``(i/10)|target|`` (or on the wrong side) is moved radially to reference
    ± margin.  So ``encode(result.points)`` equals ``outcome``.

    Parameters
    ----------
    outcome : array_like of 0/1, shape (9,), or str
        E.g. the CP-net optimum ``"000001111"``.
    trajectories : array_like, shape (K, 11, 3)
        Recorded trajectories, m, relative to D0.
    ranks : array_like of int, shape (K,), optional
        1 = best.  None: all equal (then ``rank_weighted`` equals ``mean``).
    rule : {"rank_weighted", "mean", "best_ranked"}, optional
        Weights of the recordings sharing a bit: Borda ``K + 1 - rank``,
        equal, or the best-ranked one only.
    margin : float, optional
        Least distance of a passing point from its reference distance, m
        (capped at a quarter of the reference distance).
    duration, rate, timing
        Passed to :func:`cpnet_lab.planning.metrics.smooth_path`.

    Returns
    -------
    DecodedPath

    Raises
    ------
    PlanningError
        Bad outcome (length, values), empty or malformed trajectory set, bad
        ranks, unknown rule, a margin that is not positive.

    Examples
    --------
    >>> import numpy as np
    >>> s = lambda tau: 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    >>> target = np.array([0.0, 0.3, -0.38])
    >>> early = s(np.linspace(0, 1, 11) ** 0.7)[:, None] * target    # mostly ahead: 001111111
    >>> late = s(np.linspace(0, 1, 11) ** 1.4)[:, None] * target     # mostly behind: 000000011
    >>> decoded = decode_outcome("000001111", [early, late], ranks=[1, 2], rate=100.0)
    >>> "".join(map(str, encode(decoded.points)))
    '000001111'
    >>> decoded.donors[4], decoded.donors[5]      # P5 from the late reach, P6 from the early one
    ((1,), (0,))
    """
    bits = check_outcome(outcome)
    array, rank_array = check_trajectory_set(trajectories, ranks)
    if rule not in RULES:
        raise PlanningError(f"rule must be one of {RULES}, got {rule!r}")
    if isinstance(margin, bool) or not (isinstance(margin, (int, float, np.floating)) and np.isfinite(margin)
                                        and margin > 0):
        raise PlanningError(f"margin must be a positive finite number of metres, got {margin!r}")
    codes = np.array([encode(t) for t in array])
    everyone = np.arange(array.shape[0])
    target = _weights_for(rule, rank_array, everyone) @ array[:, -1]
    distance = float(np.linalg.norm(target))
    if distance <= 1e-9:
        raise PlanningError("the recorded targets average to the origin; the reference line is undefined")
    points = np.zeros((N_POINTS, 3))
    points[-1] = target
    donors, fallback, repaired = [], np.zeros(N_BITS, bool), np.zeros(N_BITS, bool)
    for i in range(1, N_POINTS - 1):
        bit = bits[i - 1]
        members = np.flatnonzero(codes[:, i - 1] == bit)
        if members.size == 0:
            members = everyone
            fallback[i - 1] = True
        p = _weights_for(rule, rank_array[members], np.arange(members.size)) @ array[members, i]
        reference = i / (N_POINTS - 1) * distance
        gap = min(float(margin), 0.25 * reference)
        wanted_low, wanted_high = (reference + gap, np.inf) if bit == 1 else (0.0, reference - gap)
        norm = float(np.linalg.norm(p))
        if not (wanted_low <= norm <= wanted_high) or (bit == 1 and norm <= reference):
            direction = p / norm if norm > 1e-12 else target / distance
            p = direction * (reference + gap if bit == 1 else reference - gap)
            repaired[i - 1] = True
        points[i] = p
        donors.append(tuple(int(m) for m in members))
    decoded_bits = encode(points)
    if not np.array_equal(decoded_bits, bits):  # cannot happen by construction; keep the guarantee explicit
        raise PlanningError(f"decoded points encode to {decoded_bits.tolist()}, not {bits.tolist()}")
    path = smooth_path(points, duration=duration, rate=rate, timing=timing)
    return DecodedPath(bits, points, path, tuple(donors), fallback, repaired, rule)


def find_outcome(outcome, trajectories) -> np.ndarray:
    """Indices of the trajectories whose encoding equals ``outcome`` (empty if it was never sampled)."""
    bits = check_outcome(outcome)
    array, _ = check_trajectory_set(trajectories)
    return np.flatnonzero([np.array_equal(encode(t), bits) for t in array])


# --- Errata ----------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="planning-decode-rule",
        where="§4, Fig. 7",
        kind="reconstruction",
        paper="'The optimal preference model for the trajectory … [0, 0, 0, 0, 0, 1, 1, 1]. The trajectory "
              "is shown in Fig. 7.' No rule turns the bits into coordinates.",
        ours="decode_outcome: passing point P_i is the rank-weighted mean (Borda weights K + 1 - rank) of "
             "the recorded P_i of the trajectories whose bit i equals the outcome's; start = D0, target = "
             "the same weighted mean of the recorded targets. If no recording has that bit, the weighted "
             "mean of all recorded P_i is moved radially across the reference distance. A point closer "
             f"than `margin` ({1000 * DEFAULT_MARGIN:g} mm) to its reference distance, or on the wrong side (a mean of points "
             "beyond a sphere can fall inside it), is moved radially to reference ± margin, so the "
             "decoded path encodes back to the outcome. Options: rule='mean', rule='best_ranked'.",
        why="Fig. 7 draws the optimum among the recorded trajectories, so it is built from them; the "
            "bits only say on which side of the reference each point lies, and rank weighting keeps "
            "the path close to the subject's preferred reaches.",
    ),
)
