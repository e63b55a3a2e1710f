"""The whole chain of the paper: recordings -> encoding -> judgments -> CP-net -> Table 2 -> optimum.

:func:`reproduce_paper` runs it on the reconstructed data set
(:mod:`cpnet_lab.reproduction.reconstruction`), reading the data through the
one loader :func:`cpnet_lab.reproduction.sources.load_data`: the recordings
of ``data/raw`` (filtered, resampled and encoded by the §2.3 chain) and the
subject's judgments, or the same recordings simulated in memory, or the
stored codes.

Examples
--------
>>> from cpnet_lab.reproduction import reproduce_paper
>>> result = reproduce_paper(source="dataset")
>>> result.optimum, len(result.database)
('000001111', 45)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import DataFileError, InputError
from cpnet_lab.learning import LearningOptions, PreferenceDatabase, build_cpnet, learn, table2
from cpnet_lab.learning.exact import check_alpha
from cpnet_lab.reproduction import reconstruction
from cpnet_lab.reproduction.published import TABLE1_PAIRS
from cpnet_lab.reproduction.sources import SOURCES, load_data

__all__ = ["Reproduction", "reproduce_paper", "ERRATA"]


@dataclass
class Reproduction:
    """Everything :func:`reproduce_paper` computed.

    Attributes
    ----------
    source : str
        ``"raw"``, ``"simulated"`` or ``"dataset"``.
    outcomes : dict
        ``{name: "000000111", ...}``.
    database : PreferenceDatabase
        The 45 comparisons.
    table1 : pandas.DataFrame
        Table 1's three comparisons in its O_g / O_b layout.
    cpnet : cpnet_lab.cpnet.network.CPNet
        The learned net, ``cpnet.diagnostics`` the learner's result.
    table2 : pandas.DataFrame
        :func:`cpnet_lab.learning.table2` (all rows, ``printed`` marks Table 2's).
    optimum : str
        The optimal outcome, e.g. ``"000001111"``.
    alpha1, alpha2 : float
    """

    source: str
    outcomes: dict
    database: PreferenceDatabase
    table1: object
    cpnet: object
    table2: object
    optimum: str
    alpha1: float
    alpha2: float

    @property
    def learned(self):
        """The full learning result (structure, CPTs, diagnostics) behind :attr:`cpnet`."""
        return self.cpnet.diagnostics


def reproduce_paper(alpha1: float = reconstruction.ALPHA1, alpha2: float = reconstruction.ALPHA2,
                    source: str = "auto", directory: Path | None = None,
                    options: LearningOptions | None = None, kind: str = "judgments",
                    **overrides) -> Reproduction:
    """Run the paper's chain and return Table 1, the database, the CP-net, Table 2 and the optimum.

    Parameters
    ----------
    alpha1, alpha2 : float
        Thresholds of Alg. 2 in [0, 1] (numbers; strings and bools are refused).
    source : {"auto", "raw", "simulated", "dataset"}
        See :mod:`cpnet_lab.reproduction.sources`; ``"auto"``: raw if the scores
        file exists, else the stored codes.
    directory : pathlib.Path, optional
        Raw-data directory, default :func:`cpnet_lab.paths.raw_dir`.
    options, **overrides
        Learner options (:class:`cpnet_lab.learning.LearningOptions`).
    kind : {"judgments", "ranking"}
        With ``source="dataset"``: the judged set or the earlier ranking-based one.

    Returns
    -------
    Reproduction

    Examples
    --------
    >>> result = reproduce_paper(source="dataset")
    >>> result.optimum, len(result.database), result.alpha1, result.alpha2
    ('000001111', 45, 0.27, 0.71)
    >>> result.cpnet
    <CPNet: 9 variables, 8 edges, acyclic, 8 missing rows>
    """
    alpha1, alpha2 = check_alpha("alpha1", alpha1), check_alpha("alpha2", alpha2)
    if not isinstance(source, str) or source not in SOURCES:
        raise InputError(f"source must be one of {SOURCES}, got {source!r}")
    data = load_data(source, directory, kind=kind)
    db = data.database
    present = set(db.pairs())
    missing = [p for p in TABLE1_PAIRS if p not in present]
    if missing:
        raise DataFileError(f"the {data.source} data do not contain Table 1's comparisons {missing}")
    table1 = PreferenceDatabase.from_pairs(TABLE1_PAIRS).to_frame()
    learned = learn(db, alpha1, alpha2, options, **overrides)
    return Reproduction(source=data.source, outcomes=dict(data.outcomes), database=db, table1=table1,
                        cpnet=build_cpnet(learned), table2=table2(learned),
                        optimum=learned.optimum_string, alpha1=alpha1, alpha2=alpha2)


ERRATA = (
    Erratum(
        key="pipeline-thresholds",
        where="§4 (α1, α2 not reported)",
        kind="reconstruction",
        paper="The thresholds used for Fig. 6 are not given.",
        ours="reproduce_paper() defaults to reconstruction.ALPHA1 = 0.27, ALPHA2 = 0.71: the centre of "
             "the region where the literal learner gives Fig. 6, Table 2 and the optimum on the "
             "reconstructed judgments (α1 in [0, 8/15), α2 in [2/3, 3/4); feasibility.reproduction_window), "
             "rounded to two decimals.",
        why="Any value of that region reproduces the paper; the centre is the choice least sensitive "
            "to a change of the data. Notebook 04 maps the region.",
    ),
)
