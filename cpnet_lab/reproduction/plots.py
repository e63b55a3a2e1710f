"""Tables and figures of notebooks 04 and 05: Alg. 2 and Alg. 3 shown step by step.

Everything here *presents* what :mod:`cpnet_lab.learning.core` computes; the only
counting done again is the per-comparison breakdown of one quantity
(:func:`comparisons_frame`, :func:`alg3_contributions`), which the notebooks
add up and compare with the package's counts.

* Definitions 1-5 and g1-g3 for one attribute pair: :func:`comparisons_frame`,
  :func:`definitions_table`;
* the g3 matrix as a heat map: :func:`plot_g3_heatmap`;
* Fig. 6: :func:`plot_cpnet`;
* the alpha1 x alpha2 map of learned structures: :func:`phase_map`,
  :func:`plot_alpha_phase_map`;
* every reading of :class:`cpnet_lab.learning.core.LearningOptions` and what it
  changes: :func:`options_table`;
* Alg. 3 step by step, Table 2 against the paper, the forward sweep and the
  literal rule against the pairwise vote: :func:`alg3_steps`,
  :func:`alg3_contributions`, :func:`table2_comparison`, :func:`plot_table2`,
  :func:`sweep_steps`, :func:`rule_comparison`.

The paper's Fig. 6 and Table 2 come from :mod:`cpnet_lab.reproduction.dataset`
(``FIG6_PARENTS``, ``TABLE2_ROWS``) so the comparisons follow the data.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Mapping, Sequence

import numpy as np

from cpnet_lab.reproduction import dataset
from cpnet_lab.cpnet.draw import condition_text
from cpnet_lab.errors import LearningError
from cpnet_lab.learning.core import (EvidenceCounts, Learned, LearningOptions, Structure, alpha_phase_map,
                       build_cpnet, conditional_evidence, conditional_subset, g1, g2, g3, learn,
                       unconditional_evidence, value_pair_subset)
from cpnet_lab.learning.preferences import PreferenceDatabase, outcome_string

__all__ = [
    "PHASE_CLASSES",
    "OPTION_CHOICES",
    "structure_class",
    "comparisons_frame",
    "definitions_table",
    "plot_g3_heatmap",
    "plot_cpnet",
    "PhaseMap",
    "phase_map",
    "plot_alpha_phase_map",
    "options_table",
    "alg3_contributions",
    "alg3_steps",
    "flagged_rows",
    "sweep_steps",
    "table2_comparison",
    "plot_table2",
    "rule_comparison",
]

#: Classes of a learned structure relative to Fig. 6, in the phase map's colour order.
PHASE_CLASSES = ("Fig. 6", "Fig. 6 + extra edges", "part of Fig. 6", "no edge", "other")

#: Each reading of LearningOptions with its alternatives and the erratum that records it.
OPTION_CHOICES = (
    ("direction", ("condition_is_parent", "varying_is_parent"), "learning-alg2-edge-direction"),
    ("strict", (True, False), "learning-alg2-strict"),
    ("edge_threshold", (None, 0.6, 0.8), "learning-alg2-alpha2-double-role"),
    ("pair_reading", ("unordered", "ordered"), "learning-def1-unordered-pair"),
    ("tie_break", ("attribute_order", "reverse_attribute_order"), "learning-alg2-ties"),
    ("cycles", ("drop_lowest", "error"), "learning-alg2-cycles"),
    ("cpt_rule", ("literal", "pairwise_vote"), "learning-alg3-sums"),
    ("cpt_condition", ("own", "both"), "learning-alg3-parent-condition"),
)

_PHASE_COLOURS = ("#2ca02c", "#98df8a", "#ffbb78", "#d9d9d9", "#9ecae1")


def _with_overrides(options: LearningOptions | None, overrides: dict) -> LearningOptions:
    base = LearningOptions() if options is None else options
    if not isinstance(base, LearningOptions):
        raise LearningError(f"options must be a LearningOptions, got {type(base).__name__}")
    known = {f.name for f in fields(LearningOptions)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise LearningError(f"unknown learning option(s) {unknown}; choose from {sorted(known)}")
    return replace(base, **overrides) if overrides else base


def _edges(parents: Mapping[str, Sequence[str]]) -> set:
    return {(p, c) for c, ps in parents.items() for p in ps}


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
    got = _edges(parents)
    want = _edges(dataset.FIG6_PARENTS if target is None else target)
    if got == want:
        return PHASE_CLASSES[0]
    if not got:
        return PHASE_CLASSES[3]
    if got > want:
        return PHASE_CLASSES[1]
    if got < want:
        return PHASE_CLASSES[2]
    return PHASE_CLASSES[4]


# --------------------------------------------------------------------------- definitions 1-5
def comparisons_frame(db: PreferenceDatabase, attribute: str, condition: str):
    """One row per comparison with what Definitions 1-3 and N of Alg. 2 look at.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute : str
        ``Pm``, the attribute whose preference varies.
    condition : str
        ``Pn``, the context attribute.

    Returns
    -------
    pandas.DataFrame
        Columns ``better``, ``worse`` (names when the database has labels,
        else digit strings), ``Pm: better``, ``Pm: worse``, ``Pn: better``,
        ``Pn: worse``, ``in O_Pm`` (Pm differs: Definition 1, unordered
        reading), ``E_Pn=0``, ``E_Pn=1`` (Pn = b on both sides: Definition 3)
        and ``Pm=0 wins`` (the comparison counts in N).

    Raises
    ------
    PreferenceError
        An attribute name the database does not have.
    """
    import pandas as pd

    m = db.index_of(attribute)
    n = db.index_of(condition)
    pairs = db.pairs()
    rows = []
    for k in range(len(db)):
        bm, wm = int(db.better[k, m]), int(db.worse[k, m])
        bn, wn = int(db.better[k, n]), int(db.worse[k, n])
        name = db.labels[k] if db.labels is not None else pairs[k]
        rows.append({"better": name[0], "worse": name[1],
                     f"{attribute}: better": bm, f"{attribute}: worse": wm,
                     f"{condition}: better": bn, f"{condition}: worse": wn,
                     f"in O_{attribute}": bm != wm,
                     f"E_{condition}=0": bm != wm and bn == wn == 0,
                     f"E_{condition}=1": bm != wm and bn == wn == 1,
                     f"{attribute}=0 wins": bm != wm and bm == 0})
    frame = pd.DataFrame(rows)
    frame.index.name = "comparison"
    return frame


def definitions_table(db: PreferenceDatabase, attribute: str, condition: str, alpha1: float,
                      alpha2: float, options: LearningOptions | None = None, **overrides):
    """Definitions 1-5 and g1-g3 of one attribute pair, by the loop functions and the counts.

    Parameters
    ----------
    db : PreferenceDatabase
    attribute, condition : str
        ``Pm`` and ``Pn`` of ``g3(Pm, Pn)``.
    alpha1, alpha2 : float
        Thresholds in [0, 1].
    options, **overrides
        :class:`cpnet_lab.learning.core.LearningOptions`; ``pair_reading`` and
        ``strict`` matter here.

    Returns
    -------
    pandas.DataFrame
        Index: the quantity (``"|O_Pm|"``, ``"E(Pm)"``, ``"comparable"``, ...,
        ``"g3"``); columns ``definition`` (where in §3), ``loops`` (the
        literal functions of :mod:`cpnet_lab.learning.core`) and ``counts``
        (:class:`cpnet_lab.learning.core.EvidenceCounts` and
        :func:`cpnet_lab.learning.core.learn_structure`).  The first value pair of
        the reading, ``(0, 1)``, is shown.
    """
    import pandas as pd
    from cpnet_lab.learning.core import learn_structure

    opts = _with_overrides(options, overrides)
    reading, strict = opts.pair_reading, opts.strict
    m, n = db.index_of(attribute), db.index_of(condition)
    if m == n:
        raise LearningError(f"attribute and condition must differ, got {attribute!r} twice")
    pair = (0, 1)
    counts = EvidenceCounts(db, reading)
    structure = learn_structure(counts, alpha1, alpha2, opts)
    rows = [
        ("|P|", "database size", len(db), counts.n_pairs),
        (f"|O_{attribute}|", "Definition 1", len(value_pair_subset(db, attribute, pair, reading)),
         int(counts.in_pair[m, 0])),
        (f"E({attribute})", "Definition 2",
         unconditional_evidence(db, attribute, pair, reading), float(counts.evidence[m, 0])),
        (f"{attribute} comparable", f"Definition 2, E > α1 = {alpha1:g}",
         bool((unconditional_evidence(db, attribute, pair, reading) > alpha1) if strict else
              (unconditional_evidence(db, attribute, pair, reading) >= alpha1)),
         bool(structure.comparable[m, 0])),
    ]
    for b in (0, 1):
        subset = conditional_subset(db, attribute, pair, condition, b, reading)
        e = conditional_evidence(db, attribute, pair, condition, b, reading)
        rows += [
            (f"|E_{condition}={b}|", "Definition 3", len(subset), int(counts.subset[m, 0, n, b])),
            (f"E({condition}={b} | {attribute})", "Definition 4", e,
             float(counts.conditional[m, 0, n, b])),
            (f"{condition}={b} is a factor", f"Definition 5, E > α2 = {alpha2:g}",
             bool(not np.isnan(e) and (e > alpha2 if strict else e >= alpha2)),
             bool(structure.factor[m, 0, n, b])),
            (f"g1 on E_{condition}={b}", "Alg. 2, max(N, 1 - N)",
             g1(db, attribute, pair, condition, b, reading), float(counts.g1[m, 0, n, b])),
        ]
    rows += [
        ("g2", "Alg. 2, max g1 over factors",
         g2(db, attribute, pair, condition, alpha2, reading, strict), _g2_counts(structure, m, n)),
        (f"g3({attribute}, {condition})", "Alg. 2, max g2 over comparable pairs",
         g3(db, attribute, condition, alpha1, alpha2, reading, strict),
         float(structure.g3[m, n])),
    ]
    frame = pd.DataFrame(rows, columns=["quantity", "definition", "loops", "counts"])
    return frame.set_index("quantity")


def _g2_counts(structure: Structure, m: int, n: int) -> float:
    scores = [float(structure.g1[m, 0, n, b]) for b in (0, 1)
              if structure.factor[m, 0, n, b] and np.isfinite(structure.g1[m, 0, n, b])]
    return max(scores) if scores else float("nan")


# --------------------------------------------------------------------------- figures
def plot_g3_heatmap(structure: Structure, ax=None, annotate: bool = True):
    """The g3 matrix of Alg. 2 as a heat map, drawn edges outlined.

    Parameters
    ----------
    structure : cpnet_lab.learning.core.Structure
        ``structure.g3[m, n] = g3(Pm, Pn)``: rows Pm (the attribute whose
        preference varies), columns Pn (the condition).
    ax : matplotlib.axes.Axes, optional
    annotate : bool
        Write each value in its cell.

    Returns
    -------
    matplotlib.figure.Figure
        Grey cells: undefined (Pm not comparable, no factor in Pn, or the
        diagonal).  Black outline: a kept edge; red dashed: an edge removed
        for a cycle.  The colour bar marks the edge threshold.
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    names = list(structure.attributes)
    index = {a: i for i, a in enumerate(names)}
    values = np.ma.masked_invalid(structure.g3)
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 5.4))
    else:
        fig = ax.figure
    cmap = plt.get_cmap("viridis").with_extremes(bad="#e6e6e6")
    image = ax.imshow(values, cmap=cmap, vmin=0.5, vmax=1.0)
    bar = fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)
    bar.set_label("g3(Pm, Pn)")
    bar.ax.axhline(structure.edge_threshold, color="red", lw=1.5)
    if annotate:
        for (i, j), v in np.ndenumerate(structure.g3):
            if np.isfinite(v):
                ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=7,
                        color="white" if v < 0.75 else "black")
    direction = structure.options.direction

    def cell(parent, child):
        return (index[child], index[parent]) if direction == "condition_is_parent" else \
            (index[parent], index[child])

    for parent, child in structure.edges:
        i, j = cell(parent, child)
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="black", lw=2))
    for drop in structure.dropped:
        i, j = cell(drop["parent"], drop["child"])
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", lw=1.5,
                               ls="--"))
    ax.set_xticks(range(len(names)), names)
    ax.set_yticks(range(len(names)), names)
    ax.set_xlabel("Pn (condition)")
    ax.set_ylabel("Pm (preference varies)")
    ax.set_title(f"g3 at α1 = {structure.alpha1:g}, α2 = {structure.alpha2:g} "
                 f"(edge if g3 {'>' if structure.options.strict else '≥'} "
                 f"{structure.edge_threshold:g})", fontsize=9)
    fig.tight_layout()
    return fig


