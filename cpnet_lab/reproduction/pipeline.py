"""The whole chain of the paper: recordings -> encoding -> database -> CP-net -> Table 2 -> optimum.

:func:`reproduce_paper` runs it on the reconstructed data set of
:mod:`cpnet_lab.reproduction.dataset`.  It reads the raw recordings when they exist
(``data/raw/learn10_scores.csv`` and the ``data/raw/learn10_*.json`` files it
lists, see :func:`cpnet_lab.reproduction.dataset.raw_recordings`): each recording is
filtered and resampled by :func:`cpnet_lab.recordings.preprocessing.load_trajectory`,
encoded by :func:`cpnet_lab.recordings.encoding.encode`, and the subject's scores turn
the encoded outcomes into the 45 comparisons.  Until the recordings exist it
starts from the encoded outcomes stored in :mod:`cpnet_lab.reproduction.dataset`
(``source="dataset"``); ``source="auto"`` picks whichever is available.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

from cpnet_lab.reproduction import dataset
from cpnet_lab import paths
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import DataFileError, InputError
from cpnet_lab.learning.core import LearningOptions, learn, build_cpnet, table2
from cpnet_lab.learning.preferences import PreferenceDatabase, outcome_string

__all__ = ["Reproduction", "reproduce_paper", "load_raw_database", "ERRATA"]

ERRATA = (
    Erratum(
        key="pipeline-thresholds",
        where="§4 (α1, α2 not reported)",
        kind="reconstruction",
        paper="The thresholds used for Fig. 6 are not given.",
        ours="reproduce_paper() defaults to dataset.ALPHA1 = 0.23, dataset.ALPHA2 = 0.7, inside "
             "the region where the literal learner gives Fig. 6 and Table 2 on the reconstructed "
             "data set (α1 in [0, 0.467), α2 in [0.667, 0.727)); α1 is the centre of its "
             "interval, α2 near the centre of its band.",
        why="Any value of that region reproduces the paper; the centre is the choice least "
            "sensitive to a change of the data. Notebook 04 maps the region.",
    ),
)

_SOURCES = ("auto", "raw", "dataset")


@dataclass
class Reproduction:
    """Everything :func:`reproduce_paper` computed.

    Attributes
    ----------
    source : str
        ``"raw"`` (recordings) or ``"dataset"`` (stored encodings).
    outcomes : dict
        ``{name: "000000111", ...}``, best first.
    database : PreferenceDatabase
        The 45 comparisons.
    table1 : pandas.DataFrame
        Table 1's three comparisons in its O_g / O_b layout, taken from the database.
    cpnet : cpnet_lab.cpnet.network.CPNet
        The learned net, ``cpnet.diagnostics`` the :class:`cpnet_lab.learning.core.Learned`.
    table2 : pandas.DataFrame
        :func:`cpnet_lab.learning.core.table2` (all rows, ``printed`` marks Table 2's).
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


def load_raw_database(directory: Path | None = None):
    """Read, filter, resample and encode the raw recordings; build the database from the scores.

    Parameters
    ----------
    directory : pathlib.Path, optional
        Default :func:`cpnet_lab.paths.raw_dir`.

    Returns
    -------
    outcomes : dict
        ``{name: pattern}`` in file order.
    database : PreferenceDatabase
        From the scores (equal scores give no pair).

    Raises
    ------
    DataFileError
        Missing scores file or recording, or a malformed scores row.
    """
    from cpnet_lab.recordings.encoding import encode
    from cpnet_lab.recordings.preprocessing import load_trajectory

    directory = Path(directory) if directory is not None else paths.raw_dir()
    scores_path = directory / dataset.RAW_SCORES_FILE
    if not scores_path.is_file():
        raise DataFileError(f"{scores_path}: scores file not found (written by "
                            f"scripts/make_raw_data.py)")
    with scores_path.open(newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or not {"file", "name", "score"} <= set(rows[0]):
        raise DataFileError(f"{scores_path}: expected columns file,name,score")
    outcomes, scores = {}, []
    for k, row in enumerate(rows):
        recording = directory / row["file"]
        if not recording.is_file():
            raise DataFileError(f"{recording}: recording listed in {scores_path.name} row {k + 1} "
                                f"not found")
        try:
            scores.append(float(row["score"]))
        except ValueError:
            raise DataFileError(f"{scores_path}: row {k + 1} score {row['score']!r} is not a "
                                f"number") from None
        outcomes[row["name"]] = outcome_string(encode(load_trajectory(recording)))
    db = PreferenceDatabase.from_scores(list(outcomes.values()), scores, names=list(outcomes))
    return outcomes, db


def reproduce_paper(alpha1: float = dataset.ALPHA1, alpha2: float = dataset.ALPHA2,
                    source: str = "auto", directory: Path | None = None,
                    options: LearningOptions | None = None, **overrides) -> Reproduction:
    """Run the paper's chain and return Table 1, the database, the CP-net, Table 2 and the optimum.

    Parameters
    ----------
    alpha1, alpha2 : float
        Thresholds of Alg. 2 in [0, 1]; default the reconstructed values.
    source : {"auto", "raw", "dataset"}
        ``"raw"``: recordings in ``data/raw/``; ``"dataset"``: the encoded
        outcomes of :mod:`cpnet_lab.reproduction.dataset`; ``"auto"``: raw if the scores
        file exists.
    directory : pathlib.Path, optional
        Raw-data directory, default :func:`cpnet_lab.paths.raw_dir`.
    options, **overrides
        Learner options (:class:`cpnet_lab.learning.core.LearningOptions`).

    Returns
    -------
    Reproduction
    """
    if source not in _SOURCES:
        raise InputError(f"source must be one of {_SOURCES}, got {source!r}")
    raw_dir = Path(directory) if directory is not None else paths.raw_dir()
    if source == "auto":
        source = "raw" if (raw_dir / dataset.RAW_SCORES_FILE).is_file() else "dataset"
    if source == "raw":
        outcomes, db = load_raw_database(raw_dir)
    else:
        outcomes = dict(zip(dataset.NAMES, dataset.OUTCOMES))
        db = PreferenceDatabase.from_scores(list(outcomes.values()), dataset.SCORES,
                                            names=list(outcomes))
    present = set(db.pairs())
    missing = [p for p in dataset.TABLE1_PAIRS if p not in present]
    if missing:
        raise DataFileError(f"the {source} data do not contain Table 1's comparisons {missing}")
    table1 = PreferenceDatabase.from_pairs(dataset.TABLE1_PAIRS).to_frame()
    learned = learn(db, alpha1, alpha2, options, **overrides)
    net = build_cpnet(learned)
    return Reproduction(source=source, outcomes=outcomes, database=db, table1=table1, cpnet=net,
                        table2=table2(learned), optimum=learned.optimum_string,
                        alpha1=float(alpha1), alpha2=float(alpha2))
