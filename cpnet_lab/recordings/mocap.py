"""What the optical motion-capture readers share: lab axes, the wrist marker, header units, output files.

A motion-capture lab (Vicon, Qualisys, OptiTrack, ...) reports markers in its
own lab frame, whose axes depend on how the lab was calibrated.  The readers
(:mod:`~cpnet_lab.recordings.c3d_files`, :mod:`~cpnet_lab.recordings.trc`,
:mod:`~cpnet_lab.recordings.vicon_csv`) take two signed axis names,
``up`` (default ``"+z"``) and ``forward`` (default ``"+x"``, the subject's
forward = the reach direction), and map the lab frame into the paper's Kinect
frame *as seen by a sensor the subject faces* (:func:`kinect_from_lab`), so that
:data:`~cpnet_lab.recordings.readers.ARM_FROM_KINECT` turns it back into the
subject's shoulder frame (x forward, y left, z up).  ``left`` follows by
right-handedness: left = up × forward.

The wrist marker is chosen by :func:`choose_marker`; the length unit comes from
the file's header (:func:`header_units`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError, RecordingError
from cpnet_lab.recordings.tidy import LENGTH_UNITS, check_path, finish, shown

__all__ = ["AXES", "DEFAULT_UP", "DEFAULT_FORWARD", "VICON_SECTIONS", "text_format", "parse_axis",
           "kinect_from_lab", "choose_marker",
           "header_units", "lab_frame", "text_marker_frame", "output_path", "lab_markers", "ERRATA"]

#: Axis names of a lab frame.
AXES = ("x", "y", "z")
#: Default lab "up" (Vicon, Qualisys and most C3D files are Z-up).
DEFAULT_UP = "+z"
#: Default subject forward (= the reach direction) in the lab frame.
DEFAULT_FORWARD = "+x"
_UNIT_NAMES = {"mm": "mm", "millimeters": "mm", "millimetres": "mm", "cm": "cm", "centimeters": "cm",
               "centimetres": "cm", "m": "m", "meters": "m", "metres": "m"}


#: First cells of the section lines of a Vicon Nexus CSV export.
VICON_SECTIONS = ("Trajectories", "Devices", "Model Outputs", "Joints", "Segments")


def text_format(first_line: str) -> str | None:
    """Which text motion-capture export a file's first line opens, if any.

    Parameters
    ----------
    first_line : str

    Returns
    -------
    {"trc", "vicon_csv"} or None
        ``"trc"`` for an OpenSim TRC header (``PathFileType``), ``"vicon_csv"``
        for a Nexus CSV section line (``Trajectories``, ``Devices``, ...).

    Examples
    --------
    >>> [text_format(line) for line in ("PathFileType\t4\t(X/Y/Z)\treach.trc", "Trajectories,,,,", "t,x,y,z")]
    ['trc', 'vicon_csv', None]
    """
    line = first_line.lstrip("\ufeff")
    if line.strip().lower().startswith("pathfiletype"):
        return "trc"
    if line.split(",", 1)[0].strip() in VICON_SECTIONS:
        return "vicon_csv"
    return None


def parse_axis(spec, option: str) -> np.ndarray:
    """A signed axis name (``"+z"``, ``"-y"``, ``"x"``) as a unit vector of the lab frame.

    Parameters
    ----------
    spec : str
        ``[+|-]`` then ``x``, ``y`` or ``z`` (case-insensitive; no sign means ``+``).
    option : str
        The option's name for the message (``"up"`` or ``"forward"``).

    Returns
    -------
    numpy.ndarray, shape (3,)

    Raises
    ------
    InputError
        Anything else, naming the option.

    Examples
    --------
    >>> parse_axis("-Y", "forward").tolist()
    [0.0, -1.0, 0.0]
    >>> parse_axis("up", "up")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: up='up' is not a signed lab axis; use one of '+x', '-x', '+y', '-y', '+z', '-z'
    """
    text = spec.strip().lower() if isinstance(spec, str) else None
    if text and text[0] in "+-":
        sign, name = (1.0 if text[0] == "+" else -1.0), text[1:].strip()
    else:
        sign, name = 1.0, text
    if name not in AXES:
        choices = ", ".join(f"'{s}{a}'" for a in AXES for s in "+-")
        raise InputError(f"{option}={shown(spec)} is not a signed lab axis; use one of {choices}")
    vector = np.zeros(3)
    vector[AXES.index(name)] = sign
    return vector


def kinect_from_lab(up=DEFAULT_UP, forward=DEFAULT_FORWARD) -> np.ndarray:
    """Rotation from a lab frame to the paper's Kinect frame of a sensor the subject faces.

    Kinect X (left as seen from the sensor) = the subject's right = −left, Kinect Y = up, Kinect Z
    (the way the camera looks) = −forward, with left = up × forward.  ``p_kinect = R @ p_lab``.

    Parameters
    ----------
    up, forward : str
        Signed lab axes (see :func:`parse_axis`): the lab's vertical and the subject's forward.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        A proper rotation (determinant +1).

    Raises
    ------
    InputError
        An unknown axis name, or ``up`` and ``forward`` on the same axis (naming both options).

    Examples
    --------
    >>> kinect_from_lab("+z", "+x").astype(int).tolist()
    [[0, -1, 0], [0, 0, 1], [-1, 0, 0]]
    >>> from cpnet_lab.recordings.readers import ARM_FROM_KINECT
    >>> (ARM_FROM_KINECT @ kinect_from_lab("+y", "-z")).astype(int).tolist()   # forward, left, up
    [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]
    >>> kinect_from_lab("+z", "-z")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: up='+z' and forward='-z' name the same lab axis; forward must be horizontal
    """
    u, f = parse_axis(up, "up"), parse_axis(forward, "forward")
    if abs(float(u @ f)) > 0:
        raise InputError(f"up={shown(up)} and forward={shown(forward)} name the same lab axis; "
                         "forward must be horizontal")
    left = np.cross(u, f)
    return np.vstack([-left, u, -f])


def _base_name(label: str) -> str:
    return label.rsplit(":", 1)[-1].strip()


def choose_marker(labels, marker, source) -> int:
    """Index of the wrist marker among ``labels``.

    Parameters
    ----------
    labels : sequence of str
        The file's marker labels (``"Subject:NAME"`` or ``"NAME"``).
    marker : str or None
        The label, exact or without its ``Subject:`` prefix (case-insensitive when that is
        unambiguous).  ``None``: the one label whose name (after any ``Subject:`` prefix) ends in
        ``WRIST``, case-insensitive.
    source : str
        File name for messages.

    Returns
    -------
    int

    Raises
    ------
    InputError
        ``marker`` not a str, not in the file, or ambiguous; or, without ``marker``, no label or
        several ending in ``WRIST``.  The message lists the labels found.

    Examples
    --------
    >>> choose_marker(["S:ELBOW", "S:R_WRIST", "S:INDEX"], None, "trial.c3d")
    1
    >>> choose_marker(["S:LWRIST", "S:RWRIST"], "rwrist", "trial.c3d")
    1
    >>> choose_marker(["S:LWRIST", "S:RWRIST"], None, "trial.c3d")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: trial.c3d: 2 markers end in 'WRIST' (['S:LWRIST', 'S:RWRIST']); pass marker= to choose one; labels in the file: ['S:LWRIST', 'S:RWRIST']
    """
    labels = [str(label).strip() for label in labels]
    listing = shown(labels, 2000)
    if marker is None:
        hits = [k for k, label in enumerate(labels) if _base_name(label).upper().endswith("WRIST")]
        if len(hits) == 1:
            return hits[0]
        what = "no marker ends" if not hits else f"{len(hits)} markers end"
        found = "" if not hits else f" ({[labels[k] for k in hits]})"
        raise InputError(f"{source}: {what} in 'WRIST'{found}; pass marker= to choose one; labels in the "
                         f"file: {listing}")
    if not isinstance(marker, str) or not marker.strip():
        raise InputError(f"{source}: marker must be a marker label (str), got {shown(marker)}")
    wanted = marker.strip()
    for match in (lambda label: label == wanted, lambda label: label.lower() == wanted.lower(),
                  lambda label: _base_name(label) == wanted,
                  lambda label: _base_name(label).lower() == wanted.lower()):
        hits = [k for k, label in enumerate(labels) if match(label)]
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            raise InputError(f"{source}: marker={wanted!r} matches {[labels[k] for k in hits]}; give the "
                             "full 'Subject:NAME' label")
    raise InputError(f"{source}: no marker {wanted!r} in the file; labels in the file: {listing}")


def header_units(declared, units, source) -> str:
    """The length unit to read with: the file header's, checked against an explicit ``units=``.

    Parameters
    ----------
    declared : str or None
        The unit the header states (``"mm"``, ``"m"``, ``"millimeters"``, ...), None if it states none.
    units : str or None
        The reader's ``units=`` option: None to take the header's; a key of
        :data:`~cpnet_lab.recordings.tidy.LENGTH_UNITS` for files that state none.
    source : str
        File name for messages.

    Returns
    -------
    str
        ``"m"``, ``"cm"`` or ``"mm"``.

    Raises
    ------
    InputError
        ``units`` unknown, or different from what the header states.
    RecordingError
        The header states a unit that is not a length unit, or none and ``units`` is None.

    Examples
    --------
    >>> header_units("mm  ", None, "trial.c3d"), header_units(None, "m", "trial.trc")
    ('mm', 'm')
    """
    if units is not None and (not isinstance(units, str) or units not in LENGTH_UNITS):
        raise InputError(f"{source}: unknown length unit units={shown(units)}; choose one of "
                         f"{tuple(LENGTH_UNITS)} or None (the file header's)")
    if declared is None or not str(declared).strip():
        if units is None:
            raise RecordingError(f"{source}: the header states no length unit; pass units= (one of "
                                 f"{tuple(LENGTH_UNITS)})")
        return units
    name = _UNIT_NAMES.get(str(declared).strip().lower())
    if name is None:
        raise RecordingError(f"{source}: the header's unit {shown(declared)} is not a length unit "
                             f"(expected one of {tuple(LENGTH_UNITS)})")
    if units is not None and units != name:
        raise InputError(f"{source}: units={units!r} disagrees with the header's unit {declared.strip()!r}")
    return name


def number_cell(cell: str, line_no: int, column: str, source) -> float:
    """One coordinate cell of a text motion-capture export: a float, NaN for an empty or ``nan`` cell.

    Parameters
    ----------
    cell : str
        The cell's text (surrounding white space ignored).
    line_no : int
        Its line in the file (1-based), for the message.
    column : str
        Its column (marker and axis), for the message.
    source : str
        The file, for the message.

    Returns
    -------
    float
        The value; NaN marks an unseen frame.

    Raises
    ------
    RecordingError
        Not a number, or infinite (the message names the file, line and column).

    Examples
    --------
    >>> number_cell(" 12.5", 7, "WRIST X", "trial.trc"), number_cell("", 7, "WRIST Y", "trial.trc")
    (12.5, nan)
    """
    cell = cell.strip()
    if cell == "" or cell.lower() == "nan":
        return np.nan
    try:
        value = float(cell)
    except ValueError:
        raise RecordingError(f"{source}: line {line_no}: {column} = {shown(cell)} is not a number") from None
    if np.isinf(value):
        raise RecordingError(f"{source}: line {line_no}: {column} = {shown(cell)} is not finite")
    return value


def lab_frame(times_s, positions, valid, source, units, up=DEFAULT_UP, forward=DEFAULT_FORWARD):
    """Finish a lab reader: lab positions in file units → the tidy frame in the paper's Kinect frame.

    Parameters
    ----------
    times_s : array_like, shape (n,)
        Frame times, seconds.
    positions : array_like, shape (n, 3)
        The marker in the lab frame, in ``units``.
    valid : array_like of bool, shape (n,)
        Frames where the marker was seen (NaN coordinates there are an error).
    source : str
        File name.
    units : str
        A key of :data:`~cpnet_lab.recordings.tidy.LENGTH_UNITS`.
    up, forward : str
        Lab axes (see :func:`kinect_from_lab`).

    Returns
    -------
    pandas.DataFrame
        ``t, x, y, z, tracked``; ``attrs`` also hold ``"sensor": "mocap"``, ``"up"`` and ``"forward"``.
    """
    rotation = kinect_from_lab(up, forward)
    metres = np.asarray(positions, dtype=float).reshape(-1, 3) * LENGTH_UNITS[units]
    frame = finish(times_s, metres @ rotation.T, valid, source, units, sensor="mocap")
    frame.attrs.update(up=up, forward=forward)
    return frame


def text_marker_frame(times_s, positions, line_numbers, label, source, units, up=DEFAULT_UP,
                      forward=DEFAULT_FORWARD):
    """Finish a text reader (TRC, Vicon CSV): one marker's cells → the tidy frame, with its label.

    A frame is seen (three numbers) or unseen (three empty cells); some of X, Y, Z
    empty is an error naming the line.

    Parameters
    ----------
    times_s : array_like, shape (n,)
        Frame times, seconds.
    positions : array_like, shape (n, 3)
        The marker in the lab frame, in ``units``; NaN where a cell was empty.
    line_numbers : sequence of int, length n
        The file line of each frame (1-based), for messages.
    label : str
        The marker's label, kept in ``attrs["marker"]``.
    source, units, up, forward
        As :func:`lab_frame`.

    Returns
    -------
    pandas.DataFrame
        As :func:`lab_frame`.

    Examples
    --------
    >>> xyz = np.array([[1.0, 2.0, 3.0], [np.nan, np.nan, np.nan]])
    >>> frame = text_marker_frame([0.0, 0.01], xyz, [6, 7], "WRIST", "a.trc", "m")
    >>> frame["tracked"].tolist(), frame.attrs["marker"]
    ([True, False], 'WRIST')
    >>> xyz[1, 0] = 1.0
    >>> text_marker_frame([0.0, 0.01], xyz, [6, 7], "WRIST", "a.trc", "m")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.RecordingError: a.trc: line 7: marker 'WRIST' has some of X, Y, Z empty; a frame is either seen (three numbers) or unseen (three empty cells)
    """
    seen = np.isfinite(np.asarray(positions, dtype=float))
    partial = seen.any(axis=1) & ~seen.all(axis=1)
    if np.any(partial):
        raise RecordingError(f"{source}: line {line_numbers[int(np.argmax(partial))]}: marker {label!r} has some "
                             "of X, Y, Z empty; a frame is either seen (three numbers) or unseen (three empty cells)")
    frame = lab_frame(times_s, positions, seen.all(axis=1), source, units, up, forward)
    frame.attrs["marker"] = label
    return frame


def output_path(path, overwrite, suffixes) -> Path:
    """A writer's target: refuses an existing file unless ``overwrite``, and a wrong suffix.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    overwrite : bool
        Replace an existing file.
    suffixes : tuple of str
        Allowed suffixes, lower case with the dot.

    Returns
    -------
    pathlib.Path
    """
    path = check_path(path, "output")
    if not isinstance(overwrite, bool):
        raise InputError(f"{path}: overwrite must be True or False, got {shown(overwrite)}")
    if path.suffix.lower() not in suffixes:
        raise InputError(f"{path}: the file name must end in {' or '.join(suffixes)}")
    if path.exists() and not overwrite:
        raise InputError(f"{path}: exists; pass overwrite=True to replace it")
    if not path.parent.is_dir():
        raise InputError(f"{path}: the folder {path.parent} does not exist")
    return path


def lab_markers(markers, rate_hz, source) -> tuple[list, np.ndarray, float]:
    """Check a writer's markers: labels, one (n, 3) array of metres per label (NaN rows = unseen).

    Parameters
    ----------
    markers : mapping of str to array_like, shape (n, 3)
        Label → positions, metres, lab frame.
    rate_hz : float
        Frame rate, > 0.
    source : str or os.PathLike
        The output file, for messages.

    Returns
    -------
    labels : list of str
    positions : numpy.ndarray, shape (n, n_markers, 3)
    rate_hz : float
    """
    if not hasattr(markers, "items") or not markers:
        raise InputError(f"{source}: markers must be a non-empty mapping label → (n, 3) positions in metres")
    labels = list(markers)
    if not all(isinstance(label, str) and label.strip() and label == label.strip() and "\t" not in label
               and "," not in label for label in labels):
        raise InputError(f"{source}: marker labels must be non-blank strings without tabs, commas or "
                         f"surrounding spaces, got {shown(labels)}")
    arrays = []
    for label in labels:
        try:
            array = np.asarray(markers[label], dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{source}: marker {label!r}: positions are not numbers") from None
        if array.ndim != 2 or array.shape[1] != 3 or len(array) == 0:
            raise InputError(f"{source}: marker {label!r}: positions must have shape (n, 3), got {array.shape}")
        if np.any(np.isinf(array)) or np.any(np.isnan(array).any(axis=1) & ~np.isnan(array).all(axis=1)):
            raise InputError(f"{source}: marker {label!r}: a frame is either all NaN (unseen) or finite")
        arrays.append(array)
    if len({len(a) for a in arrays}) != 1:
        raise InputError(f"{source}: every marker needs the same number of frames, got "
                         f"{[len(a) for a in arrays]}")
    if isinstance(rate_hz, bool) or not isinstance(rate_hz, (int, float, np.integer, np.floating)) or \
            not np.isfinite(rate_hz) or rate_hz <= 0:
        raise InputError(f"{source}: rate_hz must be a positive number of frames per second, got {shown(rate_hz)}")
    return labels, np.stack(arrays, axis=1), float(rate_hz)


# --- errata --------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="recording-lab-axes",
        where="§2.3, Kinect coordinate system; Fig. 7 and the robot replay",
        kind="interpretation",
        paper="Recordings are Kinect camera-space positions of a subject facing the sensor.",
        ours=f"Optical motion-capture files (C3D, TRC, Vicon CSV) are in a lab frame. The user names "
             f"the lab's up and the subject's forward (the reach direction) as signed axes (defaults "
             f"up={DEFAULT_UP!r}, forward={DEFAULT_FORWARD!r}); left = up × forward. The lab frame is "
             "mapped into the Kinect frame of a sensor the subject faces: Kinect X = −left, Y = up, "
             "Z = −forward, so ARM_FROM_KINECT gives the subject's shoulder frame. Kinect formats keep "
             "their own frame and refuse up=/forward=/marker=.",
        why="The rest of the chain (eq. 3–6, the encoding, Fig. 7, the robot replay) assumes the "
            "paper's frame; the encoding only uses distances, so the choice of axes changes the "
            "figures' orientation, not the codes. The mapping is a proper rotation.",
    ),
    Erratum(
        key="recording-wrist-marker",
        where="§2.3, 'the coordinate of right hand'",
        kind="interpretation",
        paper="The Kinect's wrist joint is tracked.",
        ours="In a marker file the wrist is the marker named by marker=, or else the one label whose "
             "name (after any 'Subject:' prefix) ends in WRIST; none or several is an error listing "
             "the labels. A frame where the marker is unseen (C3D residual < 0, empty or NaN cells) "
             "is untracked and dropped as in Algorithm 1.",
        why="Marker sets name the wrist differently (WRIST, RWRIST, R_WRIST, RWRA/RWRB); guessing "
            "among several would silently follow the wrong hand.",
    ),
)