def plot_cpnet(learned: Learned, title: str | None = None, max_rows: int = 8):
    """Fig. 6: the learned network with its CPT rows beside the nodes.

    Parameters
    ----------
    learned : cpnet_lab.learning.core.Learned
    title : str, optional
        Default: the thresholds and the optimum.
    max_rows : int
        CPT rows shown per node (flagged rows are not in the CPT); the default
        8 shows every row of a node with three binary parents (Fig. 6's P6).

    Returns
    -------
    matplotlib.figure.Figure
    """
    net = build_cpnet(learned)
    ax = net.draw(max_rows=max_rows)
    s = learned.structure
    ax.set_title(title if title is not None else
                 f"α1 = {s.alpha1:g}, α2 = {s.alpha2:g}: optimum {learned.optimum_string}",
                 fontsize=10)
    ax.figure.tight_layout()
    return ax.figure


@dataclass
class PhaseMap:
    """The structure Alg. 2 learns on an alpha1 x alpha2 grid.

    Attributes
    ----------
    alpha1, alpha2 : numpy.ndarray, shapes (A,) and (B,)
    codes : numpy.ndarray of int, shape (A, B)
        Index into ``labels``.
    labels : list of str
        :func:`cpnet_lab.learning.core.structure_label` of each structure.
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
    from cpnet_lab.learning.core import learn_structure

    opts = _with_overrides(options, overrides)
    if not isinstance(source, EvidenceCounts):
        source = EvidenceCounts(source, opts.pair_reading)
    codes, labels = alpha_phase_map(source, alpha1_grid, alpha2_grid, opts)
    parents = []
    for code in range(len(labels)):          # the structure itself, at its first grid point
        i, j = np.argwhere(codes == code)[0]
        parents.append(learn_structure(source, float(alpha1_grid[i]), float(alpha2_grid[j]),
                                       opts).parents)
    class_of = np.array([PHASE_CLASSES.index(structure_class(p, target)) for p in parents])
    edges_of = np.array([len(_edges(p)) for p in parents])
    return PhaseMap(np.asarray(alpha1_grid, dtype=float), np.asarray(alpha2_grid, dtype=float),
                    codes, list(labels), class_of[codes], edges_of[codes])


def plot_alpha_phase_map(phase: PhaseMap, marker: tuple[float, float] | None = None):
    """Two panels: the class of the learned structure and its number of edges over (α1, α2).

    Parameters
    ----------
    phase : PhaseMap
    marker : (float, float), optional
        An (alpha1, alpha2) to mark, e.g. the reproduction's thresholds.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    a1, a2 = phase.alpha1, phase.alpha2
    extent = (a2[0], a2[-1], a1[0], a1[-1])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    cmap = ListedColormap(_PHASE_COLOURS)
    norm = BoundaryNorm(np.arange(len(PHASE_CLASSES) + 1) - 0.5, len(PHASE_CLASSES))
    axes[0].imshow(phase.classes, origin="lower", extent=extent, aspect="auto", cmap=cmap,
                   norm=norm, interpolation="nearest")
    axes[0].legend(handles=[Patch(color=c, label=n) for c, n in zip(_PHASE_COLOURS, PHASE_CLASSES)],
                   loc="upper left", fontsize=7, framealpha=0.9)
    axes[0].set_title("learned structure vs Fig. 6", fontsize=10)
    image = axes[1].imshow(phase.n_edges, origin="lower", extent=extent, aspect="auto",
                           cmap="magma_r", interpolation="nearest")
    fig.colorbar(image, ax=axes[1], label="number of edges")
    axes[1].set_title("edges learned", fontsize=10)
    for ax in axes:
        ax.set_xlabel("α2 (factor and edge threshold)")
        ax.set_ylabel("α1 (comparability threshold)")
        if marker is not None:
            ax.plot(marker[1], marker[0], marker="*", color="red", ms=12, mec="black")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- options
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


