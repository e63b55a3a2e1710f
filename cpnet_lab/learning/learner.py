"""The whole learner: Alg. 2, Alg. 3 and the forward sweep, as a result or as a CPNet, and Table 2.

:class:`Learner` is the shape every learner of the package takes (parameters in the
constructor, ``fit(db)`` returning the fitted learner with ``cpnet_`` and
``diagnostics_``); :class:`Alg2Learner` is the paper's learner in that shape.
"""

from __future__ import annotations

from dataclasses import dataclass

from cpnet_lab.cpnet.draw import condition_text
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import LearningError
from cpnet_lab.learning._docs import fill_doc
from cpnet_lab.learning.alg3 import CPTResult, learn_cpt, optimal_sweep, topological_order
from cpnet_lab.learning.counts import learn_structure, options_and_counts
from cpnet_lab.learning.definitions import check_database
from cpnet_lab.learning.options import LearningOptions
from cpnet_lab.learning.preferences import PreferenceDatabase
from cpnet_lab.learning.structure import Structure

__all__ = ["Learned", "learn", "build_cpnet", "learn_cpnet", "table2", "Learner", "Alg2Learner",
           "ALG2_DEFAULTS"]


@dataclass
class Learned:
    """Structure, CPTs and optimum for one (alpha1, alpha2).

    Attributes
    ----------
    structure : Structure
    cpt : CPTResult
    optimum : dict
        ``{attribute: 0/1/None}`` from :func:`~cpnet_lab.learning.alg3.optimal_sweep`.
    """

    structure: Structure
    cpt: CPTResult
    optimum: dict

    @property
    def parents(self) -> dict:
        """``{attribute: [parents]}`` of the learned structure."""
        return self.structure.parents

    @property
    def optimum_string(self) -> str:
        """The optimum as digits, ``?`` where undetermined (e.g. ``"000001111"``)."""
        return "".join("?" if v is None else str(v) for v in self.optimum.values())

    def on_optimal_sweep(self, condition: dict) -> bool:
        """Whether a CPT row with this parent assignment is used by the forward sweep to the optimum.

        These are the rows Table 2 prints (erratum ``learning-table2-printed-rows``).

        Parameters
        ----------
        condition : dict
            ``{parent: value}`` of a CPT row; ``{}`` for a root.

        Returns
        -------
        bool
        """
        return all(self.optimum.get(p) == v for p, v in condition.items())


@fill_doc
def learn(source, alpha1, alpha2, options: LearningOptions | None = None,
          **overrides) -> Learned:
    """Alg. 2 + Alg. 3 + forward sweep, without building a CPNet (fast; pure).

    Parameters
    ----------
    %(learn_source)s

    Returns
    -------
    learned : Learned
        The structure, the CPT rows and the optimum of the forward sweep.

    Raises
    ------
    LearningError
        A threshold that is not a number in [0, 1] (strings and booleans
        included), fewer than two comparisons, an unknown option.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> learned = learn(db, 0.5, 0.6)
    >>> learned.structure.label(), learned.optimum_string
    ('P1<-P3; P3<-P2', '100')
    """
    opts, counts = options_and_counts(source, options, overrides)
    structure = learn_structure(counts, alpha1, alpha2, opts)
    cpt = learn_cpt(counts.db, structure.parents, opts)
    return Learned(structure, cpt, optimal_sweep(cpt, counts.attributes))


def build_cpnet(learned: Learned):
    """Wrap a :class:`Learned` result in a :class:`cpnet_lab.cpnet.network.CPNet`.

    Parameters
    ----------
    learned : Learned

    Returns
    -------
    cpnet_lab.cpnet.network.CPNet
        Built with ``incomplete=True`` when some CPT rows are flagged;
        ``net.diagnostics`` holds ``learned``.
    """
    from cpnet_lab.cpnet.network import CPNet

    names = learned.structure.attributes
    net = CPNet({a: [0, 1] for a in names}, {a: list(ps) for a, ps in learned.parents.items()},
                learned.cpt.cpt(), incomplete=bool(learned.cpt.flagged()))
    net.diagnostics = learned
    return net


@fill_doc
def learn_cpnet(db: PreferenceDatabase, alpha1, alpha2,
                options: LearningOptions | None = None, **overrides):
    """Learn a CP-net from a preference database (Alg. 2 then Alg. 3).

    Parameters
    ----------
    %(learn_db)s

    Returns
    -------
    net : cpnet_lab.cpnet.network.CPNet
        With ``net.diagnostics`` the :class:`Learned` result (g3 matrix,
        comparable attributes, factors, dropped edges, CPT evidence and flags).

    Raises
    ------
    LearningError
        A threshold that is not a number in [0, 1], fewer than two
        comparisons, an unknown option.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> net = learn_cpnet(db, 0.5, 0.6)
    >>> net.parents["P1"], net.diagnostics.optimum_string
    (('P3',), '100')
    >>> learn_cpnet(db, "0.5", 0.6)
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.LearningError: alpha1 must be a number in [0, 1], got the str '0.5' (strings are not converted)
    """
    check_database(db)
    return build_cpnet(learn(db, alpha1, alpha2, options, **overrides))


