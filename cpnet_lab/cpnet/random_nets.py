"""Random complete acyclic CP-nets, for tests and benchmarks."""

from __future__ import annotations

import numpy as np

from cpnet_lab.cpnet.network import CPNet
from cpnet_lab.cpnet.tables import MAX_CPT_ROWS, as_count, check_name
from cpnet_lab.errors import CPNetError
from cpnet_lab.rng import make_rng

__all__ = ["random_cpnet"]


def random_cpnet(n_variables, max_parents=3, domain_size=2, seed=None, prefix="X"):
    """A random complete acyclic CP-net.

    Variable ``k`` (named ``f"{prefix}{k+1}"``) draws a parent count uniformly
    from ``0..min(k, max_parents)`` and that many parents among the earlier
    variables; every CPT row is a uniformly random order of the domain.

    Parameters
    ----------
    n_variables : int
        At least 1.
    max_parents : int, optional
        Largest in-degree (default 3).
    domain_size : int, optional
        Values per variable, ``0..domain_size-1`` (default 2, binary).
    seed : int or numpy.random.Generator, optional
        Passed to :func:`cpnet_lab.rng.make_rng`.
    prefix : str, optional
        Start of the variable names.

    Returns
    -------
    CPNet

    Raises
    ------
    CPNetError
        If a count is not an int (bools and strings are refused) or is out of
        range, or if ``domain_size ** max_parents`` passes
        :data:`~cpnet_lab.cpnet.tables.MAX_CPT_ROWS`.

    Examples
    --------
    >>> net = random_cpnet(5, max_parents=2, seed=0)
    >>> net.variables
    ('X1', 'X2', 'X3', 'X4', 'X5')
    >>> net == random_cpnet(5, max_parents=2, seed=0)
    True
    """
    n = as_count(n_variables, "random_cpnet: n_variables", minimum=1)
    max_parents = as_count(max_parents, "random_cpnet: max_parents")
    size = as_count(domain_size, "random_cpnet: domain_size", minimum=1)
    check_name(prefix, "random_cpnet: prefix")
    widest = min(max_parents, n - 1)
    if size ** widest > MAX_CPT_ROWS:
        raise CPNetError(f"random_cpnet: domain_size={size} and max_parents={max_parents} allow tables of "
                         f"{size ** widest} rows, more than MAX_CPT_ROWS={MAX_CPT_ROWS}")
    rng = make_rng(seed)
    names = [f"{prefix}{k + 1}" for k in range(n)]
    values = list(range(size))
    parents, cpt = {}, {}
    for k, var in enumerate(names):
        count = int(rng.integers(0, min(k, max_parents) + 1))
        chosen = sorted(rng.choice(k, size=count, replace=False).tolist()) if count else []
        ps = [names[j] for j in chosen]
        parents[var] = ps
        orders = rng.permuted(_repeat(values, size ** count), axis=1).tolist()
        cpt[var] = [{"if": dict(zip(ps, _digits(r, size, count))), "prefer": order}
                    for r, order in enumerate(orders)]
    return CPNet({v: list(values) for v in names}, parents, cpt)


def _repeat(values, rows):
    return np.tile(np.asarray(values, dtype=np.int64), (rows, 1))


def _digits(r, base, width):
    """``r`` in mixed radix ``base``, ``width`` digits, most significant first."""
    out = [0] * width
    for k in range(width - 1, -1, -1):
        r, out[k] = divmod(r, base)
    return out
