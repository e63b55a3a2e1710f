"""The tidy per-frame table every reader returns, and the checks shared by the readers.

Every reader ends in :func:`finish`, which validates times and coordinates and
assembles one :class:`pandas.DataFrame` with the columns :data:`COLUMNS`:
``t`` (seconds from the first frame), ``x, y, z`` (metres, the paper's Kinect
frame) and ``tracked`` (untracked rows have NaN coordinates);
``frame.attrs["source"]`` names the file and ``attrs["units"]`` the length unit
it was read with.  Magnitudes a Kinect cannot produce
(nearer than :data:`MIN_SENSOR_DISTANCE_M` or farther than
:data:`MAX_PLAUSIBLE_M`) are refused with a hint naming the unit that would make
them plausible.
"""

from __future__ import annotations

import codecs
import io
import os
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from cpnet_lab.errors import InputError, RecordingError

__all__ = ["COLUMNS", "LENGTH_UNITS", "TIME_UNITS", "MAX_PLAUSIBLE_M", "MIN_SENSOR_DISTANCE_M",
           "shown", "check_path", "length_scale", "time_scale", "read_text", "read_csv_table", "numeric_column",
           "units_hint", "finish"]

#: Columns of every reader's DataFrame.
COLUMNS = ("t", "x", "y", "z", "tracked")
#: Length units a reader accepts, metres per unit.
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
_UNIT_WORDS = {"m": "metres", "cm": "centimetres", "mm": "millimetres"}
#: Time units a reader accepts, seconds per unit.
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "usec": 1e-6, "100ns": 1e-7}
#: A Kinect sees 0.5–8 m; a coordinate beyond this (metres) means a unit mix-up.
MAX_PLAUSIBLE_M = 12.0
#: A Kinect sees nothing nearer than this (metres); a wrist whose median distance from the sensor is
#: smaller was read in the wrong unit (or is not in camera space).
MIN_SENSOR_DISTANCE_M = 0.2
_KINECT_RANGE_M = (0.5, 8.0)


def shown(value, limit: int = 120) -> str:
    """``repr(value)`` for a message, cut to ``limit`` characters (a hostile file can hold huge values).

    Parameters
    ----------
    value : object
        The offending value.
    limit : int, optional
        Longest text kept.

    Returns
    -------
    str

    Examples
    --------
    >>> shown("7" * 500, limit=12)
    "'777777777… (502 characters)"
    """
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 2] + f"… ({len(text)} characters)"


def check_path(path, what: str = "recording") -> Path:
    """``path`` as a :class:`pathlib.Path`; anything but a str or os.PathLike is an InputError.

    Parameters
    ----------
    path : str or os.PathLike
        The file the user named.
    what : str, optional
        What the file holds, for the message.

    Returns
    -------
    pathlib.Path
    """
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)):
        raise InputError(f"the {what} path must be a str or os.PathLike naming a file, got "
                         f"{type(path).__name__} {path!r}")
    if isinstance(path, str) and not path.strip():
        raise InputError(f"the {what} path is an empty string")
    return Path(path)


def _unit(table: dict, unit, kind: str, source) -> float:
    if not isinstance(unit, str) or unit not in table:
        raise InputError(f"{source}: unknown {kind} unit {unit!r}; choose one of {tuple(table)}")
    return table[unit]


def length_scale(units, source) -> float:
    """Metres per unit of ``units`` (a key of :data:`LENGTH_UNITS`); another value is an InputError naming ``source``.

    Parameters
    ----------
    units : str
        ``"m"``, ``"cm"`` or ``"mm"``.
    source : str
        File name for the message.

    Returns
    -------
    float
    """
    return _unit(LENGTH_UNITS, units, "length", source)


def time_scale(unit, source) -> float:
    """Seconds per unit of ``unit`` (a key of :data:`TIME_UNITS`); another value is an InputError naming ``source``.

    Parameters
    ----------
    unit : str
        ``"s"``, ``"ms"``, ``"us"``, ``"usec"`` or ``"100ns"``.
    source : str
        File name for the message.

    Returns
    -------
    float
    """
    return _unit(TIME_UNITS, unit, "time", source)


