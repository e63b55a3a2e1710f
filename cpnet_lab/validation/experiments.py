"""Does the learner work?  Planted CP-nets, sampled comparisons, metrics, experiments.

The paper learns one CP-net from 45 comparisons of one subject and never asks
whether Alg. 2 + Alg. 3 find the right network.  This module answers with data
drawn from known ("planted") CP-nets:

* :func:`planted_cpnet` draws a random acyclic binary CP-net of bounded
  in-degree in which every edge matters;
* :func:`sample_ranking` samples the paper's way (``k`` outcomes ranked by a
  linear extension of the net's order, all ``k (k - 1) / 2`` pairs) and
  :func:`sample_swaps` draws swap comparisons (outcomes differing in one
  variable); :func:`flip_comparisons` adds noise;
* metrics against the planted net: :func:`structural_hamming_distance`,
  :func:`edge_precision_recall`, :func:`cpt_agreement`,
  :func:`pairwise_accuracy` (held-out comparisons), :func:`optimum_hamming`,
  all gathered by :func:`evaluate`;
* two learners behind one interface, :func:`learn`: ``"alg2"`` (the paper's
  Alg. 2 + Alg. 3, :func:`cpnet_lab.learning.core.learn_cpnet`) and
  ``"consistency"`` (:func:`learn_consistent_cpnet`, after Dimopoulos et al.
  2009);
* experiments: :func:`learning_curve`, and on the paper's ten trajectories
  :func:`leave_one_out` and :func:`bootstrap_edge_frequencies`; plots
  :func:`plot_learning_curves` and :func:`plot_edge_stability`.

Every random function takes ``seed`` (see :mod:`cpnet_lab.rng`).
"""

from __future__ import annotations

import time

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError, LearningError
from cpnet_lab.rng import make_rng, spawn
from cpnet_lab.validation.learners import Comparisons, TableNet, _binary_matrix, learn_consistent_cpnet

__all__ = [
    "TableNet", "Comparisons", "learn_consistent_cpnet",
    "planted_cpnet", "sample_ranking", "sample_swaps", "sample_comparisons", "flip_comparisons",
    "to_preference_database", "comparisons_from_database",
    "structural_hamming_distance", "edge_precision_recall", "cpt_agreement",
    "pairwise_accuracy", "optimum_hamming", "evaluate",
    "LEARNERS", "ALG2_DEFAULTS", "learn", "paper_data", "learning_curve", "leave_one_out", "bootstrap_edge_frequencies",
    "plot_learning_curves", "plot_edge_stability", "ERRATA",
]

ERRATA = (
    Erratum(
        key="validation-planted-nets",
        where="beyond the paper (planted CP-nets)",
        kind="reconstruction",
        paper="the paper has no ground truth: one subject, one learned net",
        ours=("random topological order; each variable takes a number of parents uniform in "
              "0..min(max_parents, position), chosen uniformly among earlier variables; CPT rows "
              "uniform, redrawn until the preference depends on every parent"),
        why="a parent the CPT ignores is invisible in any data, so no learner could be scored on it",
    ),
    Erratum(
        key="validation-linear-extension",
        where="Sec. 4 (10 trajectories ranked by score -> 45 comparisons)",
        kind="interpretation",
        paper="the subject ranks the sampled trajectories by comfort",
        ours=("a planted subject ranks outcomes by u(o) = sum_X w_X [o[X] preferred given o[Pa(X)]] "
              "with random w_X > sum of its children's weights, ties broken at random; one weight "
              "vector per planted net, used for training and held-out rankings"),
        why=("every improving flip raises u, so the ranking is a linear extension of the planted "
             "net's order, as the issue requires; a fixed w models one consistent subject"),
    ),
    Erratum(
        key="validation-alg2-thresholds",
        where="Sec. 3, Alg. 2 (alpha1, alpha2)",
        kind="interpretation",
        paper="thresholds alpha1, alpha2 in [0, 1]; no values printed",
        ours=("experiments on planted nets run Alg. 2 with alpha1 = 0.1, alpha2 = 0.6 and the "
              "learning module's paper-faithful options unless told otherwise (ALG2_DEFAULTS)"),
        why=("a mid-range pair: alpha2 = 0.6 admits factors clearly above chance; the notebook "
             "shows how the verdict moves with other values and the pairwise-vote CPT rule"),
    ),
    Erratum(
        key="validation-noise",
        where="beyond the paper (noise)",
        kind="interpretation",
        paper="noise: a fraction of flipped comparisons",
        ours="exactly round(noise * m) comparisons, chosen uniformly without replacement, are reversed",
        why="an exact fraction makes curves at equal noise comparable across sizes",
    ),
    Erratum(
        key="validation-accuracy-rule",
        where="beyond the paper (held-out pairwise accuracy)",
        kind="interpretation",
        paper="accuracy of a learned CP-net on held-out comparisons (dominance is PSPACE-hard in general)",
        ours=("a learned net predicts a pair by its ordering query (first differing variable in "
              "canonical topological order decides, exact for swaps and for dominated pairs); a "
              "missing CPT row scores 1/2, as a coin flip would"),
        why="polynomial, consistent with dominance, and defined for every pair",
    ),
    Erratum(
        key="validation-metric-conventions",
        where="beyond the paper (metrics)",
        kind="interpretation",
        paper="SHD, edge precision/recall, CPT agreement, optimum distance",
        ours=("SHD counts variable pairs whose edge status differs (a reversal counts 1); precision "
              "is 1 with no learned edge, recall 1 with no true edge; CPT agreement is the "
              "probability that both nets orient a uniform random swap alike (missing rows "
              "disagree); a variable left undetermined in the learned optimum counts as wrong"),
        why="each metric stays defined on empty graphs and incomplete CPTs, so averages are honest",
    ),
)

