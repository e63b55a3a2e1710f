"""Vicon Nexus "Trajectories" CSV exports → the tidy frame table.

Nexus exports a trial as CSV sections; the ``Trajectories`` section is::

    Trajectories
    100                                   <- frame rate, Hz
    ,,Subject:WRIST,,,Subject:ELBOW,,,    <- one label per marker, over its X column
    Frame,Sub Frame,X,Y,Z,X,Y,Z
    ,,mm,mm,mm,mm,mm,mm                   <- units
    1,0,591.0,606.2,167.7,...
    ...

A frame where Nexus has no reconstruction for the marker has empty cells;
:func:`read_vicon_csv` makes it untracked.  A ``Devices`` section before the
trajectories is skipped; the section ends at a blank line or the end of the file.
"""

from __future__ import annotations

import csv
import io

import numpy as np
import pandas as pd

from cpnet_lab.errors import RecordingError
from cpnet_lab.recordings.mocap import (DEFAULT_FORWARD, DEFAULT_UP, choose_marker, header_units, kinect_from_lab,
                                        number_cell, text_marker_frame)
from cpnet_lab.recordings.tidy import read_text, shown

__all__ = ["read_vicon_csv"]

def read_vicon_csv(path, marker: str | None = None, up: str = DEFAULT_UP, forward: str = DEFAULT_FORWARD,
                   units: str | None = None) -> pd.DataFrame:
    """Read one marker (the wrist) of a Vicon Nexus Trajectories CSV into the paper's Kinect frame.

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV export.
    marker : str, optional
        The wrist marker (see :func:`~cpnet_lab.recordings.mocap.choose_marker`); default the one
        label ending in ``WRIST``.
    up, forward : str, optional
        Lab axes (see :func:`~cpnet_lab.recordings.mocap.kinect_from_lab`); Nexus is Z-up.
    units : {"mm", "cm", "m"}, optional
        Only for a file whose units row is blank; otherwise it must agree with it.

    Returns
    -------
    pandas.DataFrame
        ``t`` (s, from ``Frame`` and the rate), ``x, y, z`` (m, paper's Kinect frame), ``tracked``.

    Raises
    ------
    RecordingError
        No Trajectories section, a bad rate, header rows missing, a truncated last row, a cell that
        is not a number (naming the line).
    InputError
        A bad option, or a marker not in the file (the message lists the labels).

    Examples
    --------
    >>> from cpnet_lab import paths
    >>> frame = read_vicon_csv(paths.real_dir() / "pyomeca/markers.csv", forward="-x")
    >>> len(frame), frame.attrs["marker"], frame.attrs["units"]
    (580, 'Daphnee:WRIST', 'mm')
    """
    source = str(path)
    kinect_from_lab(up, forward)
    if units is not None:
        header_units(None, units, source)
    text = read_text(path)
    try:
        table = list(csv.reader(io.StringIO(text)))
    except csv.Error as exc:
        raise RecordingError(f"{source}: not a readable CSV ({exc})") from None
    starts = [k for k, row in enumerate(table) if row and row[0].strip() == "Trajectories"]
    if not starts:
        raise RecordingError(f"{source}: no 'Trajectories' section (is this a Vicon Nexus CSV export?)")
    top = starts[0]
    if len(table) < top + 5:
        raise RecordingError(f"{source}: truncated: the Trajectories section needs 4 header rows after its "
                             f"title (line {top + 1})")
    rate_cells = [cell for cell in table[top + 1] if cell.strip()]
    rate = number_cell(rate_cells[0], top + 2, "frame rate", source) if len(rate_cells) == 1 else np.nan
    if not np.isfinite(rate) or rate <= 0:
        raise RecordingError(f"{source}: line {top + 2}: the frame rate must be one positive number, got "
                             f"{shown(table[top + 1][:3])}")
    label_row, names, unit_row = table[top + 2], table[top + 3], table[top + 4]
    if len(names) < 2 or names[0].strip() != "Frame" or names[1].strip() != "Sub Frame":
        raise RecordingError(f"{source}: line {top + 4} must start with 'Frame,Sub Frame', got {shown(names[:2])}")
    labels = [(k, cell.strip()) for k, cell in enumerate(label_row) if cell.strip()]
    if not labels:
        raise RecordingError(f"{source}: line {top + 3} names no markers")
    column, label = labels[choose_marker([name for _, name in labels], marker, source)]
    if [cell.strip().upper() for cell in names[column:column + 3]] != ["X", "Y", "Z"]:
        raise RecordingError(f"{source}: line {top + 4}: marker {label!r} has no X, Y, Z columns under its label "
                             f"(columns {column + 1}–{column + 3})")
    declared = {cell.strip() for cell in unit_row[column:column + 3]}
    if len(declared) > 1:
        raise RecordingError(f"{source}: line {top + 5}: marker {label!r} has mixed units {sorted(declared)}")
    units = header_units(declared.pop() if declared else None, units, source)
    body = []
    for k in range(top + 5, len(table)):
        if not any(cell.strip() for cell in table[k]):
            break
        body.append(k)
    if not body:
        raise RecordingError(f"{source}: the recording has no frames")
    ends_cleanly = text.endswith(("\n", "\r"))
    frames, positions = np.empty(len(body)), np.full((len(body), 3), np.nan)
    for i, k in enumerate(body):
        row = table[k]
        if len(row) < column + 3:
            if i == len(body) - 1 and k == len(table) - 1 and not ends_cleanly:
                raise RecordingError(f"{source}: truncated: the last row (line {k + 1}) stops after "
                                     f"{len(row)} cells")
            row = row + [""] * (column + 3 - len(row))
        frames[i] = number_cell(row[0], k + 1, "Frame", source)
        if not np.isfinite(frames[i]) or frames[i] != int(frames[i]):
            raise RecordingError(f"{source}: line {k + 1}: Frame = {shown(row[0])} is not a frame number")
        positions[i] = [number_cell(row[column + j], k + 1, f"{label} {'XYZ'[j]}", source) for j in range(3)]
    if k == len(table) - 1 and not ends_cleanly and len(table[k]) < len(names):
        raise RecordingError(f"{source}: truncated: the last row (line {k + 1}) stops after "
                             f"{len(table[k])} of {len(names)} cells")
    return text_marker_frame((frames - frames[0]) / rate, positions, [k + 1 for k in body], label, source, units,
                             up, forward)
