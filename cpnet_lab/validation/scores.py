"""How close a learned CP-net is to the planted one.

Structure: :func:`structural_hamming_distance`, :func:`edge_precision_recall`;
preferences: :func:`cpt_agreement`, :func:`pairwise_accuracy` (held-out comparisons),
:func:`optimum_hamming`; all gathered by :func:`evaluate`.  Every metric accepts a
:class:`~cpnet_lab.learning.arrays.TableNet`, a :class:`cpnet_lab.cpnet.network.CPNet`
or its dictionary, and stays defined on empty graphs and incomplete CPTs.
"""

from __future__ import annotations

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError
from cpnet_lab.learning.arrays import Comparisons, TableNet, _as_table, _bits, comparisons_from_database

__all__ = ["structural_hamming_distance", "edge_precision_recall", "cpt_agreement",
           "pairwise_accuracy", "optimum_hamming", "evaluate"]


def _same_variables(net: TableNet, attributes, what: str) -> None:
    if tuple(net.variables) != tuple(attributes):
        raise InputError(f"{what} is over attributes {list(attributes)} but the net is over {list(net.variables)}")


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

    Examples
    --------
    >>> from cpnet_lab.learning import TableNet
    >>> truth = TableNet(("A", "B"), ((), (0,)), ((1,), (0, 1)))          # A -> B
    >>> reversed_ = TableNet(("A", "B"), ((1,), ()), ((1, 0), (1,)))      # B -> A
    >>> structural_hamming_distance(truth, reversed_), structural_hamming_distance(truth, truth)
    (1, 0)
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
    true, learned : TableNet, CPNet or dict
        The planted and the learned net (as for :func:`evaluate`); their edge sets are compared.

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
    true, learned : TableNet, CPNet or dict
        The planted and the learned net (as for :func:`evaluate`); their CPTs are compared.

    Returns
    -------
    agreement : float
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

    Examples
    --------
    >>> import numpy as np
    >>> from cpnet_lab.learning import Comparisons, TableNet
    >>> net = TableNet(("A", "B"), ((), (0,)), ((1,), (0, 1)))     # prefer A = 1, B copies A
    >>> held_out = Comparisons(np.array([[1, 1], [0, 0]]), np.array([[0, 1], [1, 1]]), ("A", "B"))
    >>> pairwise_accuracy(net, held_out)                          # 11 > 01 right, 00 > 11 wrong
    0.5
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
    true, learned : TableNet, CPNet or dict
        The planted and the learned net (as for :func:`evaluate`); their optima are compared.

    Returns
    -------
    distance : int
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

    Examples
    --------
    >>> from cpnet_lab.learning import TableNet
    >>> from cpnet_lab.validation import evaluate
    >>> truth = TableNet(("A", "B"), ((), (0,)), ((1,), (0, 1)))    # A -> B, B copies A
    >>> guess = TableNet(("A", "B"), ((), ()), ((1,), (1,)))        # no edge, B prefers 1
    >>> metrics = evaluate(truth, guess)
    >>> metrics["shd"], metrics["recall"], metrics["cpt_agreement"], metrics["optimum_hamming"]
    (1, 0.0, 0.75, 0)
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


# ---------------------------------------------------------------------- errata
ERRATA = (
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
