"""The one data-source loader: the ten reaches, their codes, scores and judgments.

One vocabulary, :data:`SOURCES`:

* ``"raw"`` — the recordings in ``data/raw/`` listed by ``learn10_scores.csv``
  (columns ``file,name,score``), each run through the §2.3 chain and encoded,
  and the subject's judgments in ``learn10_judgments.csv`` (columns
  ``better,worse``, trajectory names; without that file the scores decide
  every pair, equal scores giving none);
* ``"simulated"`` — the same recordings generated in memory by
  :func:`cpnet_lab.synthetic.simulate.simulate_reach` (nothing is written),
  with the stored judgments;
* ``"dataset"`` — the codes and judgments stored in
  :mod:`cpnet_lab.reproduction.reconstruction`, no recordings (fast);
* ``"auto"`` — ``"raw"`` if the scores file exists, else ``"simulated"`` for
  :func:`recorded_trajectories` and ``"dataset"`` for :func:`load_data`.

The scores and judgments files are read and checked only here
(:func:`read_scores`, :func:`read_judgments`).

Examples
--------
>>> from cpnet_lab.reproduction import sources
>>> data = sources.load_data("dataset")
>>> data.source, len(data.database)
('dataset', 45)
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cpnet_lab import paths
from cpnet_lab.errors import DataFileError, InputError, PlanningError, RecordingError
from cpnet_lab.learning import PreferenceDatabase
from cpnet_lab.recordings.encoding import encode

__all__ = ["SOURCES", "RECORDED_SOURCES", "SIMULATED_SEED", "RecordedSet", "recorded_trajectories",
           "DataSet", "load_data", "read_scores", "read_judgments", "check_source"]

#: Every data source, one vocabulary.
SOURCES = ("auto", "raw", "simulated", "dataset")
#: The sources that have trajectories (accepted by :func:`recorded_trajectories`).
RECORDED_SOURCES = ("auto", "raw", "simulated")
#: Base seed of the in-memory recordings when ``data/raw/`` has none (recording k uses seed + k).
SIMULATED_SEED = 2100

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")


def check_source(source, allowed=SOURCES, error=InputError) -> str:
    """``source`` if it is one of ``allowed``; else ``error`` naming the value (strings only)."""
    if not isinstance(source, str) or source not in allowed:
        raise error(f"source must be one of {allowed}, got {source!r}")
    return source


def read_scores(path) -> list[tuple[str, str, float]]:
    """Rows ``(file, name, score)`` of a scores CSV, checked.

    Parameters
    ----------
    path : pathlib.Path
        CSV with a header ``file,name,score``.

    Returns
    -------
    list of (str, str, float)

    Raises
    ------
    DataFileError
        Missing file or header, a score that is not a finite number, a name
        that is not letters/digits/``_``/``-`` starting with a letter, or a
        repeated name or file; the message names the file and row.
    """
    path = Path(path)
    if not path.is_file():
        raise DataFileError(f"{path}: scores file not found (scripts/make_raw_data.py writes it)")
    with path.open(newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or not {"file", "name", "score"} <= set(rows[0]):
        raise DataFileError(f"{path}: expected a header with columns file,name,score and at least one row")
    out, names, files = [], set(), set()
    for k, row in enumerate(rows, start=1):
        text, name, file = row["score"], row["name"], row["file"]
        try:
            score = float(text)
        except (TypeError, ValueError):
            raise DataFileError(f"{path}: row {k} score {text!r} is not a number") from None
        if not math.isfinite(score):
            raise DataFileError(f"{path}: row {k} score {text!r} is not finite")
        if name is None or not _NAME.match(name):
            raise DataFileError(f"{path}: row {k} name {name!r} is not a trajectory name (letters, digits, "
                                "'_' or '-', starting with a letter)")
        if not file or not file.endswith(".json") or "/" in file or "\\" in file:
            raise DataFileError(f"{path}: row {k} file {file!r} is not a .json file name in the directory")
        if name in names or file in files:
            raise DataFileError(f"{path}: row {k} repeats name {name!r} or file {file!r}")
        names.add(name)
        files.add(file)
        out.append((file, name, score))
    return out


def read_judgments(path, names, repeats: str = "error") -> list[tuple[str, str]]:
    """Rows ``(better, worse)`` of a judgments CSV, checked against the trajectory ``names``.

    Parameters
    ----------
    path : str or pathlib.Path
        CSV with a header holding ``better`` and ``worse`` (trajectory names); further
        columns are allowed and ignored.
    names : iterable of str
        The known trajectory names.
    repeats : {"error", "keep"}, optional
        A pair judged a second time (either way round) is an error, or is kept.

    Returns
    -------
    list of (str, str)
        In file order.

    Raises
    ------
    DataFileError
        Missing file or header, an unknown name, a self-comparison, or (``repeats="error"``)
        a pair judged twice; the message names the file and row.
    InputError
        An unknown ``repeats``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = pathlib.Path(tmp) / "judge.csv"
    ...     _ = path.write_text("better,worse,note\\nA,B,x\\nB,A,y\\n")
    ...     read_judgments(path, ["A", "B"], repeats="keep")
    [('A', 'B'), ('B', 'A')]
    """
    if repeats not in ("error", "keep"):
        raise InputError(f"repeats must be 'error' or 'keep', got {repeats!r}")
    path = Path(path)
    if not path.is_file():
        raise DataFileError(f"{path}: judgments file not found")
    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:
            rows = list(csv.DictReader(handle))
    except (UnicodeDecodeError, csv.Error) as exc:
        raise DataFileError(f"{path}: not a UTF-8 CSV file ({exc})") from None
    if not rows or not {"better", "worse"} <= set(rows[0]):
        raise DataFileError(f"{path}: expected a header with columns better,worse and at least one row")
    known, seen, out = set(names), set(), []
    for k, row in enumerate(rows, start=1):
        better, worse = row["better"], row["worse"]
        for field_name, value in (("better", better), ("worse", worse)):
            if value not in known:
                raise DataFileError(f"{path}: row {k} {field_name} {value!r} is not one of the trajectories "
                                    f"{sorted(known)}")
        if better == worse:
            raise DataFileError(f"{path}: row {k} compares {better!r} with itself")
        key = frozenset((better, worse))
        if key in seen and repeats == "error":
            raise DataFileError(f"{path}: row {k} judges the pair {better}, {worse} a second time")
        seen.add(key)
        out.append((better, worse))
    return out


@dataclass(frozen=True)
class DataSet:
    """The ten reaches as codes, with scores and judgments, and where they came from.

    Attributes
    ----------
    names : tuple of str
    outcomes : dict
        ``{name: code}`` in file order.
    scores : numpy.ndarray
        One per name (wins for the judged set).
    judgments : tuple of (str, str)
        ``(better, worse)`` names; from the scores when no judgments file exists.
    database : PreferenceDatabase
        The comparisons, labelled with the names.
    source : str
    files : tuple of str
    """

    names: tuple
    outcomes: dict
    scores: np.ndarray
    judgments: tuple
    database: PreferenceDatabase
    source: str
    files: tuple


def _judgments_from_scores(names, scores) -> list[tuple[str, str]]:
    return [(names[i], names[j]) if scores[i] > scores[j] else (names[j], names[i])
            for i in range(len(names)) for j in range(i + 1, len(names)) if scores[i] != scores[j]]


def _database(outcomes: dict, judgments) -> PreferenceDatabase:
    if not judgments:
        raise DataFileError("the data give no comparison (all scores equal and no judgments file)")
    return PreferenceDatabase([outcomes[b] for b, _ in judgments], [outcomes[w] for _, w in judgments],
                              labels=list(judgments))


def _raw_listing(directory: Path):
    from cpnet_lab.reproduction import reconstruction

    scores_path = directory / reconstruction.RAW_SCORES_FILE
    rows = read_scores(scores_path)
    for k, (file, _, _) in enumerate(rows, start=1):
        if not (directory / file).is_file():
            raise DataFileError(f"{directory / file}: recording listed in {scores_path.name} row {k} not found")
    names = [n for _, n, _ in rows]
    judgments_path = directory / reconstruction.RAW_JUDGMENTS_FILE
    judgments = read_judgments(judgments_path, names) if judgments_path.is_file() else \
        _judgments_from_scores(names, [s for _, _, s in rows])
    return rows, judgments


def _resolve(source, directory, fallback: str, allowed=SOURCES, error=InputError):
    from cpnet_lab.reproduction import reconstruction

    check_source(source, allowed, error)
    if directory is not None and (isinstance(directory, bool) or not isinstance(directory, (str, Path))):
        raise error(f"directory must be a path, got {directory!r}")
    directory = Path(directory) if directory is not None else paths.raw_dir()
    if source == "auto":
        source = "raw" if (directory / reconstruction.RAW_SCORES_FILE).is_file() else fallback
    return source, directory


def load_data(source: str = "auto", directory=None, seed: int = SIMULATED_SEED, kind: str = "judgments") -> DataSet:
    """The codes, scores, judgments and database of the ten reaches from one source.

    Parameters
    ----------
    source : {"auto", "raw", "simulated", "dataset"}
        See the module docstring; ``"auto"`` falls back to ``"dataset"``.
    directory : str or pathlib.Path, optional
        Raw-data directory, default :func:`cpnet_lab.paths.raw_dir`.
    seed : int
        Base seed of ``"simulated"`` recordings.
    kind : {"judgments", "ranking"}
        For ``"dataset"``: the judged set (default) or the earlier ranking-based set.

    Returns
    -------
    DataSet

    Examples
    --------
    >>> data = load_data("dataset")
    >>> data.source, data.names[0], data.outcomes["T4"], len(data.database)
    ('dataset', 'T4', '000001111', 45)
    """
    from cpnet_lab.reproduction import reconstruction

    source, directory = _resolve(source, directory, "dataset")
    if source == "dataset":
        names, outcomes, scores, judgments = reconstruction.stored(kind)
        return DataSet(tuple(names), dict(zip(names, outcomes)), np.asarray(scores, dtype=float),
                       tuple(judgments), _database(dict(zip(names, outcomes)), judgments), source, ())
    if kind != "judgments":
        raise InputError(f"kind={kind!r} is only available with source='dataset'")
    recorded = recorded_trajectories(source, directory, seed)
    outcomes = dict(zip(recorded.names, recorded.patterns))
    if source == "raw":
        _, judgments = _raw_listing(directory)
    else:
        judgments = reconstruction.stored("judgments")[3]
    return DataSet(recorded.names, outcomes, recorded.scores, tuple(judgments), _database(outcomes, judgments),
                   source, recorded.files)


# --- The recorded trajectories ----------------------------------------------------------------------


@dataclass(frozen=True)
class RecordedSet:
    """The subject's 10 judged reaches as 11-point trajectories, and where they came from.

    Attributes
    ----------
    names : tuple of str
        Trajectory names, best first (as in :mod:`cpnet_lab.reproduction.reconstruction`).
    trajectories : numpy.ndarray, shape (K, 11, 3)
        m, relative to D0, Kinect axes (the §2.3 chain's output).
    scores : numpy.ndarray, shape (K,)
        The subject's scores (larger is better; wins of the judged set).
    ranks : numpy.ndarray of int, shape (K,)
        1 = best; equal scores share a rank (1 + number of strictly better scores).
    patterns : tuple of str
        Fig. 5 encoding of each trajectory.
    expected_patterns : tuple of str
        The patterns the data set says the recordings have.
    durations : numpy.ndarray, shape (K,)
        Duration of each detected reach segment, s.
    source : str
        ``"raw"`` (read from ``data/raw/``) or ``"simulated"`` (generated in memory).
    note : str
        One sentence on where the trajectories came from, for the notebooks to print.
    files : tuple of str
        The recordings read (raw), or the file names they stand in for (simulated).
    """

    names: tuple
    trajectories: np.ndarray
    scores: np.ndarray
    ranks: np.ndarray
    patterns: tuple
    expected_patterns: tuple
    durations: np.ndarray
    source: str
    note: str
    files: tuple

    @property
    def reach_duration(self) -> float:
        """Median duration of the recorded reaches, s (the timing of decoded paths)."""
        return float(np.median(self.durations))

    @property
    def patterns_match(self) -> bool:
        """Whether every recording encodes to the pattern the data set expects."""
        return self.patterns == self.expected_patterns

    def frame(self):
        """One row per trajectory: ``name``, ``score``, ``rank``, ``pattern``, ``expected``,
        ``duration`` (s), ``target_distance`` (m) and ``file``."""
        import pandas as pd

        return pd.DataFrame({
            "name": list(self.names),
            "score": self.scores,
            "rank": self.ranks,
            "pattern": list(self.patterns),
            "expected": list(self.expected_patterns),
            "duration": self.durations,
            "target_distance": np.linalg.norm(self.trajectories[:, -1], axis=1),
            "file": list(self.files),
        }).set_index("name")


def _ranks_from_scores(scores: np.ndarray) -> np.ndarray:
    return np.array([1 + int(np.sum(scores > s)) for s in scores], dtype=int)


def recorded_trajectories(source: str = "auto", directory=None, seed: int = SIMULATED_SEED) -> RecordedSet:
    """The 10 reaches of the data set as 11-point trajectories — from ``data/raw/`` when there.

    Parameters
    ----------
    source : {"auto", "raw", "simulated"}, optional
        ``"auto"``: ``"raw"`` if the scores file exists, else ``"simulated"``
        (recording k with seed ``seed + k``).
    directory : str or pathlib.Path, optional
        Raw-data directory, default :func:`cpnet_lab.paths.raw_dir`.
    seed : int, optional
        Base seed of the simulated recordings.

    Returns
    -------
    RecordedSet
        ``note`` says which source was used and, for ``"simulated"``, why.

    Raises
    ------
    PlanningError
        Unknown ``source`` (``"dataset"`` has no trajectories).
    DataFileError
        ``source="raw"`` and the scores file or a listed recording is missing,
        a row is malformed (:func:`read_scores`), or a recording fails the §2.3
        chain (the message names the file).

    Examples
    --------
    >>> recorded = recorded_trajectories("raw")
    >>> recorded.trajectories.shape, recorded.patterns[0], recorded.patterns_match
    ((10, 11, 3), '000001111', True)
    >>> recorded_trajectories("dataset")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.PlanningError: source must be one of ('auto', 'raw', 'simulated'), got 'dataset'
    """
    from cpnet_lab.recordings import preprocessing
    from cpnet_lab.recordings import readers as recording
    from cpnet_lab.synthetic import simulate
    from cpnet_lab.synthetic.grid import ROBUST_ACCEPTANCE
    from cpnet_lab.reproduction import reconstruction

    source, directory = _resolve(source, directory, "simulated", RECORDED_SOURCES, PlanningError)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise PlanningError(f"seed must be an integer, got {seed!r}")
    scores_path = directory / reconstruction.RAW_SCORES_FILE
    expected_by_name = {name: pattern for _, name, pattern, _ in reconstruction.raw_recordings()}
    reaches, names, scores, files = [], [], [], []
    if source == "raw":
        rows, _ = _raw_listing(directory)
        for file, name, score in rows:
            path = directory / file
            try:
                reaches.append(preprocessing.process_recording(path))
            except RecordingError as exc:
                raise DataFileError(f"{path}: the §2.3 chain failed: {exc}") from exc
            names.append(name)
            scores.append(score)
            files.append(str(path))
        note = (f"Read from {len(files)} recordings in {directory} (scores from {scores_path.name}); "
                "each filtered and resampled by the §2.3 chain.")
    else:
        for k, (file, name, pattern, score) in enumerate(reconstruction.raw_recordings()):
            simulated = simulate.simulate_reach(pattern, seed=int(seed) + k, name=name, **ROBUST_ACCEPTANCE)
            frame = recording.read_azure_document(simulated.document, source=f"{file} (simulated)")
            reaches.append(preprocessing.process_frame(frame))
            names.append(name)
            scores.append(float(score))
            files.append(file)
        note = (f"{scores_path} not found, so the {len(files)} recordings were generated in memory with "
                f"cpnet_lab.synthetic.simulate.simulate_reach (seeds {int(seed)}..{int(seed) + len(files) - 1}), the "
                "generator of scripts/make_raw_data.py, and run through the same §2.3 chain; once the "
                "files exist they are read instead.")
    trajectories = np.array([r.trajectory for r in reaches])
    score_array = np.array(scores, dtype=float)
    durations = np.array([r.segment.end_time - r.segment.start_time for r in reaches], dtype=float)
    patterns = tuple("".join(map(str, encode(t, name=n))) for t, n in zip(trajectories, names))
    expected = tuple(expected_by_name.get(n, "") for n in names)
    return RecordedSet(tuple(names), trajectories, score_array, _ranks_from_scores(score_array), patterns,
                       expected, durations, source, note, tuple(files))