@fill_doc
def table2(learned: Learned):
    """Every learned CPT row in Table 2's layout, marking the rows Table 2 prints.

    Parameters
    ----------
    %(learned)s

    Returns
    -------
    table : pandas.DataFrame
        Columns ``Variable``, ``Condition`` (``"/"`` for a root, else
        ``"P7 = 1 ∧ P8 = 1"``), ``Preference`` (``"P7 = 1 ≻ P7 = 0"``, or the
        flag in brackets), ``status``, ``printed`` (the row whose parent values
        are the optimum's) and ``evidence`` (the rule's counts).  Roots first,
        then in topological order, printed rows first.

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> frame = table2(learn(db, 0.5, 0.6))
    >>> frame[frame.printed][["Variable", "Condition", "Preference"]].values.tolist()
    [['P2', '/', 'P2 = 0 ≻ P2 = 1'], ['P3', 'P2 = 0', 'P3 = 0 ≻ P3 = 1'], ['P1', 'P3 = 0', 'P1 = 1 ≻ P1 = 0']]
    """
    import pandas as pd

    names = learned.structure.attributes
    order = topological_order(learned.cpt.parents, names)
    roots = [a for a in order if not learned.cpt.parents[a]]
    rank = {a: i for i, a in enumerate(roots + [a for a in order if a not in roots])}
    records = [{"Variable": row.variable, "Condition": condition_text(row.condition),
                "Preference": row.preference, "status": row.status,
                "printed": learned.on_optimal_sweep(row.condition),
                "evidence": ", ".join(f"{k}={v}" for k, v in row.counts.items()),
                "_rank": rank[row.variable]} for row in learned.cpt.rows]
    frame = pd.DataFrame(records)
    frame = frame.sort_values(["_rank", "printed"], ascending=[True, False], kind="stable")
    return frame.drop(columns="_rank").reset_index(drop=True)


class Learner:
    """The shape of every learner: parameters in the constructor, :meth:`fit` on a database.

    A subclass sets its parameters as attributes in ``__init__`` (nothing else
    happens there) and implements ``_fit(db) -> (net, diagnostics)``.  After
    :meth:`fit`, ``cpnet_`` is the learned :class:`~cpnet_lab.cpnet.network.CPNet`
    (its ``diagnostics`` attribute set too) and ``diagnostics_`` what the learner
    reports about the run.
    """

    def fit(self, db: PreferenceDatabase) -> "Learner":
        """Learn a CP-net from ``db``; returns ``self``, fitted.

        Parameters
        ----------
        db : PreferenceDatabase

        Returns
        -------
        Learner
            ``self``, with ``cpnet_`` and ``diagnostics_``.

        Raises
        ------
        LearningError
            ``db`` not a PreferenceDatabase, too small for the learner, or a
            bad parameter.
        """
        if not isinstance(db, PreferenceDatabase):
            raise LearningError(f"{type(self).__name__}.fit needs a PreferenceDatabase, got {type(db).__name__}")
        net, diagnostics = self._fit(db)
        net.diagnostics = diagnostics
        self.cpnet_, self.diagnostics_ = net, diagnostics
        return self

    def _fit(self, db: PreferenceDatabase):
        raise NotImplementedError(f"{type(self).__name__} must implement _fit(db) -> (net, diagnostics)")

    def get_params(self) -> dict:
        """The constructor parameters, ``{name: value}`` (fitted ``*_`` attributes left out).

        Returns
        -------
        dict
        """
        return {k: v for k, v in vars(self).items() if not k.endswith("_")}

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({params})"


#: Thresholds of :class:`Alg2Learner` when the caller gives none (the paper prints no values).
ALG2_DEFAULTS = {"alpha1": 0.1, "alpha2": 0.6}


class Alg2Learner(Learner):
    """The paper's learner, Alg. 2 + Alg. 3 (:func:`learn_cpnet`), as a :class:`Learner`.

    Parameters
    ----------
    alpha1, alpha2 : threshold, optional
        Default :data:`ALG2_DEFAULTS`; read exactly (see :func:`learn_cpnet`).
    options : LearningOptions, optional
    **overrides
        Fields of :class:`LearningOptions` (e.g. ``cpt_rule="pairwise_vote"``).

    Attributes
    ----------
    cpnet_ : CPNet
    diagnostics_ : Learned

    Examples
    --------
    >>> db = PreferenceDatabase.from_ranking(["100", "110", "011", "000", "101"])
    >>> fitted = Alg2Learner(0.5, 0.6).fit(db)
    >>> fitted.cpnet_.parents["P1"], fitted.diagnostics_.optimum_string
    (('P3',), '100')
    """

    def __init__(self, alpha1=ALG2_DEFAULTS["alpha1"], alpha2=ALG2_DEFAULTS["alpha2"],
                 options: LearningOptions | None = None, **overrides):
        self.alpha1, self.alpha2, self.options = alpha1, alpha2, options
        self.overrides = overrides

    def _fit(self, db):
        check_database(db)
        net = build_cpnet(learn(db, self.alpha1, self.alpha2, self.options, **self.overrides))
        return net, net.diagnostics


# ---------------------------------------------------------------------- errata
ERRATA = (
    Erratum(
        key="learning-alg2-default-thresholds",
        where="Sec. 3, Alg. 2 (alpha1, alpha2)",
        kind="interpretation",
        paper="thresholds alpha1, alpha2 in [0, 1]; no values printed",
        ours=(f"Alg2Learner (the experiments on planted nets) runs Alg. 2 with alpha1 = "
              f"{ALG2_DEFAULTS['alpha1']:g}, alpha2 = {ALG2_DEFAULTS['alpha2']:g} and the paper-faithful "
              "options unless told otherwise (ALG2_DEFAULTS)"),
        why=(f"a mid-range pair: alpha2 = {ALG2_DEFAULTS['alpha2']:g} admits factors clearly above chance; the notebook "
             "shows how the verdict moves with other values and the pairwise-vote CPT rule"),
    ),
)