def _check(learned: Learned) -> bool:
    comparison = table2_comparison(learned)
    return (structure_class(learned.parents) == PHASE_CLASSES[0]
            and bool(comparison["match"].all())
            and learned.optimum_string == dataset.PAPER_OPTIMUM)


# --------------------------------------------------------------------------- Alg. 3
def alg3_contributions(db: PreferenceDatabase, variable: str, condition: Mapping[str, int],
                       cpt_condition: str = "own"):
    """Which comparisons add to the four Sums of Alg. 3's literal rule for one CPT row.

    Parameters
    ----------
    db : PreferenceDatabase
    variable : str
        ``Pi``.
    condition : mapping
        The row's parent values ``APa(Pi)``, ``{}`` for a root.
    cpt_condition : {"own", "both"}
        ``"own"``: each Sum counts the outcomes (T_g resp. T_b) whose own
        parent values match; ``"both"``: only comparisons whose two outcomes
        match.

    Returns
    -------
    pandas.DataFrame
        One row per comparison: ``better``, ``worse``, ``Pi: better``,
        ``Pi: worse``, ``better matches``, ``worse matches`` and the 0/1
        contributions ``Sum(Pi=0|T_g)``, ``Sum(Pi=1|T_g)``, ``Sum(Pi=0|T_b)``,
        ``Sum(Pi=1|T_b)``; ``frame.sum()`` of the last four are the counts
        ``g0, g1, b0, b1`` of :class:`cpnet_lab.learning.core.CPTRow`.
    """
    import pandas as pd

    if cpt_condition not in ("own", "both"):
        raise LearningError(f"cpt_condition={cpt_condition!r} is not one of ('own', 'both')")
    i = db.index_of(variable)
    idx = {p: db.index_of(p) for p in condition}
    pairs = db.pairs()
    rows = []
    for k in range(len(db)):
        g_match = all(int(db.better[k, j]) == int(condition[p]) for p, j in idx.items())
        b_match = all(int(db.worse[k, j]) == int(condition[p]) for p, j in idx.items())
        if cpt_condition == "both":
            g_match = b_match = g_match and b_match
        gv, bv = int(db.better[k, i]), int(db.worse[k, i])
        name = db.labels[k] if db.labels is not None else pairs[k]
        rows.append({"better": name[0], "worse": name[1], f"{variable}: better": gv,
                     f"{variable}: worse": bv, "better matches": g_match,
                     "worse matches": b_match,
                     "Sum(Pi=0|T_g)": int(g_match and gv == 0), "Sum(Pi=1|T_g)": int(g_match and gv == 1),
                     "Sum(Pi=0|T_b)": int(b_match and bv == 0), "Sum(Pi=1|T_b)": int(b_match and bv == 1)})
    frame = pd.DataFrame(rows)
    frame.index.name = "comparison"
    return frame


