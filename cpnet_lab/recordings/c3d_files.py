"""C3D motion-capture files → the tidy frame table, and synthetic reaches → C3D.

C3D (c3d.org) is the binary exchange format of optical motion-capture labs
(Vicon, Qualisys, Motion Analysis, ...).  Both directions go through the
maintained ``c3d`` package (py-c3d): :func:`read_c3d` reads one marker's
trajectory — time from ``POINT:RATE``, the unit from ``POINT:UNITS``, a frame
whose residual is negative (the C3D "invalid" flag) or NaN untracked — and maps
the lab axes into the paper's frame (:mod:`cpnet_lab.recordings.mocap`);
:func:`write_c3d` writes markers given in metres.
"""

from __future__ import annotations

import warnings

import c3d
import numpy as np
import pandas as pd

from cpnet_lab.errors import CpnetLabError, InputError, RecordingError
from cpnet_lab.recordings.mocap import (DEFAULT_FORWARD, DEFAULT_UP, choose_marker, header_units, kinect_from_lab,
                                        lab_frame, lab_markers, output_path)
from cpnet_lab.recordings.tidy import LENGTH_UNITS, check_path, shown

__all__ = ["C3D_PARAMETER_KEY", "looks_like_c3d", "read_c3d", "write_c3d"]

#: Byte 2 of every C3D file (the parameter-section key, 0x50).
C3D_PARAMETER_KEY = 0x50
_LIBRARY_ERRORS = (ValueError, TypeError, KeyError, IndexError, AttributeError, OverflowError, EOFError,
                   MemoryError, UnicodeDecodeError, __import__("struct").error)


def looks_like_c3d(path) -> bool:
    """Whether the file starts like a C3D file (byte 2 is the parameter key 0x50).

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    bool

    Examples
    --------
    >>> from cpnet_lab import paths
    >>> looks_like_c3d(paths.real_dir() / "pyomeca/markers_analogs.c3d")
    True
    >>> looks_like_c3d(paths.real_dir() / "pyomeca/markers.csv")
    False
    """
    try:
        with open(check_path(path), "rb") as handle:
            head = handle.read(2)
    except OSError:
        return False
    return len(head) == 2 and head[1] == C3D_PARAMETER_KEY


def _string(reader, key) -> str | None:
    try:
        parameter = reader.get(key)
        return None if parameter is None else str(parameter.string_value).strip()
    except _LIBRARY_ERRORS:
        return None