def _read_checked(path) -> tuple[bytes, str]:
    """The file's bytes and its text (UTF-8, a BOM dropped), refusing missing, binary and empty files."""
    path = check_path(path)
    if path.is_dir():
        raise RecordingError(f"{path}: is a directory, not a recording file")
    if not path.is_file():
        raise RecordingError(f"{path}: no such recording file")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise RecordingError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise RecordingError(f"{path}: not UTF-8 text (byte {exc.start}: {exc.reason}); is this a "
                             "recording file?") from None
    if not text or text.isspace():
        raise RecordingError(f"{path}: the file is empty")
    return data, text


def read_text(path) -> str:
    """The whole file as text (UTF-8, a BOM dropped); a missing, binary or empty file is a RecordingError.

    Parameters
    ----------
    path : str or os.PathLike
        The recording.

    Returns
    -------
    str
    """
    return _read_checked(path)[1]


def read_csv_table(path) -> pd.DataFrame:
    """Read a CSV recording once; every parse failure is a RecordingError that names the file.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.

    Returns
    -------
    pandas.DataFrame
        The cells as pandas parses them (numbers where a column is numeric).
    """
    data, text = _read_checked(path)
    del text
    body = memoryview(data)[len(codecs.BOM_UTF8):] if data.startswith(codecs.BOM_UTF8) else data
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", pd.errors.ParserWarning)
            # index_col=False: extra cells in a row are an error, not an index column
            return pd.read_csv(io.BytesIO(body), index_col=False)
    except pd.errors.ParserWarning as exc:
        raise RecordingError(f"{path}: a row has more cells than the header has columns ({exc})") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, ValueError) as exc:
        raise RecordingError(f"{path}: not a readable CSV ({exc})") from None


def numeric_column(table: pd.DataFrame, column: str, source) -> np.ndarray:
    """A column as floats; blank cells become NaN, any other non-number is a RecordingError.

    Parameters
    ----------
    table : pandas.DataFrame
        The CSV as read, default RangeIndex (row ``k`` is line ``k + 2`` of the file).
    column : str
        Column name.
    source : str
        File name for the message.

    Returns
    -------
    numpy.ndarray of float, shape (len(table),)
    """
    cells = table[column]
    if cells.dtype.kind in "fiu":
        return cells.to_numpy(float)
    if cells.dtype.kind == "b":
        raise RecordingError(f"{source}: column {column!r} holds true/false values, not numbers")
    values = pd.to_numeric(cells, errors="coerce")
    bad = values.isna().to_numpy() & cells.notna().to_numpy()
    bad &= ~cells.astype(str).str.strip().str.lower().isin(("", "nan")).to_numpy()
    if np.any(bad):
        k = int(np.argmax(bad))
        raise RecordingError(f"{source}: row {int(table.index[k]) + 2}: column {column!r} = "
                             f"{shown(cells.iloc[k])} is not a number")
    return values.to_numpy(float)


def units_hint(distance_m: float, units: str) -> str:
    """Which length unit would put a wrist ``distance_m`` from the sensor in a Kinect's 0.5–8 m.

    Parameters
    ----------
    distance_m : float
        Typical wrist distance from the sensor as read, metres.
    units : str
        The unit it was read with (a key of :data:`LENGTH_UNITS`).

    Returns
    -------
    str
        E.g. ``"are these millimetres read as metres? Pass units='mm'"``.

    Examples
    --------
    >>> units_hint(2500.0, "m")
    "are these millimetres read as metres? Pass units='mm'"
    >>> units_hint(0.025, "cm")
    "are these metres read as centimetres? Pass units='m'"
    """
    in_file = distance_m / LENGTH_UNITS[units]
    low, high = _KINECT_RANGE_M
    for unit, scale in LENGTH_UNITS.items():
        if unit != units and low <= in_file * scale <= high:
            return f"are these {_UNIT_WORDS[unit]} read as {_UNIT_WORDS[units]}? Pass units={unit!r}"
    return f"check the units= option (one of {tuple(LENGTH_UNITS)}) and that the positions are camera-space"