def alg3_steps(learned: Learned):
    """Every CPT row of Alg. 3 with the comparisons of its rule and the verdict.

    Parameters
    ----------
    learned : cpnet_lab.learning.core.Learned

    Returns
    -------
    pandas.DataFrame
        Literal rule: columns ``Variable``, ``Condition``, ``Sum(Pi=0|T_g)``,
        ``Sum(Pi=1|T_b)``, ``0 ≻ 1 test``, ``Sum(Pi=1|T_g)``, ``Sum(Pi=0|T_b)``,
        ``1 ≻ 0 test``, ``status``, ``Preference`` and ``printed`` (on the
        optimal sweep, as Table 2 prints).  Pairwise vote: ``wins0``,
        ``wins1`` instead of the sums and tests.
    """
    import pandas as pd

    rows = []
    for row in learned.cpt.rows:
        record = {"Variable": row.variable, "Condition": condition_text(row.condition)}
        c = row.counts
        if "g0" in c:
            record.update({"Sum(Pi=0|T_g)": c["g0"], "Sum(Pi=1|T_b)": c["b1"],
                           "0 ≻ 1 test": c["g0"] > c["b1"],
                           "Sum(Pi=1|T_g)": c["g1"], "Sum(Pi=0|T_b)": c["b0"],
                           "1 ≻ 0 test": c["g1"] > c["b0"]})
        else:
            record.update({"wins0": c["wins0"], "wins1": c["wins1"]})
        record["status"] = row.status
        record["Preference"] = ("(flagged)" if row.preferred is None else
                                f"{row.variable} = {row.preferred} ≻ {row.variable} = "
                                f"{1 - row.preferred}")
        record["printed"] = learned.on_optimal_sweep(row.condition)
        rows.append(record)
    return pd.DataFrame(rows)