def read_c3d(path, marker: str | None = None, up: str = DEFAULT_UP, forward: str = DEFAULT_FORWARD,
             units: str | None = None) -> pd.DataFrame:
    """Read one marker (the wrist) of a C3D file into the paper's Kinect frame.

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.c3d`` file.
    marker : str, optional
        The wrist marker's label (see :func:`~cpnet_lab.recordings.mocap.choose_marker`); default
        the one label ending in ``WRIST``.
    up, forward : str, optional
        The lab's vertical and the subject's forward (reach direction) as signed lab axes
        (``"+z"``, ``"-y"``, ...; see :func:`~cpnet_lab.recordings.mocap.kinect_from_lab`).
    units : {"mm", "cm", "m"}, optional
        Only for a file whose ``POINT:UNITS`` is missing; otherwise it must agree with it.

    Returns
    -------
    pandas.DataFrame
        ``t`` (s from the first frame), ``x, y, z`` (m, paper's Kinect frame), ``tracked``.

    Raises
    ------
    RecordingError
        A missing, unreadable or truncated file (fewer frames than its header states), a frame
        rate that is not positive, or no length unit.  Anything else the ``c3d`` library warns about (e.g. bytes left
        after the last frame) is passed on as a UserWarning naming the file.
    InputError
        A bad option, or a marker not in the file (the message lists the labels).

    Examples
    --------
    >>> from cpnet_lab import paths
    >>> frame = read_c3d(paths.real_dir() / "pyomeca/markers_analogs.c3d", up="+z", forward="-x")
    >>> len(frame), float(frame["t"].iloc[-1]), bool(frame["tracked"].all())
    (580, 5.79, True)
    """
    path = check_path(path)
    source = str(path)
    kinect_from_lab(up, forward)                    # option errors before any I/O
    if units is not None and units not in LENGTH_UNITS:
        header_units(None, units, source)
    if path.is_dir():
        raise RecordingError(f"{path}: is a directory, not a recording file")
    if not path.is_file():
        raise RecordingError(f"{path}: no such recording file")
    if not looks_like_c3d(path):
        raise RecordingError(f"{path}: not a C3D file (byte 2 is not the C3D parameter key 0x50)")
    try:
        with open(path, "rb") as handle, warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            reader = c3d.Reader(handle)
            labels = list(reader.point_labels)
            rate = float(reader.point_rate)
            expected = int(reader.frame_count)
            first = int(reader.first_frame)
            declared = _string(reader, "POINT:UNITS")
            index = choose_marker(labels, marker, source) if labels else None
            if index is None:
                raise RecordingError(f"{path}: the file has no marker labels (POINT:LABELS)")
            if index >= int(reader.point_used):
                raise RecordingError(f"{path}: marker {labels[index]!r} is label {index + 1} but the file "
                                     f"holds only {int(reader.point_used)} points per frame")
            numbers, points = [], []
            for number, frame_points, _ in reader.read_frames(copy=False):
                numbers.append(number)
                points.append(np.array(frame_points[index, :4], dtype=float))
    except CpnetLabError:
        raise
    except OSError as exc:
        raise RecordingError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    except _LIBRARY_ERRORS as exc:
        raise RecordingError(f"{path}: not a readable C3D file, truncated or corrupt "
                             f"({type(exc).__name__}: {shown(str(exc))})") from None
    units = header_units(declared, units, source)
    if not np.isfinite(rate) or rate <= 0:
        raise RecordingError(f"{path}: POINT:RATE = {rate} is not a positive frame rate")
    eof = [w for w in caught if "end of file" in str(w.message).lower()]
    for other in caught:
        if other not in eof and "no analog data" not in str(other.message).lower():
            warnings.warn(f"{path}: the c3d library reports: {' '.join(str(other.message).split())}",
                          UserWarning, stacklevel=2)
    if len(numbers) < expected or eof:
        raise RecordingError(f"{path}: truncated: the header states {expected} frames, the file holds "
                             f"{len(numbers)} complete ones")
    if not numbers:
        raise RecordingError(f"{path}: the recording has no frames")
    data = np.array(points).reshape(-1, 4)
    valid = (data[:, 3] >= 0) & np.all(np.isfinite(data[:, :3]), axis=1)
    times = (np.asarray(numbers, dtype=float) - first) / rate
    frame = lab_frame(times, data[:, :3], valid, source, units, up, forward)
    frame.attrs["marker"] = labels[index].strip()
    return frame


def write_c3d(path, markers, rate_hz: float, units: str = "mm", overwrite: bool = False):
    """Write markers (metres, lab frame) as a C3D file with the ``c3d`` package.

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.c3d`` file to write; an existing file is refused unless ``overwrite``.
    markers : mapping of str to array_like, shape (n, 3)
        Label → positions in metres in the lab frame; a NaN row is an unseen frame (residual −1).
    rate_hz : float
        Frame rate, frames per second.
    units : {"mm", "m"}, optional
        ``POINT:UNITS`` of the file (points are stored as 32-bit floats in that unit).
    overwrite : bool, optional
        Replace an existing file.

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import tempfile, numpy as np
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     wrist = np.column_stack([np.linspace(0.2, 0.5, 50), np.zeros(50), np.full(50, 0.9)])
    ...     path = write_c3d(Path(tmp) / "reach.c3d", {"S:WRIST": wrist}, rate_hz=100)
    ...     frame = read_c3d(path)
    >>> len(frame), frame[["x", "y", "z"]].iloc[-1].round(3).tolist()
    (50, [0.0, 0.9, -0.5])
    """
    path = output_path(path, overwrite, (".c3d",))
    labels, positions, rate_hz = lab_markers(markers, rate_hz, path)
    if units not in ("mm", "m"):
        raise InputError(f"{path}: units must be 'mm' or 'm', got {shown(units)}")
    values = positions / LENGTH_UNITS[units]
    if np.nanmax(np.abs(values)) > np.finfo(np.float32).max / 2:
        raise InputError(f"{path}: positions too large for 32-bit floats")
    writer = c3d.Writer(point_rate=rate_hz, analog_rate=0.0, point_units=units)
    writer.set_point_labels(labels)
    empty = np.zeros((0, 0), dtype=np.float32)
    for frame in values:
        points = np.zeros((len(labels), 5), dtype=np.float32)
        seen = np.all(np.isfinite(frame), axis=1)
        points[seen, :3] = frame[seen]
        points[~seen, 3] = -1.0
        writer.add_frames([(points, empty)])
    with open(path, "wb") as handle, warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="No analog data found")
        writer.write(handle)
    return path