_DESIGNS = ("ranking", "swap")


# ---------------------------------------------------------------------- checks
def _integer(value, name: str, minimum: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise InputError(f"{name} must be >= {minimum}, got {value}")
    return int(value)


def _noise_fraction(noise) -> float:
    if isinstance(noise, bool) or not isinstance(noise, (int, float, np.integer, np.floating)) \
            or not 0.0 <= float(noise) <= 0.5:
        raise InputError(f"noise must be a fraction in [0, 0.5], got {noise!r}")
    return float(noise)


def _as_table(net, variables=None) -> TableNet:
    try:
        return TableNet.from_spec(net, variables=variables)
    except InputError:
        raise
    except (KeyError, TypeError, AttributeError) as exc:
        raise InputError(f"cannot read a CP-net from {type(net).__name__}: {exc}") from exc


def _same_variables(net: TableNet, attributes, what: str) -> None:
    if tuple(net.variables) != tuple(attributes):
        raise InputError(f"{what} is over attributes {list(attributes)} but the net is over {list(net.variables)}")


def _bits(codes: np.ndarray, n: int) -> np.ndarray:
    return ((codes[:, None] >> np.arange(n, dtype=np.int64)) & 1).astype(np.int8)


def _distinct_codes(rng, space_bits: int, count: int, what: str) -> np.ndarray:
    """``count`` distinct integers uniform in ``[0, 2**space_bits)``."""
    if space_bits < 62 and count > 2 ** space_bits:
        raise InputError(f"cannot draw {count} distinct {what}: only {2 ** space_bits} exist")
    if space_bits <= 24:
        return rng.choice(2 ** space_bits, size=count, replace=False).astype(np.int64)
    chosen: dict[int, None] = {}
    while len(chosen) < count:
        for code in rng.integers(0, 2 ** min(space_bits, 62), size=count, dtype=np.int64):
            chosen.setdefault(int(code), None)
            if len(chosen) == count:
                break
    return np.fromiter(chosen, dtype=np.int64, count=count)


# ---------------------------------------------------------------------- planted nets
def planted_cpnet(n_variables: int = 9, max_parents: int = 2, seed=None, names=None) -> TableNet:
    """Draw a random acyclic binary CP-net with in-degree at most ``max_parents``.

    Parameters
    ----------
    n_variables : int
        Number of binary variables ``n >= 1`` (9 like the paper, or more).
    max_parents : int
        In-degree bound ``0 <= k < n``.
    seed : int, numpy.random.Generator or None
        See :func:`cpnet_lab.rng.make_rng`.
    names : sequence of str, optional
        Variable names, default ``X1..Xn``.

    Unlike :func:`cpnet_lab.cpnet.network.random_cpnet` (any domain size, CPT rows drawn
    independently, so a drawn parent may not matter), every edge of a planted
    net changes some preference, so edge recovery is well defined.

    Returns
    -------
    TableNet
        Every CPT depends on each of its parents (no invisible edge).  Use
        :meth:`TableNet.to_cpnet` for a :class:`cpnet_lab.cpnet.network.CPNet`.

    Raises
    ------
    InputError
        If ``n_variables < 1``, ``max_parents < 0`` or ``max_parents >= n_variables``.
    """
    n = _integer(n_variables, "n_variables", 1)
    k = _integer(max_parents, "max_parents", 0)
    if k >= n:
        raise InputError(f"max_parents must be < n_variables ({n}) for an acyclic net, got {k}")
    names = tuple(names) if names is not None else tuple(f"X{i}" for i in range(1, n + 1))
    if len(names) != n:
        raise InputError(f"{len(names)} names for {n} variables")
    rng = make_rng(seed)
    order = rng.permutation(n)
    parents: list[tuple[int, ...]] = [()] * n
    tables: list[np.ndarray] = [np.zeros(1, dtype=np.int8)] * n
    for position, var in enumerate(order):
        size = int(rng.integers(0, min(k, position) + 1))
        chosen = tuple(sorted(int(p) for p in rng.choice(order[:position], size=size, replace=False))) \
            if size else ()
        while True:
            table = rng.integers(0, 2, size=2 ** size).astype(np.int8)
            codes = np.arange(2 ** size)
            if all((table != table[codes ^ (1 << j)]).any() for j in range(size)):
                break
        parents[var] = chosen
        tables[var] = table
    return TableNet(names, tuple(parents), tuple(tables))


# ---------------------------------------------------------------------- sampling
def sample_ranking(net, n_outcomes: int, seed=None, weights=None, extension: str = "utility") -> Comparisons:
    """The paper's design: rank ``k`` distinct random outcomes, keep all pairs.

    Parameters
    ----------
    net : TableNet, CPNet or dict
        The planted net.
    n_outcomes : int
        ``k >= 2`` distinct outcomes drawn uniformly from the ``2**n``.
    seed : int, numpy.random.Generator or None
    weights : numpy.ndarray, shape (n,), optional
        Utility weights from :meth:`TableNet.utility_weights`, i.e. the
        planted subject; drawn from ``seed`` when omitted.
    extension : {"utility", "lexicographic"}
        Which linear extension ranks the outcomes.  ``"utility"`` (default)
        sorts by ``u(o)`` of :meth:`TableNet.utility` (a subject scoring
        trajectories); ``"lexicographic"`` sorts by the ordering query of
        the topological order ``argsort(weights)`` reversed (a subject who
        decides at the first differing variable; with it every comparison
        meets the condition :func:`learn_consistent_cpnet` checks).

    Returns
    -------
    Comparisons
        ``k (k - 1) / 2`` pairs ``(better, worse)``, best-first order; the
        ranking is a linear extension of the net's preference order.
    """
    table = _as_table(net)
    k = _integer(n_outcomes, "n_outcomes", 2)
    rng = make_rng(seed)
    if weights is None:
        weights = table.utility_weights(rng)
    weights = np.asarray(weights, dtype=float)
    if weights.shape != (table.n,):
        raise InputError(f"weights must have shape ({table.n},), got {weights.shape}")
    if extension not in ("utility", "lexicographic"):
        raise InputError(f"extension must be 'utility' or 'lexicographic', got {extension!r}")
    outcomes = _bits(_distinct_codes(rng, table.n, k, "outcomes"), table.n)
    if extension == "utility":
        utility = table.utility(outcomes, weights)
    else:
        # Weights decrease along every edge, so descending weight is a topological order;
        # the key is the tuple "is o[X] preferred" in that order, compared lexicographically.
        order = np.argsort(-weights, kind="stable")
        satisfied = np.stack([table.preferred(outcomes, int(v)) == outcomes[:, v] for v in order], axis=1)
        utility = satisfied.astype(np.float64) @ (2.0 ** np.arange(table.n - 1, -1, -1))
    ranking = np.lexsort((rng.random(k), -utility))
    ranked = outcomes[ranking]
    first, second = np.triu_indices(k, 1)
    return Comparisons(ranked[first], ranked[second], table.variables)


def sample_swaps(net, n_comparisons: int, seed=None) -> Comparisons:
    """Distinct random swap comparisons oriented by the planted net.

    Parameters
    ----------
    net : TableNet, CPNet or dict
    n_comparisons : int
        ``m >= 1`` distinct swaps, drawn uniformly among the ``n 2**(n-1)``.
    seed : int, numpy.random.Generator or None

    Returns
    -------
    Comparisons
        Each pair differs in one variable; the better outcome holds the value
        the CPT prefers in the (shared) parent context, so the net entails it.
    """
    table = _as_table(net)
    m = _integer(n_comparisons, "n_comparisons", 1)
    n = table.n
    rng = make_rng(seed)
    half = 2 ** (n - 1)
    if n - 1 + int(np.ceil(np.log2(n))) <= 24:
        if m > n * half:
            raise InputError(f"cannot draw {m} distinct swaps: only {n * half} exist over {n} variables")
        codes = rng.choice(n * half, size=m, replace=False).astype(np.int64)
        variable, rest = codes // half, codes % half
    else:
        variable = rng.integers(0, n, size=m)
        rest = _distinct_codes(rng, n - 1, m, "swap contexts")
    others = _bits(rest, n - 1)
    columns = np.arange(n)[None, :]
    source = np.clip(columns - (columns > variable[:, None]), 0, max(n - 2, 0))
    low = np.where(columns == variable[:, None], 0,
                   others[np.arange(m)[:, None], source] if n > 1 else 0).astype(np.int8)
    high = low.copy()
    high[np.arange(m), variable] = 1
    prefer_high = np.zeros(m, dtype=bool)
    for var in np.unique(variable):
        rows = np.flatnonzero(variable == var)
        prefer_high[rows] = table.preferred(low[rows], int(var)) == 1
    better = np.where(prefer_high[:, None], high, low)
    worse = np.where(prefer_high[:, None], low, high)
    return Comparisons(better, worse, table.variables)


def sample_comparisons(net, design: str, n_comparisons: int, seed=None, weights=None,
                       extension: str = "utility") -> Comparisons:
    """Sample about ``n_comparisons`` comparisons by ``design``.

    ``"swap"`` gives exactly ``n_comparisons`` swaps; ``"ranking"`` ranks the
    smallest ``k`` with ``k (k - 1) / 2 >= n_comparisons`` and keeps all its
    pairs (the paper's 10 trajectories give 45).

    Parameters
    ----------
    net : TableNet or CPNet
        The planted net (binary variables).
    design : {"ranking", "swap"}
    n_comparisons : int
        Target number of comparisons, >= 1.
    seed : int, numpy.random.Generator or None
        Passed to :func:`cpnet_lab.rng.make_rng`.
    weights : numpy.ndarray, optional
        Utility weights of the ranking design (drawn when None).
    extension : {"utility", "lexicographic"}
        Linear extension used by the ranking design (see :func:`sample_ranking`).

    Returns
    -------
    Comparisons
    """
    if design not in _DESIGNS:
        raise InputError(f"design must be one of {_DESIGNS}, got {design!r}")
    m = _integer(n_comparisons, "n_comparisons", 1)
    if design == "swap":
        return sample_swaps(net, m, seed)
    k = int(np.ceil((1 + np.sqrt(1 + 8 * m)) / 2))
    while (k - 1) * (k - 2) // 2 >= m and k > 2:
        k -= 1
    return sample_ranking(net, max(k, 2), seed, weights=weights, extension=extension)


def flip_comparisons(comparisons: Comparisons, noise: float, seed=None) -> Comparisons:
    """Reverse a fraction ``noise`` of the comparisons.

    Parameters
    ----------
    comparisons : Comparisons
        Left unchanged.
    noise : float
        Fraction in ``[0, 0.5]``; exactly ``round(noise * m)`` rows are reversed.
    seed : int, numpy.random.Generator or None

    Returns
    -------
    Comparisons
        A new object.
    """
    noise = _noise_fraction(noise)
    if not isinstance(comparisons, Comparisons):
        raise InputError(f"flip_comparisons needs Comparisons, got {type(comparisons).__name__}")
    m = len(comparisons)
    count = int(round(noise * m))
    rows = make_rng(seed).choice(m, size=count, replace=False) if count else np.zeros(0, dtype=int)
    flip = np.zeros(m, dtype=bool)
    flip[rows] = True
    better = np.where(flip[:, None], comparisons.worse, comparisons.better)
    worse = np.where(flip[:, None], comparisons.better, comparisons.worse)
    return Comparisons(better, worse, comparisons.attributes)


# ---------------------------------------------------------------------- adapters
def to_preference_database(comparisons: Comparisons):
    """Convert :class:`Comparisons` to a :class:`cpnet_lab.learning.preferences.PreferenceDatabase`.

    Parameters
    ----------
    comparisons : Comparisons

    Returns
    -------
    cpnet_lab.learning.preferences.PreferenceDatabase
    """
    from cpnet_lab.learning.preferences import PreferenceDatabase

    if not isinstance(comparisons, Comparisons):
        raise InputError(f"to_preference_database needs Comparisons, got {type(comparisons).__name__}")
    return PreferenceDatabase(comparisons.better, comparisons.worse, attributes=comparisons.attributes)


def comparisons_from_database(database) -> Comparisons:
    """Convert a :class:`cpnet_lab.learning.preferences.PreferenceDatabase` (or Comparisons) to :class:`Comparisons`.

    Parameters
    ----------
    database : PreferenceDatabase or Comparisons

    Returns
    -------
    Comparisons
    """
    if isinstance(database, Comparisons):
        return database
    for field_name in ("better", "worse", "attributes"):
        if not hasattr(database, field_name):
            raise InputError(f"{type(database).__name__} has no {field_name!r}: not a preference database")
    return Comparisons(database.better, database.worse, tuple(database.attributes))


# ---------------------------------------------------------------------- metrics
def _pair(true, learned):
    truth = _as_table(true)
    return truth, _as_table(learned, variables=truth.variables)


def structural_hamming_distance(true, learned) -> int:
    """Structural Hamming distance between two dependency graphs.

    Parameters
    ----------
    true, learned : TableNet, CPNet or dict
        Over the same variable names.

    Returns
    -------
    int
        Number of unordered variable pairs whose edge status differs (missing,
        extra or reversed edge; a reversal counts once).
    """
    truth, guess = _pair(true, learned)
    a, b = truth.edges(), guess.edges()
    pairs = {frozenset(e) for e in a | b}
    return sum(1 for pair in pairs
               if {e for e in a if frozenset(e) == pair} != {e for e in b if frozenset(e) == pair})


def edge_precision_recall(true, learned) -> tuple[float, float]:
    """Precision and recall of the learned directed edges.

    Parameters
    ----------
    true, learned : TableNet or CPNet
        The planted and the learned net, same variables.

    Returns
    -------
    (float, float)
        ``|L & T| / |L|`` (1 if no edge was learned) and ``|L & T| / |T|``
        (1 if the planted net has no edge).
    """
    truth, guess = _pair(true, learned)
    a, b = truth.edges(), guess.edges()
    hit = len(a & b)
    return (hit / len(b) if b else 1.0), (hit / len(a) if a else 1.0)


def cpt_agreement(true, learned) -> float:
    """Probability that both nets orient a uniformly random swap the same way.

    For each variable the contexts of the union of both parent sets are
    enumerated; a missing learned row counts as disagreement.  1.0 means the
    nets induce the same swap preferences (the same CP-net semantics up to
    irrelevant parents).

    Parameters
    ----------
    true, learned : TableNet or CPNet
        The planted and the learned net, same variables.

    Returns
    -------
    float
        In [0, 1].
    """
    truth, guess = _pair(true, learned)
    scores = []
    for var in range(truth.n):
        union = sorted(set(truth.parents[var]) | set(guess.parents[var]))
        contexts = np.zeros((2 ** len(union), truth.n), dtype=np.int8)
        if union:
            contexts[:, union] = _bits(np.arange(2 ** len(union), dtype=np.int64), len(union))
        scores.append(np.mean(truth.preferred(contexts, var) == guess.preferred(contexts, var)))
    return float(np.mean(scores))


def pairwise_accuracy(net, comparisons: Comparisons) -> float:
    """Fraction of held-out comparisons the net orients correctly.

    Parameters
    ----------
    net : TableNet, CPNet or dict
        The learned net, over the comparisons' attributes.
    comparisons : Comparisons
        Held-out pairs ``better > worse``.

    Returns
    -------
    float
        Mean over pairs of 1 (the net's ordering query ranks ``better`` first),
        0 (it ranks ``worse`` first) or 1/2 (a missing CPT row decides nothing).

    Raises
    ------
    InputError
        If the net and the comparisons are over different attributes.
    """
    if not isinstance(comparisons, Comparisons):
        comparisons = comparisons_from_database(comparisons)
    table = _as_table(net)
    if set(table.variables) != set(comparisons.attributes):
        raise InputError(f"comparisons are over attributes {list(comparisons.attributes)} but the net "
                         f"is over {list(table.variables)}")
    table = _as_table(table, variables=comparisons.attributes)
    if len(comparisons) == 0:
        raise InputError("pairwise_accuracy needs at least one comparison")
    verdict = table.orient(comparisons.better, comparisons.worse)
    return float(np.mean(np.where(verdict > 0, 1.0, np.where(verdict < 0, 0.0, 0.5))))


def optimum_hamming(true, learned) -> int:
    """Hamming distance between the optimal outcomes of the two nets.

    A variable whose learned CPT row is missing on the optimum sweep counts
    as a mismatch.

    Parameters
    ----------
    true, learned : TableNet or CPNet
        The planted and the learned net, same variables.

    Returns
    -------
    int
        In [0, n_variables].
    """
    truth, guess = _pair(true, learned)
    best, _ = truth.optimum()
    found, _ = guess.optimum()
    undetermined = np.zeros(truth.n, dtype=bool)
    for var in guess.order():
        undetermined[var] = guess.preferred(found[None, :], var)[0] < 0
    return int(np.sum((best != found) | undetermined))


def evaluate(true, learned, test: Comparisons | None = None) -> dict:
    """All metrics of a learned net against the planted one.

    Parameters
    ----------
    true : TableNet, CPNet or dict
        The planted net.
    learned : TableNet, CPNet or dict
        Over the same variable names.
    test : Comparisons, optional
        Held-out comparisons for :func:`pairwise_accuracy`.

    Returns
    -------
    dict
        ``shd``, ``precision``, ``recall``, ``cpt_agreement``,
        ``optimum_hamming``, ``n_edges`` and, with ``test``, ``accuracy``.
    """
    truth = _as_table(true)
    guess = _as_table(learned)
    if set(guess.variables) != set(truth.variables):
        raise InputError(f"the learned net is over {list(guess.variables)} but the planted net over "
                         f"{list(truth.variables)}")
    precision, recall = edge_precision_recall(truth, guess)
    result = {
        "shd": structural_hamming_distance(truth, guess),
        "precision": precision,
        "recall": recall,
        "cpt_agreement": cpt_agreement(truth, guess),
        "optimum_hamming": optimum_hamming(truth, guess),
        "n_edges": len(guess.edges()),
    }
    if test is not None:
        _same_variables(truth, test.attributes, "the test set")
        result["accuracy"] = pairwise_accuracy(guess, test)
    return result


# ---------------------------------------------------------------------- learners
#: Thresholds used for Alg. 2 when the caller gives none (the paper prints no values).
ALG2_DEFAULTS = {"alpha1": 0.1, "alpha2": 0.6}


def _learn_alg2(train: Comparisons, **options):
    from cpnet_lab.learning.core import learn_cpnet

    return learn_cpnet(to_preference_database(train), **{**ALG2_DEFAULTS, **options})


def _learn_alg2_vote(train: Comparisons, **options):
    return _learn_alg2(train, **{"cpt_rule": "pairwise_vote", **options})


def _learn_consistency(train: Comparisons, **options):
    return learn_consistent_cpnet(train, **options)


#: Learners compared by the experiments: name -> function(Comparisons, **options) -> CPNet.
#: ``"alg2"`` is Alg. 2 + Alg. 3 as printed; ``"alg2_vote"`` is Alg. 2 with the learning
#: module's ceteris-paribus ``cpt_rule="pairwise_vote"`` reading of Alg. 3.
LEARNERS = {"alg2": _learn_alg2, "alg2_vote": _learn_alg2_vote, "consistency": _learn_consistency}


def learn(name: str, train, attributes=None, **options):
    """Run learner ``name`` on training comparisons.

    Parameters
    ----------
    name : {"alg2", "alg2_vote", "consistency"}
        ``"alg2"``: the paper's Alg. 2 + Alg. 3 (:func:`cpnet_lab.learning.core.learn_cpnet`,
        options ``alpha1``, ``alpha2``, ...); ``"alg2_vote"``: the same with
        Alg. 3 read as a ceteris-paribus vote; ``"consistency"``:
        :func:`learn_consistent_cpnet` (options ``max_parents``, ``tolerance``).
    train : Comparisons or PreferenceDatabase
    attributes : sequence of str, optional
        The attributes the caller expects; a mismatch with the data raises.
    **options
        Passed to the learner.

    Returns
    -------
    CPNet
    """
    if name not in LEARNERS:
        raise LearningError(f"unknown learner {name!r}; choose from {sorted(LEARNERS)}")
    train = comparisons_from_database(train)
    if attributes is not None and tuple(attributes) != train.attributes:
        raise LearningError(f"learner {name!r} was told attributes {list(attributes)} but the data "
                            f"is over {list(train.attributes)}")
    return LEARNERS[name](train, **options)


# ---------------------------------------------------------------------- experiments
def learning_curve(sizes, n_nets: int = 20, n_variables: int = 9, max_parents: int = 2,
                   design: str = "ranking", noise: float = 0.0, learners=("alg2", "consistency"),
                   learner_options: dict | None = None, n_test: int = 300, seed=None):
    """Metrics of each learner against planted nets, as the training set grows.

    Parameters
    ----------
    sizes : sequence of int
        Training-set sizes in comparisons (see :func:`sample_comparisons`;
        the ranking design rounds up to a whole ranking).
    n_nets : int
        Planted nets per size (the same nets for every size and learner).
    n_variables, max_parents : int
        Passed to :func:`planted_cpnet`.
    design : {"ranking", "swap"}
        How training and held-out comparisons are drawn.
    noise : float
        Fraction of flipped training comparisons; the held-out set is clean.
    learners : sequence of str
        Names in :data:`LEARNERS`.
    learner_options : dict, optional
        ``{learner name: {option: value}}``.
    n_test : int
        Held-out comparisons per planted net (same design).
    seed : int, numpy.random.Generator or None

    Returns
    -------
    pandas.DataFrame
        One row per (learner, net, size): ``learner``, ``design``, ``noise``,
        ``size``, ``n_comparisons``, ``net``, the :func:`evaluate` metrics,
        ``oracle_accuracy`` (the planted net's own accuracy on the held-out
        set: below 1 for rankings, whose incomparable pairs the linear
        extension orders one way and the ordering query maybe the other) and
        ``seconds`` (learning time).
    """
    import pandas as pd

    sizes = [_integer(s, f"sizes[{i}]", 1) for i, s in enumerate(sizes)]
    if not sizes:
        raise InputError("sizes must hold at least one training-set size")
    n_nets = _integer(n_nets, "n_nets", 1)
    noise = _noise_fraction(noise)
    if design not in _DESIGNS:
        raise InputError(f"design must be one of {_DESIGNS}, got {design!r}")
    unknown = [name for name in learners if name not in LEARNERS]
    if unknown:
        raise LearningError(f"unknown learner(s) {unknown}; choose from {sorted(LEARNERS)}")
    learner_options = dict(learner_options or {})
    rows = []
    for net_index, rng in enumerate(spawn(seed, n_nets)):
        planted = planted_cpnet(n_variables, max_parents, seed=rng)
        weights = planted.utility_weights(rng)
        test = sample_comparisons(planted, design, n_test, seed=rng, weights=weights)
        oracle = pairwise_accuracy(planted, test)
        for size in sizes:
            train = sample_comparisons(planted, design, size, seed=rng, weights=weights)
            train = flip_comparisons(train, noise, seed=rng)
            for name in learners:
                start = time.perf_counter()
                learned = learn(name, train, **learner_options.get(name, {}))
                seconds = time.perf_counter() - start
                metrics = evaluate(planted, learned, test)
                rows.append({"learner": name, "design": design, "noise": noise, "size": size,
                             "n_comparisons": len(train), "net": net_index, **metrics,
                             "oracle_accuracy": oracle, "seconds": seconds})
    return pd.DataFrame(rows)


def _ranked_comparisons(outcomes: np.ndarray, scores: np.ndarray, attributes, keep) -> Comparisons | None:
    """All pairs with different scores among rows ``keep`` (higher score better)."""
    better, worse = [], []
    for a in keep:
        for b in keep:
            if scores[a] > scores[b] and not np.array_equal(outcomes[a], outcomes[b]):
                better.append(outcomes[a])
                worse.append(outcomes[b])
    if not better:
        return None
    return Comparisons(np.array(better), np.array(worse), attributes)


def _scored(outcomes, scores, attributes):
    outcomes = np.asarray(outcomes)
    attributes = tuple(attributes)
    if outcomes.ndim != 2 or outcomes.shape[1] != len(attributes):
        raise InputError(f"outcomes must have shape (k, {len(attributes)}) for attributes "
                         f"{list(attributes)}, got {outcomes.shape}")
    scores = np.asarray(scores, dtype=float)
    if scores.shape != (outcomes.shape[0],) or not np.isfinite(scores).all():
        raise InputError(f"scores must be {outcomes.shape[0]} finite numbers, got {scores!r}")
    if np.unique(outcomes, axis=0).shape[0] != outcomes.shape[0]:
        raise InputError("outcomes must be distinct trajectories")
    return _binary_matrix(outcomes, len(attributes), "outcomes"), scores, attributes


def paper_data() -> dict:
    """The reconstructed ten trajectories of Sec. 4 and Alg. 2's recommended thresholds.

    Returns
    -------
    dict
        ``outcomes`` (int8 array, shape (10, 9), best first), ``scores``
        (shape (10,)), ``names``, ``attributes`` (``P1..P9``) and
        ``alg2_options`` (``alpha1``, ``alpha2`` of :mod:`cpnet_lab.reproduction.dataset`).

    Raises
    ------
    InputError
        If :mod:`cpnet_lab.reproduction.dataset` does not define the data set yet.
    """
    from cpnet_lab.reproduction import dataset
    from cpnet_lab.learning.preferences import as_outcome

    if not dataset.OUTCOMES or not dataset.SCORES or dataset.ALPHA1 is None or dataset.ALPHA2 is None:
        raise InputError("cpnet_lab.reproduction.dataset defines no reconstructed data set yet "
                         "(OUTCOMES, SCORES, ALPHA1, ALPHA2 are empty)")
    attributes = tuple(f"P{i}" for i in range(1, 10))
    outcomes = np.array([as_outcome(o, len(attributes)) for o in dataset.OUTCOMES], dtype=np.int8)
    return {"outcomes": outcomes, "scores": np.asarray(dataset.SCORES, dtype=float),
            "names": list(dataset.NAMES), "attributes": attributes,
            "alg2_options": {"alpha1": float(dataset.ALPHA1), "alpha2": float(dataset.ALPHA2)}}


def leave_one_out(outcomes, scores, attributes, learners=("alg2", "consistency"),
                  learner_options: dict | None = None, names=None):
    """Leave-one-trajectory-out accuracy of each learner on a scored set.

    For each trajectory ``t``: learn from every pair among the others, then
    score the learned net on the pairs that involve ``t``.

    Parameters
    ----------
    outcomes : array_like of 0/1, shape (k, n)
        Distinct encoded trajectories (the paper's ten).
    scores : array_like, shape (k,)
        Comfort scores, higher is better; equal scores give no pair.
    attributes : sequence of str
        The ``n`` attribute names.
    learners, learner_options
        As for :func:`learning_curve`.
    names : sequence of str, optional
        Trajectory labels, default ``T1..Tk``.

    Returns
    -------
    pandas.DataFrame
        One row per (learner, left-out trajectory): ``learner``, ``left_out``,
        ``n_train``, ``n_test``, ``accuracy``.
    """
    import pandas as pd

    outcomes, scores, attributes = _scored(outcomes, scores, attributes)
    k = outcomes.shape[0]
    names = list(names) if names is not None else [f"T{i + 1}" for i in range(k)]
    learner_options = dict(learner_options or {})
    rows = []
    for left in range(k):
        others = [i for i in range(k) if i != left]
        train = _ranked_comparisons(outcomes, scores, attributes, others)
        better = [outcomes[i] if scores[i] > scores[left] else outcomes[left]
                  for i in others if scores[i] != scores[left]]
        worse = [outcomes[left] if scores[i] > scores[left] else outcomes[i]
                 for i in others if scores[i] != scores[left]]
        if train is None or not better:
            continue
        test = Comparisons(np.array(better), np.array(worse), attributes)
        for name in learners:
            learned = learn(name, train, **learner_options.get(name, {}))
            rows.append({"learner": name, "left_out": names[left], "n_train": len(train),
                         "n_test": len(test), "accuracy": pairwise_accuracy(learned, test)})
    return pd.DataFrame(rows, columns=["learner", "left_out", "n_train", "n_test", "accuracy"])


def bootstrap_edge_frequencies(outcomes, scores, attributes, learner: str = "alg2",
                               n_resamples: int = 200, seed=None, learner_options: dict | None = None):
    """How often each edge is learned over bootstrap resamples of the trajectories.

    Each resample draws ``k`` trajectories with replacement; repeated draws
    of one trajectory add no pair (equal scores), so a resample holds the
    pairs among its distinct trajectories.

    Parameters
    ----------
    outcomes, scores, attributes
        As for :func:`leave_one_out`.
    learner : str
        Name in :data:`LEARNERS`.
    n_resamples : int
        Number of bootstrap resamples ``>= 1``.
    seed : int, numpy.random.Generator or None
    learner_options : dict, optional
        Options of that learner.

    Returns
    -------
    pandas.DataFrame
        Shape (n, n): entry ``[parent, child]`` is the fraction of usable
        resamples whose learned net has the edge ``parent -> child``;
        ``frame.attrs["n_used"]`` counts the usable resamples.
    """
    import pandas as pd

    outcomes, scores, attributes = _scored(outcomes, scores, attributes)
    n_resamples = _integer(n_resamples, "n_resamples", 1)
    if learner not in LEARNERS:
        raise LearningError(f"unknown learner {learner!r}; choose from {sorted(LEARNERS)}")
    rng = make_rng(seed)
    k, n = outcomes.shape
    counts = np.zeros((n, n))
    used = 0
    for _ in range(n_resamples):
        keep = sorted(set(int(i) for i in rng.integers(0, k, size=k)))
        train = _ranked_comparisons(outcomes, scores, attributes, keep)
        if train is None:
            continue
        learned = _as_table(learn(learner, train, **dict(learner_options or {})), variables=attributes)
        for parent, child in learned.edges():
            counts[parent, child] += 1
        used += 1
    frame = pd.DataFrame(counts / max(used, 1), index=list(attributes), columns=list(attributes))
    frame.index.name = "parent"
    frame.columns.name = "child"
    frame.attrs["n_used"] = used
    return frame


# ---------------------------------------------------------------------- plots
_METRIC_LABELS = {
    "shd": "structural Hamming distance",
    "recall": "edge recall",
    "precision": "edge precision",
    "cpt_agreement": "CPT agreement",
    "accuracy": "held-out pairwise accuracy",
    "optimum_hamming": "Hamming distance of optimum",
}


def plot_learning_curves(frame, metrics=("shd", "cpt_agreement", "accuracy", "optimum_hamming")):
    """Plot learning curves: one row per design, one column per metric.

    Parameters
    ----------
    frame : pandas.DataFrame
        Rows of :func:`learning_curve` (several designs, noises and learners
        may be concatenated).
    metrics : sequence of str
        Columns to plot.

    Returns
    -------
    matplotlib.figure.Figure
        Median over planted nets against the number of comparisons, with the
        inter-quartile band; colour = learner, line style = noise level.
    """
    import matplotlib.pyplot as plt

    missing = [m for m in metrics if m not in frame.columns]
    if missing:
        raise InputError(f"learning-curve frame has no column(s) {missing}")
    designs = list(dict.fromkeys(frame["design"]))
    learners = list(dict.fromkeys(frame["learner"]))
    noises = sorted(set(frame["noise"]))
    styles = ["-", "--", ":", "-."]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(len(designs), len(metrics), figsize=(3.6 * len(metrics), 3.0 * len(designs)),
                             squeeze=False, constrained_layout=True)
    for r, design in enumerate(designs):
        for c, metric in enumerate(metrics):
            ax = axes[r, c]
            for li, learner in enumerate(learners):
                for ni, noise in enumerate(noises):
                    part = frame[(frame["design"] == design) & (frame["learner"] == learner)
                                 & (frame["noise"] == noise)]
                    if part.empty:
                        continue
                    grouped = part.groupby("n_comparisons")[metric]
                    x = np.array(grouped.median().index, dtype=float)
                    ax.plot(x, grouped.median().to_numpy(), styles[ni % len(styles)],
                            color=colours[li % len(colours)], label=f"{learner}, noise {noise:g}")
                    ax.fill_between(x, grouped.quantile(0.25).to_numpy(), grouped.quantile(0.75).to_numpy(),
                                    color=colours[li % len(colours)], alpha=0.12, linewidth=0)
            ax.set_xscale("log")
            ax.set_title(f"{design}: {_METRIC_LABELS.get(metric, metric)}", fontsize=9)
            ax.set_xlabel("training comparisons")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    return fig


def plot_edge_stability(frequencies: dict):
    """Heat maps of bootstrap edge frequencies, one panel per learner.

    Parameters
    ----------
    frequencies : dict of str -> pandas.DataFrame
        Outputs of :func:`bootstrap_edge_frequencies` by learner name.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    if not frequencies:
        raise InputError("plot_edge_stability needs at least one frequency table")
    fig, axes = plt.subplots(1, len(frequencies), figsize=(4.4 * len(frequencies) + 0.8, 4.0),
                             squeeze=False, constrained_layout=True)
    image = None
    for ax, (name, table) in zip(axes[0], frequencies.items()):
        image = ax.imshow(table.to_numpy(), vmin=0.0, vmax=1.0, cmap="viridis")
        ax.set_xticks(range(table.shape[1]), list(table.columns), fontsize=8)
        ax.set_yticks(range(table.shape[0]), list(table.index), fontsize=8)
        ax.set_xlabel("child")
        ax.set_ylabel("parent")
        ax.set_title(f"{name} ({table.attrs.get('n_used', '?')} resamples)", fontsize=9)
        for (i, j), value in np.ndenumerate(table.to_numpy()):
            if value >= 0.05:
                ax.text(j, i, f"{value:.2f}", ha="center", va="center", fontsize=6,
                        color="black" if value > 0.6 else "white")
    fig.colorbar(image, ax=axes[0].tolist(), shrink=0.8, label="edge frequency")
    return fig
