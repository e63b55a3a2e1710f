"""The seeded search that reconstructed the §4 data set: ten reaches and their 45 judgments.

The state is ten distinct 9-bit codes (Table 1's five always among them) and
one judgment per pair.  Table 1's three comparisons and Fig. 4's T1 > T3 > T2
are judged the paper's way and never flipped.  A move flips one other
judgment or replaces a free code by a one-bit neighbour or a random code.

One annealing loop (:func:`anneal`) runs three phases with one seeded stream
(:func:`cpnet_lab.rng.make_rng`):

1. **feasibility** — energy ``10 x violations + target deficits`` where
   ``violations`` is :func:`cpnet_lab.reproduction.feasibility.reproduction_distance`
   (the learner's own Alg. 2 + Alg. 3, cycle step included) and the deficits
   measure how far the three targets are missed (:func:`target_deficits`);
2. **refinement** — only states without violations and with every target met
   are accepted; the energy rewards a wide (alpha1, alpha2) window and a high
   log-likelihood;
3. **recordings** — the ten codes are fixed, their recordings are simulated in
   memory, the subject's human-likeness scores are computed *from the
   recordings*, and phases 1-2 are repeated over the judgments alone with
   those scores.

Phases 1-2 use :func:`planned_likeness`, the human-likeness of the reach the
generator aims at (passing points at the reference ± margin), because a
recording costs about half a second; phase 3 makes the final numbers those
of the recordings.

Examples
--------
>>> from cpnet_lab.reproduction.search import planned_likeness
>>> planned_likeness("000001111") > planned_likeness("111110000")
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from cpnet_lab.errors import InputError
from cpnet_lab.learning import PreferenceDatabase
from cpnet_lab.reproduction.feasibility import Window, reproduction_distance
from cpnet_lab.reproduction.published import PAPER_OPTIMUM, REQUIRED_ORDERS, TABLE1_OUTCOMES
from cpnet_lab.reproduction.subject import Subject, minimum_jerk_progress
from cpnet_lab.rng import make_rng

__all__ = ["MAX_STEPS", "TARGETS", "anneal", "planned_likeness", "recorded_likeness", "judgment_database",
           "target_deficits", "SearchState", "SearchResult", "search_dataset"]

#: Most annealing steps one phase may take (about 0.03 s each).
MAX_STEPS = 100_000
#: The targets of the shipped set: optimum wins (of 9), agreement share, log-likelihood percentile.
TARGETS = {"optimum_wins": 7, "agreement": 0.7, "percentile": 5.0}


def anneal(state, energy: Callable, propose: Callable, steps: int, temperature: float, rng):
    """Simulated annealing with geometric cooling to 1 % of ``temperature``; the one loop.

    Parameters
    ----------
    state : object
        Start state.
    energy : callable
        ``energy(state) -> (float, info)``; ``inf`` rejects a state.
    propose : callable
        ``propose(state, rng) -> state or None`` (None: no move).
    steps : int
    temperature : float
        Initial temperature, energy units.
    rng : numpy.random.Generator

    Returns
    -------
    (best_state, best_energy, best_info)
    """
    current, (e_current, info) = state, energy(state)
    best = (current, e_current, info)
    for step in range(steps):
        t = temperature * 0.01 ** (step / max(steps - 1, 1))
        proposal = propose(current, rng)
        if proposal is None:
            continue
        e_new, new_info = energy(proposal)
        if not math.isfinite(e_new):
            continue
        delta = e_new - e_current
        if delta <= 0 or rng.random() < math.exp(-delta / t):
            current, e_current, info = proposal, e_new, new_info
            if e_current < best[1]:
                best = (current, e_current, info)
    return best


def planned_likeness(code: str, margin: float = 0.45, length: float | None = None) -> float:
    """Human-likeness (mm) of the reach the generator aims at for ``code``.

    Passing point i at distance ``(i/10 ± margin/10) |target|`` from D0 on the
    straight line (the sign from the bit), against the minimum-jerk point
    ``s(i/10) |target|``; the same formula as
    :func:`cpnet_lab.reproduction.subject.human_likeness` without the path's
    lateral bend and the sensor noise.

    Parameters
    ----------
    code : str
        Nine binary digits.
    margin : float
        The generator's margin, fraction of the reference spacing.
    length : float, optional
        |target - D0| in m; default the generator's default target.

    Returns
    -------
    float
        mm (higher = more human-like).
    """
    if length is None:
        from cpnet_lab.synthetic import simulate

        length = float(np.linalg.norm(simulate.DEFAULT_TARGET - simulate.rest_wrist()))
    fractions = np.arange(1, 10) / 10
    sign = np.array([1.0 if c == "1" else -1.0 for c in code])
    radius = (fractions + sign * margin / 10) * length
    return -1000.0 * float(np.sqrt(np.mean((radius - minimum_jerk_progress(fractions) * length) ** 2)))


def recorded_likeness(codes, seeds) -> np.ndarray:
    """Human-likeness (mm) of in-memory recordings of ``codes`` (seed per code), through the §2.3 chain.

    The recordings are made as ``scripts/make_raw_data.py`` makes them (same seeds and acceptance), so
    the scores are those of the committed files."""
    from cpnet_lab.synthetic import simulate
    from cpnet_lab.synthetic.grid import ROBUST_ACCEPTANCE
    from cpnet_lab.reproduction.subject import human_likeness

    return np.array([human_likeness(simulate.simulate_reach(c, seed=int(s), **ROBUST_ACCEPTANCE).trajectory)
                     for c, s in zip(codes, seeds)])


_PAIRS_CACHE: dict = {}


def _pairs(k: int):
    if k not in _PAIRS_CACHE:
        _PAIRS_CACHE[k] = np.triu_indices(k, 1)
    return _PAIRS_CACHE[k]


@dataclass(frozen=True)
class SearchState:
    """Ten codes and one judgment per pair ``i < j`` (True: ``codes[i]`` judged better)."""

    codes: tuple
    first_wins: tuple

    def judgments(self) -> np.ndarray:
        """(winner, loser) index pairs, shape (K(K-1)/2, 2)."""
        i, j = _pairs(len(self.codes))
        w = np.array(self.first_wins, dtype=bool)
        return np.stack([np.where(w, i, j), np.where(w, j, i)], axis=1)


def judgment_database(codes, judgments, names=None) -> PreferenceDatabase:
    """The preference database of judgments ``[(winner, loser), ...]`` (indices into ``codes``)."""
    pairs = [(codes[w], codes[l]) for w, l in judgments]
    labels = [(names[w], names[l]) for w, l in judgments] if names is not None else None
    return PreferenceDatabase([p[0] for p in pairs], [p[1] for p in pairs], labels=labels)


def target_deficits(subject: Subject, h, judgments, optimum: int, threshold: float) -> dict:
    """How far each target is missed (0 when met): optimum wins, disagreeing pairs, log-likelihood.

    ``threshold`` is the log-likelihood at the target percentile of simulated subjects.
    """
    wins = int(np.sum(judgments[:, 0] == optimum))
    d = h[judgments[:, 0]] - h[judgments[:, 1]]
    agree = int(np.sum(d > 0))
    need = math.ceil(TARGETS["agreement"] * len(judgments))
    ll = subject.log_likelihood(h, judgments)
    return {"optimum_wins": max(0, TARGETS["optimum_wins"] - wins), "agreement": max(0, need - agree),
            "log_likelihood": max(0.0, threshold - ll), "ll": ll, "wins": wins, "agree": agree}


@dataclass
class SearchResult:
    """What :func:`search_dataset` found.

    Attributes
    ----------
    codes : tuple of str
    judgments : numpy.ndarray, shape (45, 2)
        (winner, loser) indices into ``codes``.
    likeness : numpy.ndarray
        Human-likeness (mm) used in the last phase (from recordings when ``recordings``).
    seeds : tuple of int
        Recording seed of each code.
    violations : int
        0 when the learner reproduces the paper on a non-empty window.
    window : Window
    deficits : dict
        :func:`target_deficits` of the result.
    energies : dict
        Best energy of each phase.
    """

    codes: tuple
    judgments: np.ndarray
    likeness: np.ndarray
    seeds: tuple
    violations: int
    window: Window
    deficits: dict
    energies: dict = field(default_factory=dict)


def _fixed_pairs(codes: tuple) -> dict:
    """{pair index: True/False} for the printed comparisons among ``codes``."""
    index = {c: k for k, c in enumerate(codes)}
    i, j = _pairs(len(codes))
    position = {(a, b): p for p, (a, b) in enumerate(zip(i.tolist(), j.tolist()))}
    fixed = {}
    for better, worse in REQUIRED_ORDERS:
        a, b = index[better], index[worse]
        fixed[position[(min(a, b), max(a, b))]] = a < b
    return fixed


#: Phase 1's default start: an exact ranking-based set found by an independent review (the optimum
#: 2nd), read as 45 transitive judgments; the search then moves codes and judgments from it.
START = ("000010011", "000001111", "000010100", "000000111", "111100011", "111111111", "111110000",
         "000001110", "111100000", "000001101")


def _start(rng, n_free: int, likeness: Callable, start) -> SearchState:
    if start is None:
        pool = [format(v, "09b") for v in range(512) if format(v, "09b") not in TABLE1_OUTCOMES]
        free = [str(c) for c in rng.choice(pool, size=n_free, replace=False)]
        codes = tuple(TABLE1_OUTCOMES) + tuple(free)
        h = np.array([likeness(c) for c in codes])
        i, j = _pairs(len(codes))
        wins = h[i] > h[j]
    else:
        ranked = tuple(start)
        if len(set(ranked)) != len(ranked) or not set(TABLE1_OUTCOMES) <= set(ranked):
            raise InputError(f"start must be distinct codes containing Table 1's, got {ranked}")
        codes = tuple(TABLE1_OUTCOMES) + tuple(c for c in ranked if c not in TABLE1_OUTCOMES)
        rank = {c: k for k, c in enumerate(ranked)}
        i, j = _pairs(len(codes))
        wins = np.array([rank[codes[a]] < rank[codes[b]] for a, b in zip(i, j)])
    for p, value in _fixed_pairs(codes).items():
        wins[p] = value
    return SearchState(codes, tuple(bool(w) for w in wins))


def _proposer(fixed: dict, free_codes: bool):
    n_table1 = len(TABLE1_OUTCOMES)

    def propose(state: SearchState, rng):
        wins = list(state.first_wins)
        codes = list(state.codes)
        if not free_codes or rng.random() < 0.6:
            p = int(rng.integers(len(wins)))
            if p in fixed:
                return None
            wins[p] = not wins[p]
            return SearchState(state.codes, tuple(wins))
        k = int(rng.integers(n_table1, len(codes)))
        if rng.random() < 0.7:
            bit = int(rng.integers(9))
            new = codes[k][:bit] + ("1" if codes[k][bit] == "0" else "0") + codes[k][bit + 1:]
        else:
            new = format(int(rng.integers(512)), "09b")
        if new in codes:
            return None
        codes[k] = new
        return SearchState(tuple(codes), tuple(wins))

    return propose


def _energy_function(subject: Subject, likeness_of: Callable, refine: bool, draws: int, seed: int):
    thresholds: dict = {}

    def energy(state: SearchState):
        h = likeness_of(state.codes)
        key = tuple(np.round(h, 9))
        if key not in thresholds:
            sims = subject.simulated_log_likelihoods(h, draws, seed)
            thresholds[key] = float(np.percentile(sims, TARGETS["percentile"]))
        judgments = state.judgments()
        optimum = state.codes.index(PAPER_OPTIMUM)
        deficits = target_deficits(subject, h, judgments, optimum, thresholds[key])
        db = judgment_database(state.codes, judgments)
        distance = reproduction_distance(db)
        missed = deficits["optimum_wins"] + deficits["agreement"] + deficits["log_likelihood"] / 2
        info = (distance, deficits, h)
        if not refine:
            return 10.0 * distance.violations + missed, info
        if distance.violations or missed:
            return math.inf, info
        return -distance.window.area / 0.02 - (deficits["ll"] - thresholds[key]) / 10, info

    return energy


def search_dataset(seed: int = 0, iterations: int = 600, refine_iterations: int = 300,
                   recording_iterations: int = 300, subject: Subject | None = None,
                   recordings: bool = True, seed_base: int = 3000, draws: int = 1000,
                   temperature: float = 3.0, refine_temperature: float = 0.3,
                   start=START) -> SearchResult:
    """Seeded three-phase search for ten reaches and 45 judgments that reproduce §4.

    Parameters
    ----------
    seed : int
        Seed of the one random stream.
    iterations, refine_iterations : int
        Steps of phases 1 and 2 (codes and judgments, planned likeness).
    recording_iterations : int
        Steps of each of the two judgment-only passes of phase 3 (0 or
        ``recordings=False`` skips phase 3).
    subject : Subject, optional
        Default the data set's subject (:data:`cpnet_lab.reproduction.reconstruction.SUBJECT`).
    recordings : bool
        Run phase 3 (simulates ten recordings, a few seconds).
    seed_base : int
        Recording seed of a code = ``seed_base + int(code, 2)``.
    draws : int
        Simulated subjects for the log-likelihood percentile.
    temperature, refine_temperature : float
        Initial temperatures of the feasibility and refinement energies.
    start : sequence of str or None
        Best-first codes phase 1 starts from (default :data:`START`); None for
        Table 1's codes, five random ones and judgments by planned likeness.

    Returns
    -------
    SearchResult
    """
    for name, value in (("iterations", iterations), ("refine_iterations", refine_iterations),
                        ("recording_iterations", recording_iterations), ("draws", draws)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
            raise InputError(f"{name} must be an integer >= 0, got {value!r}")
    if iterations < 1:
        raise InputError(f"iterations must be positive, got {iterations}")
    for name, value in (("iterations", iterations), ("refine_iterations", refine_iterations),
                        ("recording_iterations", recording_iterations)):
        if value > MAX_STEPS:
            raise InputError(f"{name}={value} exceeds the budget of {MAX_STEPS} steps per phase (about "
                             f"{MAX_STEPS * 0.03 / 60:.0f} min); split the run or raise MAX_STEPS")
    if subject is None:
        from cpnet_lab.reproduction.reconstruction import SUBJECT as subject
    rng = make_rng(seed)
    planned: dict = {}

    def planned_of(codes):
        for c in codes:
            if c not in planned:
                planned[c] = planned_likeness(c)
        return np.array([planned[c] for c in codes])

    state = _start(rng, 10 - len(TABLE1_OUTCOMES), lambda c: planned_of([c])[0], start)
    fixed = _fixed_pairs(state.codes)          # the Table 1 codes never move, so neither do their pairs
    energies = {}
    state, energies["feasibility"], info = anneal(
        state, _energy_function(subject, planned_of, False, draws, seed), _proposer(fixed, True),
        iterations, temperature, rng)
    if refine_iterations and math.isfinite(_energy_function(subject, planned_of, True, draws, seed)(state)[0]):
        state, energies["refinement"], info = anneal(
            state, _energy_function(subject, planned_of, True, draws, seed), _proposer(fixed, True),
            refine_iterations, refine_temperature, rng)
    seeds = tuple(seed_base + int(c, 2) for c in state.codes)
    if recordings and recording_iterations:
        recorded = recorded_likeness(state.codes, seeds)
        recorded_of = lambda codes: recorded                       # noqa: E731 (codes fixed here)
        state, energies["recordings"], info = anneal(
            state, _energy_function(subject, recorded_of, False, draws, seed), _proposer(fixed, False),
            recording_iterations, temperature, rng)
        refine = _energy_function(subject, recorded_of, True, draws, seed)
        if math.isfinite(refine(state)[0]):
            state, energies["recordings, refined"], info = anneal(
                state, refine, _proposer(fixed, False), recording_iterations, refine_temperature, rng)
    distance, deficits, h = info
    return SearchResult(state.codes, state.judgments(), np.asarray(h), seeds, distance.violations,
                        distance.window, deficits, energies)
