"""The one data-source loader: the ten recorded reaches, their scores and codes.

Every notebook and :func:`cpnet_lab.reproduction.reproduce_paper` read the
data through this module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cpnet_lab.recordings.encoding import encode
from cpnet_lab.errors import DataFileError, PlanningError, RecordingError
from cpnet_lab import paths

__all__ = ["RECORDED_SOURCES", "SIMULATED_SEED", "RecordedSet", "recorded_trajectories"]


# --- The recorded trajectories ----------------------------------------------------------------------

#: Sources accepted by :func:`recorded_trajectories`.
RECORDED_SOURCES = ("auto", "raw", "simulated")
#: Base seed of the in-memory recordings when ``data/raw/`` has none (recording k uses seed + k).
SIMULATED_SEED = 2100


@dataclass(frozen=True)
class RecordedSet:
    """The subject's 10 scored reaches as 11-point trajectories, and where they came from.

    Attributes
    ----------
    names : tuple of str
        Trajectory names, best first (as in :mod:`cpnet_lab.reproduction.dataset`).
    trajectories : numpy.ndarray, shape (K, 11, 3)
        m, relative to D0, Kinect axes (the §2.3 chain's output).
    scores : numpy.ndarray, shape (K,)
        The subject's comfort scores (larger is more comfortable).
    ranks : numpy.ndarray of int, shape (K,)
        1 = best; equal scores share a rank (1 + number of strictly better scores).
    patterns : tuple of str
        Fig. 5 encoding of each trajectory.
    expected_patterns : tuple of str
        The patterns :mod:`cpnet_lab.reproduction.dataset` says the recordings have.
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


def _read_scores(scores_path):
    """Rows (file, name, score) of ``learn10_scores.csv``; DataFileError naming the file and row."""
    import csv

    with scores_path.open(newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or not {"file", "name", "score"} <= set(rows[0]):
        raise DataFileError(f"{scores_path}: expected a header with columns file,name,score and at least "
                            f"one row")
    out = []
    for k, row in enumerate(rows, start=1):
        try:
            score = float(row["score"])
        except (TypeError, ValueError):
            raise DataFileError(f"{scores_path}: row {k} score {row['score']!r} is not a number") from None
        if not np.isfinite(score):
            raise DataFileError(f"{scores_path}: row {k} score {row['score']!r} is not finite")
        out.append((row["file"], row["name"], score))
    return out


def recorded_trajectories(source: str = "auto", directory=None, seed: int = SIMULATED_SEED) -> RecordedSet:
    """The 10 scored reaches of the data set as 11-point trajectories — from ``data/raw/`` when there.

    The one place that decides where the notebooks' trajectories come from:

    * ``"raw"``: ``<directory>/learn10_scores.csv`` (columns ``file,name,score``,
      see :func:`cpnet_lab.reproduction.dataset.raw_recordings`) and the recordings it
      lists, each run through the §2.3 chain
      (:func:`cpnet_lab.recordings.preprocessing.process_recording`, whose
      ``trajectory`` is :func:`~cpnet_lab.recordings.preprocessing.load_trajectory`);
    * ``"simulated"``: the same recordings generated in memory by
      :func:`cpnet_lab.recordings.simulate.simulate_reach` (the generator
      ``scripts/make_raw_data.py`` uses; recording k with seed ``seed + k``)
      and run through the same chain; nothing is written;
    * ``"auto"`` (default): ``"raw"`` if the scores file exists, else ``"simulated"``.

    Parameters
    ----------
    source : {"auto", "raw", "simulated"}, optional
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
        Unknown ``source``.
    DataFileError
        ``source="raw"`` and the scores file or a listed recording is missing,
        a score is not a number, or a recording fails the §2.3 chain (the
        message names the file).
    """
    from pathlib import Path

    from cpnet_lab.reproduction import dataset
    from cpnet_lab.recordings import preprocessing
    from cpnet_lab.recordings import readers as recording
    from cpnet_lab.recordings import simulate

    if source not in RECORDED_SOURCES:
        raise PlanningError(f"source must be one of {RECORDED_SOURCES}, got {source!r}")
    directory = Path(directory) if directory is not None else paths.raw_dir()
    scores_path = directory / dataset.RAW_SCORES_FILE
    if source == "auto":
        source = "raw" if scores_path.is_file() else "simulated"
    expected_by_name = {name: pattern for _, name, pattern, _ in dataset.raw_recordings()}
    reaches, names, scores, files = [], [], [], []
    if source == "raw":
        if not scores_path.is_file():
            raise DataFileError(f"{scores_path}: scores file not found (scripts/make_raw_data.py writes it)")
        for k, (file, name, score) in enumerate(_read_scores(scores_path), start=1):
            path = directory / file
            if not path.is_file():
                raise DataFileError(f"{path}: recording listed in {scores_path.name} row {k} not found")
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
        for k, (file, name, pattern, score) in enumerate(dataset.raw_recordings()):
            simulated = simulate.simulate_reach(pattern, seed=int(seed) + k, name=name)
            frame = recording.read_azure_document(simulated.document, source=f"{file} (simulated)")
            reaches.append(preprocessing.process_frame(frame))
            names.append(name)
            scores.append(float(score))
            files.append(file)
        note = (f"{scores_path} not found, so the {len(files)} recordings were generated in memory with "
                f"cpnet_lab.recordings.simulate.simulate_reach (seeds {int(seed)}..{int(seed) + len(files) - 1}), the "
                "generator of scripts/make_raw_data.py, and run through the same §2.3 chain; once the "
                "files exist they are read instead.")
    trajectories = np.array([r.trajectory for r in reaches])
    score_array = np.array(scores, dtype=float)
    durations = np.array([r.segment.end_time - r.segment.start_time for r in reaches], dtype=float)
    patterns = tuple("".join(map(str, encode(t, name=n))) for t, n in zip(trajectories, names))
    expected = tuple(expected_by_name.get(n, "") for n in names)
    return RecordedSet(tuple(names), trajectories, score_array, _ranks_from_scores(score_array), patterns,
                       expected, durations, source, note, tuple(files))