def _check_times(times_s: np.ndarray, source) -> None:
    if times_s.size == 0:
        raise RecordingError(f"{source}: the recording has no frames")
    if not np.all(np.isfinite(times_s)):
        k = int(np.argmax(~np.isfinite(times_s)))
        raise RecordingError(f"{source}: timestamp of frame {k} is not a finite number "
                             f"({'blank' if np.isnan(times_s[k]) else times_s[k]})")
    steps = np.diff(times_s)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        kind = "duplicated" if steps[k] == 0 else "non-monotonic (decreasing)"
        raise RecordingError(f"{source}: {kind} timestamps at frames {k} and {k + 1} "
                             f"({times_s[k]:.6f} s, {times_s[k + 1]:.6f} s)")


def _check_magnitudes(seen: np.ndarray, source, units, sensor: str = "kinect") -> None:
    largest = float(np.max(np.abs(seen)))
    distance = float(np.median(np.sqrt(np.einsum("ij,ij->i", seen, seen))))
    if sensor == "mocap":
        if largest > MAX_PLAUSIBLE_M:
            raise RecordingError(
                f"{source}: marker coordinates up to {largest:.1f} m read as {units!r} are larger than a "
                "motion-capture volume; does the file header state the right unit? (override with units=)")
        return
    if largest > MAX_PLAUSIBLE_M:
        raise RecordingError(
            f"{source}: wrist coordinates up to {largest:.1f} m read as {units!r} are implausible "
            f"for a Kinect (0.5–8 m); {units_hint(distance, units)}")
    if distance < MIN_SENSOR_DISTANCE_M:
        raise RecordingError(
            f"{source}: the wrist is a median {distance * 100:.2g} cm from the sensor read as {units!r}, "
            f"nearer than a Kinect sees (0.5–8 m); {units_hint(distance, units)} (positions must be "
            "camera-space, not relative to the rest pose)")


def finish(times_s, positions_m, tracked, source, units, sensor: str = "kinect") -> pd.DataFrame:
    """Validate a reader's columns and assemble the tidy DataFrame.

    Parameters
    ----------
    times_s : array_like, shape (n,)
        Frame times, seconds, strictly increasing.
    positions_m : array_like, shape (n, 3)
        Wrist positions, metres, paper's Kinect frame; ignored where untracked.
    tracked : array_like of bool, shape (n,)
        Whether the wrist was tracked.
    source : str
        File name for messages and ``attrs["source"]``.
    units : str
        The unit the file was read with (for the hints).
    sensor : {"kinect", "mocap"}, optional
        ``"kinect"``: refuse magnitudes outside a Kinect's range; ``"mocap"`` (a lab frame, whose
        origin may lie anywhere near the subject): refuse only coordinates beyond
        :data:`MAX_PLAUSIBLE_M`.  Stored in ``attrs["sensor"]``.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`; ``t`` starts at 0.

    Raises
    ------
    RecordingError
        No frames, non-finite, duplicated or decreasing times, NaN/inf in a tracked
        frame, or magnitudes no Kinect produces (with a hint about units).
    """
    times_s = np.asarray(times_s, dtype=float)
    positions_m = np.array(positions_m, dtype=float).reshape(-1, 3)
    tracked = np.asarray(tracked, dtype=bool)
    if sensor not in ("kinect", "mocap"):
        raise InputError(f"{source}: sensor must be 'kinect' or 'mocap', got {sensor!r}")
    _check_times(times_s, source)
    bad = tracked & ~np.all(np.isfinite(positions_m), axis=1)
    if np.any(bad):
        k = int(np.argmax(bad))
        raise RecordingError(f"{source}: NaN or inf wrist coordinates in tracked frame {k} "
                             f"(t = {times_s[k]:.3f} s)")
    positions_m[~tracked] = np.nan
    if np.any(tracked):
        _check_magnitudes(positions_m[tracked], source, units, sensor)
    frame = pd.DataFrame({"t": times_s - times_s[0], "x": positions_m[:, 0], "y": positions_m[:, 1],
                          "z": positions_m[:, 2], "tracked": tracked})
    frame.attrs["source"] = str(source)
    frame.attrs["units"] = units
    frame.attrs["sensor"] = sensor
    return frame
