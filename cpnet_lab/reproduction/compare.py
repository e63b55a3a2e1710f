"""The learner's results against the paper's: Fig. 6 classes, the α phase map, the options, Table 2.

These tables and figures need the published results of
:mod:`cpnet_lab.reproduction.dataset` (``FIG6_PARENTS``, ``TABLE2_ROWS``,
``PAPER_OPTIMUM``); the learner's own explanation tables are in
:mod:`cpnet_lab.learning.explain` and its figures in :mod:`cpnet_lab.learning.plots`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from cpnet_lab.cpnet.draw import condition_text
from cpnet_lab.errors import LearningError
from cpnet_lab.learning import (OPTION_CHOICES, EvidenceCounts, Learned, LearningOptions,
                                alpha_phase_map, edge_set, learn, learn_structure, resolve_options,
                                row_preference)
from cpnet_lab.learning.preferences import PreferenceDatabase
from cpnet_lab.reproduction import dataset

__all__ = [
    "PHASE_CLASSES",
    "structure_class",
    "PhaseMap",
    "phase_map",
    "options_table",
    "options_summary",
    "table2_comparison",
]

#: Classes of a learned structure relative to Fig. 6, in the phase map's colour order.
PHASE_CLASSES = ("Fig. 6", "Fig. 6 + extra edges", "part of Fig. 6", "no edge", "other")


def structure_class(parents: Mapping[str, Sequence[str]],
                    target: Mapping[str, Sequence[str]] | None = None) -> str:
    """How a learned structure relates to Fig. 6 (one of :data:`PHASE_CLASSES`).

    Parameters
    ----------
    parents : mapping
        ``{attribute: [parents]}``.
    target : mapping, optional
        The reference structure, default :data:`cpnet_lab.reproduction.dataset.FIG6_PARENTS`.

    Returns
    -------
    str
        ``"Fig. 6"`` (same edges), ``"Fig. 6 + extra edges"`` (a strict
        superset), ``"part of Fig. 6"`` (a non-empty strict subset),
        ``"no edge"`` or ``"other"``.
    """
    got = edge_set(parents)
    want = edge_set(dataset.FIG6_PARENTS if target is None else target)
    if got == want:
        return PHASE_CLASSES[0]
    if not got:
        return PHASE_CLASSES[3]
    if got > want:
        return PHASE_CLASSES[1]
    if got < want:
        return PHASE_CLASSES[2]
    return PHASE_CLASSES[4]


@dataclass
class PhaseMap:
    """The structure Alg. 2 learns on an alpha1 x alpha2 grid.

    Attributes
    ----------
    alpha1, alpha2 : numpy.ndarray, shapes (A,) and (B,)
    codes : numpy.ndarray of int, shape (A, B)
        Index into ``labels``.
    labels : list of str
        :func:`cpnet_lab.learning.structure_label` of each structure.
    classes : numpy.ndarray of int, shape (A, B)
        Index into :data:`PHASE_CLASSES`.
    n_edges : numpy.ndarray of int, shape (A, B)
    """

    alpha1: np.ndarray
    alpha2: np.ndarray
    codes: np.ndarray
    labels: list
    classes: np.ndarray
    n_edges: np.ndarray

    def region(self, name: str = PHASE_CLASSES[0]) -> np.ndarray:
        """Boolean mask, shape (A, B), of the grid points whose class is ``name``.

        Parameters
        ----------
        name : str
            One of :data:`PHASE_CLASSES`.

        Returns
        -------
        numpy.ndarray of bool, shape (A, B)

        Raises
        ------
        LearningError
            For an unknown class name.
        """
        if name not in PHASE_CLASSES:
            raise LearningError(f"phase class {name!r} is not one of {PHASE_CLASSES}")
        return self.classes == PHASE_CLASSES.index(name)

    def frame(self):
        """One row per learned structure: class, edges, grid share and alpha ranges.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        rows = []
        for code, label in enumerate(self.labels):
            mask = self.codes == code
            i, j = np.nonzero(mask)
            rows.append({"structure": label,
                         "class": PHASE_CLASSES[int(self.classes[mask][0])],
                         "edges": int(self.n_edges[mask][0]),
                         "grid points": int(mask.sum()),
                         "α1 from": float(self.alpha1[i.min()]), "α1 to": float(self.alpha1[i.max()]),
                         "α2 from": float(self.alpha2[j.min()]), "α2 to": float(self.alpha2[j.max()])})
        return pd.DataFrame(rows).sort_values("grid points", ascending=False,
                                              kind="stable").reset_index(drop=True)


    def class_table(self):
        """Each class of :data:`PHASE_CLASSES` that occurs: grid points and alpha ranges.

        Returns
        -------
        pandas.DataFrame
            Columns ``class``, ``grid points``, ``α1 from``, ``α1 to``,
            ``α2 from``, ``α2 to``, in :data:`PHASE_CLASSES` order; classes
            that occur nowhere on the grid are left out.
        """
        import pandas as pd

        rows = []
        for name in PHASE_CLASSES:
            i, j = np.nonzero(self.region(name))
            if len(i):
                rows.append({"class": name, "grid points": len(i),
                             "α1 from": float(self.alpha1[i.min()]), "α1 to": float(self.alpha1[i.max()]),
                             "α2 from": float(self.alpha2[j.min()]), "α2 to": float(self.alpha2[j.max()])})
        return pd.DataFrame(rows, columns=["class", "grid points", "α1 from", "α1 to", "α2 from", "α2 to"])

    def describe(self, name: str = PHASE_CLASSES[0]) -> str:
        """One sentence: which classes occur, and which lie below and above ``name`` in alpha2.

        Below / above are the classes learned, at an alpha1 where ``name``
        occurs, at a smaller / larger alpha2 than every point of ``name`` at
        that alpha1.

        Parameters
        ----------
        name : str
            One of :data:`PHASE_CLASSES`, default ``"Fig. 6"``.

        Returns
        -------
        str

        Examples
        --------
        >>> import numpy as np
        >>> m = PhaseMap(np.array([0.0]), np.array([0.1, 0.5, 0.9]), np.array([[0, 1, 2]]),
        ...              ["a", "b", "c"], np.array([[4, 0, 3]]), np.array([[9, 8, 0]]))
        >>> m.describe()
        'Of 3 grid points, Fig. 6 is learned on 1, no edge on 1, other on 1 (never: Fig. 6 + extra edges, part of Fig. 6); at the α1 where Fig. 6 is learned, below its α2 band: other; above it: no edge.'
        """
        table = self.class_table()
        parts = ", ".join(f"{row['class']} {'is learned ' if k == 0 else ''}on {row['grid points']}"
                          for k, (_, row) in enumerate(table.iterrows()))
        never = [c for c in PHASE_CLASSES if c not in set(table["class"])]
        text = f"Of {self.classes.size} grid points, {parts}" + (f" (never: {', '.join(never)})" if never else "")
        mask = self.region(name)
        if not mask.any():
            return text + f"; {name} is learned nowhere."
        below, above = set(), set()
        for i in np.flatnonzero(mask.any(axis=1)):
            j = np.flatnonzero(mask[i])
            below.update(self.classes[i, :j.min()].tolist())
            above.update(self.classes[i, j.max() + 1:].tolist())

        def names(found):
            return ", ".join(PHASE_CLASSES[k] for k in sorted(found)) or "nothing (grid edge)"

        return (text + f"; at the α1 where {name} is learned, below its α2 band: {names(below)}; "
                f"above it: {names(above)}.")