def flagged_rows(learned: Learned):
    """The CPT rows Alg. 3 leaves undecided (tie, conflict, no evidence), with their counts.

    Parameters
    ----------
    learned : cpnet_lab.learning.core.Learned

    Returns
    -------
    pandas.DataFrame
        Columns ``Variable``, ``Condition``, ``status`` and the rule's counts
        (``g0, g1, b0, b1`` or ``wins0, wins1``); empty (with the first three
        columns) when every row is decided.
    """
    import pandas as pd

    rows = [{"Variable": r.variable, "Condition": condition_text(r.condition), "status": r.status,
             **r.counts} for r in learned.cpt.flagged()]
    return pd.DataFrame(rows) if rows else pd.DataFrame(columns=["Variable", "Condition", "status"])


def sweep_steps(learned: Learned):
    """The forward sweep that reaches the optimum, one attribute per step.

    Parameters
    ----------
    learned : cpnet_lab.learning.core.Learned

    Returns
    -------
    pandas.DataFrame
        Columns ``step``, ``Variable``, ``parents' values`` (as chosen in the
        earlier steps), ``CPT row status``, ``value`` (None where the row
        needed is flagged) and ``outcome so far`` (``·`` = not yet chosen,
        ``?`` = undetermined).
    """
    import pandas as pd

    net = build_cpnet(learned)
    order = net.topological_order()
    names = list(learned.structure.attributes)
    table = {(r.variable, tuple(sorted(r.condition.items()))): r for r in learned.cpt.rows}
    chosen: dict[str, int | None] = {}
    rows = []
    for step, name in enumerate(order, start=1):
        ps = learned.cpt.parents.get(name, [])
        if any(chosen[p] is None for p in ps):
            value, status, condition = None, "parent undetermined", "?"
        else:
            assignment = {p: chosen[p] for p in ps}
            row = table[(name, tuple(sorted(assignment.items())))]
            value, status, condition = row.preferred, row.status, condition_text(assignment)
        chosen[name] = value
        so_far = "".join("·" if a not in chosen else "?" if chosen[a] is None else str(chosen[a])
                         for a in names)
        rows.append({"step": step, "Variable": name, "parents' values": condition,
                     "CPT row status": status, "value": value, "outcome so far": so_far})
    if {a: chosen[a] for a in names} != learned.optimum:
        raise LearningError("the sweep disagrees with learning.optimal_sweep: "
                            f"{chosen} vs {learned.optimum}")
    return pd.DataFrame(rows)


