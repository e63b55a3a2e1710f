"""The learners of the package by name: :data:`LEARNERS`, :func:`make_learner`, :func:`fit_learner`.

Every entry builds a :class:`~cpnet_lab.learning.learner.Learner` from keyword
parameters; ``fit(db)`` on a :class:`~cpnet_lab.learning.preferences.PreferenceDatabase`
returns it fitted, with ``cpnet_`` and ``diagnostics_``.
"""

from __future__ import annotations

from functools import partial

from cpnet_lab.errors import LearningError
from cpnet_lab.learning.consistency import ConsistencyLearner
from cpnet_lab.learning.learner import Alg2Learner, Learner

__all__ = ["LEARNERS", "make_learner", "fit_learner"]

#: name -> factory(**parameters) -> Learner.  ``"alg2"`` is Alg. 2 + Alg. 3 as printed;
#: ``"alg2_vote"`` the same with the ceteris-paribus ``cpt_rule="pairwise_vote"`` reading
#: of Alg. 3; ``"consistency"`` the layered consistency learner.
LEARNERS = {
    "alg2": Alg2Learner,
    "alg2_vote": partial(Alg2Learner, cpt_rule="pairwise_vote"),
    "consistency": ConsistencyLearner,
}


def make_learner(name: str, **params) -> Learner:
    """An unfitted learner ``name`` of :data:`LEARNERS` with ``params``.

    Parameters
    ----------
    name : str
        A key of :data:`LEARNERS`.
    **params
        The learner's constructor parameters.

    Returns
    -------
    Learner

    Raises
    ------
    LearningError
        An unknown name.

    Examples
    --------
    >>> make_learner("consistency", max_parents=1)
    ConsistencyLearner(max_parents=1, tolerance=0.0)
    """
    if name not in LEARNERS:
        raise LearningError(f"unknown learner {name!r}; choose from {sorted(LEARNERS)}")
    return LEARNERS[name](**params)


def fit_learner(name: str, db, attributes=None, **params) -> Learner:
    """Fit learner ``name`` on ``db``, checking the attributes the caller expects.

    Parameters
    ----------
    name : str
        A key of :data:`LEARNERS`.
    db : PreferenceDatabase
    attributes : sequence of str, optional
        The attributes the caller expects; a mismatch with ``db`` raises.
    **params
        The learner's constructor parameters.

    Returns
    -------
    Learner
        Fitted: ``cpnet_`` and ``diagnostics_``.

    Examples
    --------
    >>> from cpnet_lab.learning import PreferenceDatabase
    >>> db = PreferenceDatabase.from_ranking(["11", "10", "00", "01"])
    >>> fit_learner("consistency", db, max_parents=1).cpnet_.parents["P2"]
    ('P1',)
    """
    learner = make_learner(name, **params)
    if attributes is not None and hasattr(db, "attributes") and tuple(attributes) != tuple(db.attributes):
        raise LearningError(f"learner {name!r} was told attributes {list(attributes)} but the data "
                            f"is over {list(db.attributes)}")
    return learner.fit(db)