def phase_map(source, alpha1_grid: Sequence[float], alpha2_grid: Sequence[float],
              target: Mapping[str, Sequence[str]] | None = None,
              options: LearningOptions | None = None, **overrides) -> PhaseMap:
    """Classify the structure learned at every grid point (see :func:`structure_class`).

    Parameters
    ----------
    source : EvidenceCounts or PreferenceDatabase
    alpha1_grid, alpha2_grid : sequence of float
        Values in [0, 1].
    target : mapping, optional
        Reference structure, default Fig. 6.
    options, **overrides
        Learner options.

    Returns
    -------
    PhaseMap
    """
    opts = resolve_options(options, overrides)
    if not isinstance(source, EvidenceCounts):
        source = EvidenceCounts(source, opts.pair_reading)
    codes, labels = alpha_phase_map(source, alpha1_grid, alpha2_grid, opts)
    parents = []
    for code in range(len(labels)):          # the structure itself, at its first grid point
        i, j = np.argwhere(codes == code)[0]
        parents.append(learn_structure(source, alpha1_grid[i], alpha2_grid[j],
                                       opts).parents)
    class_of = np.array([PHASE_CLASSES.index(structure_class(p, target)) for p in parents])
    edges_of = np.array([len(edge_set(p)) for p in parents])
    return PhaseMap(np.asarray(alpha1_grid, dtype=float), np.asarray(alpha2_grid, dtype=float),
                    codes, list(labels), class_of[codes], edges_of[codes])


