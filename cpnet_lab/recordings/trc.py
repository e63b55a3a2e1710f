"""OpenSim TRC marker files → the tidy frame table, and markers → TRC.

A TRC file (the marker format of OpenSim and of Motion Analysis) is
tab-separated text::

    PathFileType  4  (X/Y/Z)  reach.trc
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
    100  100  150  1  mm  100  1  150
    Frame#  Time  WRIST
                  X1  Y1  Z1
    <blank line>
    1  0.000  591.0  606.2  167.7
    ...

:func:`read_trc` reads one marker (times from the ``Time`` column, the unit from
``Units``, empty or NaN cells untracked) and checks the header against the rows
(``NumFrames``, ``NumMarkers``); :func:`write_trc` writes markers given in metres.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from cpnet_lab.errors import InputError, RecordingError
from cpnet_lab.recordings.mocap import (DEFAULT_FORWARD, DEFAULT_UP, choose_marker, header_units, kinect_from_lab,
                                        lab_markers, number_cell, output_path, text_format,
                                        text_marker_frame)
from cpnet_lab.recordings.tidy import LENGTH_UNITS, read_text, shown

__all__ = ["TRC_HEADER_KEYS", "read_trc", "write_trc"]

#: Keys of a TRC file's second line, in order.
TRC_HEADER_KEYS = ("DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units", "OrigDataRate",
                   "OrigDataStartFrame", "OrigNumFrames")


def _cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.rstrip("\r\n").split("\t")]


def _count(header: dict, key: str, source) -> int:
    text = header.get(key)
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise RecordingError(f"{source}: TRC header {key} = {shown(text)} is not a number") from None
    if not np.isfinite(value) or value < 0 or value != int(value):
        raise RecordingError(f"{source}: TRC header {key} = {shown(text)} is not a count")
    return int(value)


def read_trc(path, marker: str | None = None, up: str = DEFAULT_UP, forward: str = DEFAULT_FORWARD,
             units: str | None = None) -> pd.DataFrame:
    """Read one marker (the wrist) of a TRC file into the paper's Kinect frame.

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.trc`` file.
    marker : str, optional
        The wrist marker (see :func:`~cpnet_lab.recordings.mocap.choose_marker`); default the one
        label ending in ``WRIST``.
    up, forward : str, optional
        Lab axes (see :func:`~cpnet_lab.recordings.mocap.kinect_from_lab`).
    units : {"mm", "cm", "m"}, optional
        Only for a file whose ``Units`` is blank; otherwise it must agree with it.

    Returns
    -------
    pandas.DataFrame
        ``t, x, y, z, tracked`` (s, m, paper's Kinect frame).

    Raises
    ------
    RecordingError
        Not a TRC file, a header that disagrees with the rows (``NumFrames``, ``NumMarkers``), a
        truncated last row, a cell that is not a number (naming the line).
    InputError
        A bad option, or a marker not in the file (the message lists the labels).

    Examples
    --------
    >>> import tempfile, numpy as np
    >>> from pathlib import Path
    >>> wrist = np.column_stack([np.linspace(0.2, 0.5, 40), np.zeros(40), np.full(40, 0.9)])
    >>> wrist[5] = np.nan                                    # one unseen frame
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     frame = read_trc(write_trc(Path(tmp) / "reach.trc", {"WRIST": wrist}, rate_hz=100))
    >>> len(frame), int((~frame["tracked"]).sum()), float(frame["t"].iloc[-1])
    (40, 1, 0.39)
    """
    source = str(path)
    kinect_from_lab(up, forward)
    if units is not None:
        header_units(None, units, source)
    text = read_text(path)
    lines = text.splitlines()
    if not lines or text_format(lines[0]) != "trc":
        raise RecordingError(f"{source}: not a TRC file (the first line does not start with PathFileType)")
    if len(lines) < 5:
        raise RecordingError(f"{source}: truncated: a TRC file has 5 header lines, this one has {len(lines)}")
    keys, values = _cells(lines[1]), _cells(lines[2])
    header = dict(zip(keys, values))
    missing = [key for key in ("DataRate", "NumFrames", "NumMarkers", "Units") if key not in header]
    if missing:
        raise RecordingError(f"{source}: TRC header line 2 lacks {missing}; found {shown(keys)}")
    n_frames, n_markers = _count(header, "NumFrames", source), _count(header, "NumMarkers", source)
    names = _cells(lines[3])
    if len(names) < 2 or names[0].lower() != "frame#" or names[1].lower() != "time":
        raise RecordingError(f"{source}: line 4 must start with 'Frame#' and 'Time', got {shown(names[:2])}")
    named = [(k, name) for k, name in enumerate(names[2:]) if name]
    labels = [name for _, name in named]
    if len(labels) != n_markers or any(k % 3 for k, _ in named):
        raise RecordingError(f"{source}: the header states NumMarkers = {n_markers} but line 4 names "
                             f"{len(labels)} markers ({shown(labels, 300)}) at every third column")
    declared = header.get("Units")
    units = header_units(declared if declared else None, units, source)
    index = choose_marker(labels, marker, source)
    start = 5
    while start < len(lines) and not lines[start].strip():
        start += 1
    rows = [(k + 1, line) for k, line in enumerate(lines[start:], start) if line.strip()]
    if len(rows) != n_frames:
        raise RecordingError(f"{source}: the header states NumFrames = {n_frames} but the file holds "
                             f"{len(rows)} data rows" + (" (truncated?)" if len(rows) < n_frames else ""))
    width = 2 + 3 * n_markers
    ends_cleanly = text.endswith(("\n", "\r"))
    times, positions = np.empty(n_frames), np.full((n_frames, 3), np.nan)
    for k, (line_no, line) in enumerate(rows):
        cells = _cells(line)
        while len(cells) > width and cells[-1] == "":      # trailing tabs, as some exporters write
            cells.pop()
        if len(cells) > width:
            raise RecordingError(f"{source}: line {line_no} has {len(cells)} cells, more than the "
                                 f"{width} the header implies")
        if len(cells) < width and k == n_frames - 1 and not ends_cleanly:
            raise RecordingError(f"{source}: truncated: the last row (line {line_no}) stops after "
                                 f"{len(cells)} of {width} cells")
        cells += [""] * (width - len(cells))
        times[k] = number_cell(cells[1], line_no, "Time", source)
        if np.isnan(times[k]):
            raise RecordingError(f"{source}: line {line_no}: the Time cell is empty")
        positions[k] = [number_cell(cells[2 + 3 * index + j], line_no, f"{labels[index]} {'XYZ'[j]}", source)
                        for j in range(3)]
    return text_marker_frame(times, positions, [row[0] for row in rows], labels[index], source, units, up,
                             forward)


def _cell(value: float) -> str:
    return "" if np.isnan(value) else f"{value:.6f}"


def write_trc(path, markers, rate_hz: float, units: str = "mm", overwrite: bool = False):
    """Write markers (metres, lab frame) as an OpenSim TRC file.

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.trc`` file to write; an existing file is refused unless ``overwrite``.
    markers : mapping of str to array_like, shape (n, 3)
        Label → positions in metres in the lab frame; a NaN row is written as empty cells.
    rate_hz : float
        Frame rate, frames per second (``Time`` = frame index / rate).
    units : {"mm", "m"}, optional
        ``Units`` of the file; coordinates are written with 6 decimals in that unit.
    overwrite : bool, optional
        Replace an existing file.

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import tempfile, numpy as np
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = write_trc(Path(tmp) / "reach.trc", {"WRIST": np.zeros((3, 3)) + 0.5}, rate_hz=50)
    ...     print(path.read_text().splitlines()[2])
    50	50	3	1	mm	50	1	3
    """
    path = output_path(path, overwrite, (".trc",))
    labels, positions, rate_hz = lab_markers(markers, rate_hz, path)
    if units not in ("mm", "m"):
        raise InputError(f"{path}: units must be 'mm' or 'm', got {shown(units)}")
    values = positions / LENGTH_UNITS[units]
    n = len(values)
    rate = f"{rate_hz:g}"
    lines = ["\t".join(["PathFileType", "4", "(X/Y/Z)", path.name]),
             "\t".join(TRC_HEADER_KEYS),
             "\t".join([rate, rate, str(n), str(len(labels)), units, rate, "1", str(n)]),
             "\t".join(["Frame#", "Time"] + [cell for label in labels for cell in (label, "", "")]),
             "\t".join(["", ""] + [f"{axis}{k + 1}" for k in range(len(labels)) for axis in "XYZ"]),
             ""]
    for k, frame in enumerate(values):
        lines.append("\t".join([str(k + 1), f"{k / rate_hz:.6f}"] + [_cell(v) for v in frame.ravel()]))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