def table2_comparison(learned: Learned, paper_rows: Sequence | None = None):
    """Table 2 as printed against the learned CPTs, row by row.

    Parameters
    ----------
    learned : cpnet_lab.learning.core.Learned
    paper_rows : sequence of (variable, condition, preferred), optional
        Default :data:`cpnet_lab.reproduction.dataset.TABLE2_ROWS`.

    Returns
    -------
    pandas.DataFrame
        Columns ``Condition``, ``paper`` (Table 2's preference), ``learned``
        (ours, or the flag / ``(no such row)``), ``status`` and ``match``.
    """
    import pandas as pd

    rows = []
    for variable, condition, preferred in (dataset.TABLE2_ROWS if paper_rows is None
                                           else paper_rows):
        paper = f"{variable} = {preferred} ≻ {variable} = {1 - preferred}"
        try:
            row = learned.cpt.lookup(variable, dict(condition))
        except LearningError:
            ours, status, match = "(no such row)", "missing", False
        else:
            status = row.status
            ours = (f"({row.status})" if row.preferred is None else
                    f"{variable} = {row.preferred} ≻ {variable} = {1 - row.preferred}")
            match = row.preferred == preferred
        rows.append({"Condition": condition_text(condition), "paper": paper, "learned": ours,
                     "status": status, "match": match})
    return pd.DataFrame(rows)