def options_table(db: PreferenceDatabase, alpha1: float, alpha2: float):
    """What each reading of the text changes at one (alpha1, alpha2).

    Every alternative of :data:`OPTION_CHOICES` is applied alone on top of the
    paper-faithful defaults.

    Parameters
    ----------
    db : PreferenceDatabase
    alpha1, alpha2 : float
        Thresholds in [0, 1].

    Returns
    -------
    pandas.DataFrame
        Columns ``option``, ``value``, ``default`` (bool), ``erratum`` (its key
        in ``errata.table("learning")``), ``structure`` (a
        :data:`PHASE_CLASSES` name), ``edges``, ``optimum`` and
        ``reproduces`` (exactly Fig. 6's edges, Table 2's printed rows and
        the optimum :data:`cpnet_lab.reproduction.dataset.PAPER_OPTIMUM`); an option
        that raises (e.g. ``cycles="error"`` on a cycle) shows the error.
    """
    import pandas as pd

    defaults = LearningOptions()
    rows = []
    for name, values, key in OPTION_CHOICES:
        for value in values:
            row = {"option": name, "value": repr(value), "default": getattr(defaults, name) == value,
                   "erratum": key}
            try:
                learned = learn(db, alpha1, alpha2, **{name: value})
            except LearningError as exc:
                row.update(structure="(error)", edges=None, optimum=str(exc)[:60],
                           reproduces=False)
            else:
                check = _check(learned)
                row.update(structure=structure_class(learned.parents),
                           edges=len(learned.structure.edges), optimum=learned.optimum_string,
                           reproduces=check)
            rows.append(row)
    return pd.DataFrame(rows)


def options_summary(table) -> str:
    """One sentence from :func:`options_table`: which alternative readings keep the reproduction.

    Each non-default reading falls in one of three groups: it still
    ``reproduces`` (Fig. 6, Table 2 and the optimum), it keeps Fig. 6's
    structure but not Table 2 or the optimum, or it changes (or fails to
    learn) the structure.

    Parameters
    ----------
    table : pandas.DataFrame
        As returned by :func:`options_table`.

    Returns
    -------
    str

    Examples
    --------
    >>> import pandas as pd
    >>> t = pd.DataFrame({"option": ["a", "a", "b"], "value": ["1", "2", "3"], "default": [True, False, False],
    ...                   "structure": ["Fig. 6", "Fig. 6", "other"], "reproduces": [True, False, False]})
    >>> options_summary(t)
    'Of 2 alternative readings, none still reproduces Fig. 6, Table 2 and the optimum; a=2 keeps Fig. 6 but changes Table 2 or the optimum; b=3 changes the structure.'
    """
    alternatives = table[~table["default"].astype(bool)]
    label = [f"{o}={v}" for o, v in zip(alternatives["option"], alternatives["value"])]
    keeps = (alternatives["structure"] == PHASE_CLASSES[0]).to_numpy()
    good = alternatives["reproduces"].astype(bool).to_numpy()
    groups = [(good, "still reproduces Fig. 6, Table 2 and the optimum",
               "still reproduce Fig. 6, Table 2 and the optimum"),
              (keeps & ~good, "keeps Fig. 6 but changes Table 2 or the optimum",
               "keep Fig. 6 but change Table 2 or the optimum"),
              (~keeps, "changes the structure", "change the structure")]
    parts = []
    for mask, singular, plural in groups:
        names = [n for n, m in zip(label, mask) if m]
        parts.append(f"{', '.join(names) or 'none'} {plural if len(names) > 1 else singular}")
    return f"Of {len(label)} alternative readings, " + "; ".join(parts) + "."


def _check(learned: Learned) -> bool:
    comparison = table2_comparison(learned)
    return (structure_class(learned.parents) == PHASE_CLASSES[0]
            and bool(comparison["match"].all())
            and learned.optimum_string == dataset.PAPER_OPTIMUM)


def table2_comparison(learned: Learned, paper_rows: Sequence | None = None):
    """Table 2 as printed against the learned CPTs, row by row.

    Parameters
    ----------
    learned : cpnet_lab.learning.Learned
    paper_rows : sequence of (variable, condition, preferred), optional
        Default :data:`cpnet_lab.reproduction.dataset.TABLE2_ROWS`.

    Returns
    -------
    pandas.DataFrame
        Columns ``Variable``, ``Condition``, ``paper`` (Table 2's preference), ``learned``
        (ours, or the flag / ``(no such row)``), ``status`` and ``match``.
    """
    import pandas as pd

    rows = []
    for variable, condition, preferred in (dataset.TABLE2_ROWS if paper_rows is None
                                           else paper_rows):
        paper = row_preference(variable, preferred)
        try:
            row = learned.cpt.lookup(variable, dict(condition))
        except LearningError:
            ours, status, match = "(no such row)", "missing", False
        else:
            status = row.status
            ours = row.preference
            match = row.preferred == preferred
        rows.append({"Variable": variable, "Condition": condition_text(condition), "paper": paper,
                     "learned": ours,
                     "status": status, "match": match})
    return pd.DataFrame(rows)