def plot_table2(comparison, title: str = "Table 2: paper vs learned"):
    """Draw a :func:`table2_comparison` as a table figure, mismatches in red.

    Parameters
    ----------
    comparison : pandas.DataFrame
        From :func:`table2_comparison`.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    columns = ["Condition", "paper", "learned"]
    cells = comparison[columns].values.tolist()
    fig, ax = plt.subplots(figsize=(7.5, 0.35 * len(cells) + 0.9))
    ax.axis("off")
    table = ax.table(cellText=cells, colLabels=["Condition", "Preference (paper)",
                                                "Preference (learned)"],
                     loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.3)
    for k, match in enumerate(comparison["match"].tolist(), start=1):
        colour = "#e5f5e0" if match else "#fcbba1"
        table[k, 2].set_facecolor(colour)
    for j in range(len(columns)):
        table[0, j].set_facecolor("#dbe9f6")
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def rule_comparison(db: PreferenceDatabase, alpha1: float, alpha2: float,
                    options: LearningOptions | None = None, **overrides):
    """The literal Alg. 3 and the pairwise vote on the same structure, row by row.

    Parameters
    ----------
    db : PreferenceDatabase
    alpha1, alpha2 : float
        Thresholds in [0, 1].
    options, **overrides
        Learner options (``cpt_rule`` is set by the comparison).

    Returns
    -------
    summary : dict
        ``{"literal": optimum, "pairwise_vote": optimum}``.
    rows : pandas.DataFrame
        ``Variable``, ``Condition``, ``literal``, ``literal status``,
        ``pairwise_vote``, ``vote status``, ``wins0``, ``wins1``, ``printed``
        (on the literal rule's sweep) and ``agree``.
    """
    import pandas as pd

    literal = learn(db, alpha1, alpha2, options, **{**overrides, "cpt_rule": "literal"})
    vote = learn(db, alpha1, alpha2, options, **{**overrides, "cpt_rule": "pairwise_vote"})
    rows = []
    for a, b in zip(literal.cpt.rows, vote.cpt.rows):
        rows.append({"Variable": a.variable, "Condition": condition_text(a.condition),
                     "literal": a.preferred, "literal status": a.status,
                     "pairwise_vote": b.preferred, "vote status": b.status,
                     "wins0": b.counts["wins0"], "wins1": b.counts["wins1"],
                     "printed": literal.on_optimal_sweep(a.condition),
                     "agree": a.preferred == b.preferred})
    frame = pd.DataFrame(rows).astype({"literal": "Int64", "pairwise_vote": "Int64"})
    return {"literal": literal.optimum_string, "pairwise_vote": vote.optimum_string}, frame
