"""Reading wrist recordings: one call for every format, and the camera-frame conventions (§2.3).

Readers return one tidy :class:`pandas.DataFrame` per recording, one row per
frame, with columns

* ``t`` — time in seconds from the first frame;
* ``x``, ``y``, ``z`` — the wrist in metres, in the Kinect camera frame of the
  paper (§2.3, Kinect for Windows v2 "camera space"): X to the left as seen
  from the sensor, Y up, Z forward (the direction the camera faces);
* ``tracked`` — whether the skeleton and the wrist were tracked in that frame
  (untracked rows have NaN coordinates).

``frame.attrs["source"]`` names the file.  Kinect formats:

* Azure Kinect Body Tracking JSON as written by Microsoft's
  ``offline_processor`` sample (:func:`~cpnet_lab.recordings.azure.read_azure_json`),
  millimetres in the depth-camera frame, rotated into the paper's frame;
* Kinect v2 joint CSV, one row per frame and joint
  (:func:`~cpnet_lab.recordings.csv_readers.read_kinect_v2_csv`);
* a plain CSV ``t,x,y,z`` (:func:`~cpnet_lab.recordings.csv_readers.read_xyz_csv`).

Optical motion-capture formats, one marker (the wrist) in a lab frame mapped
into the paper's frame by ``up=``/``forward=`` (:mod:`cpnet_lab.recordings.mocap`):

* C3D (:func:`~cpnet_lab.recordings.c3d_files.read_c3d`);
* OpenSim TRC (:func:`~cpnet_lab.recordings.trc.read_trc`);
* Vicon Nexus "Trajectories" CSV (:func:`~cpnet_lab.recordings.vicon_csv.read_vicon_csv`).

:func:`read_recording` picks the reader; this module also gathers the readers
and the reader-side steps of the chain (:mod:`cpnet_lab.recordings.segmentation`)
in one namespace.  :data:`ARM_FROM_KINECT` is the one rotation from the paper's Kinect
frame to the shoulder frame of :data:`cpnet_lab.arm.HUMAN_ARM` for a
subject facing the sensor.  No input file is ever modified.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pandas as pd

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError
from cpnet_lab.recordings.c3d_files import looks_like_c3d, read_c3d, write_c3d
from cpnet_lab.recordings.azure import (AZURE_JOINT_NAMES, AZURE_TO_KINECT, arm_frames, read_azure_document,
                                        read_azure_json)
from cpnet_lab.recordings.csv_readers import KINECT_V2_JOINT_TYPES, read_kinect_v2_csv, read_xyz_csv
from cpnet_lab.recordings.segmentation import (ReachSegment, check_gaps, drop_untracked, relative_to_rest,
                                               rest_pose, segment_reach, wrist_speed)
from cpnet_lab.recordings.tidy import COLUMNS, check_path, shown
from cpnet_lab.recordings.mocap import text_format
from cpnet_lab.recordings.trc import read_trc, write_trc
from cpnet_lab.recordings.vicon_csv import read_vicon_csv

__all__ = [
    "AZURE_JOINT_NAMES",
    "KINECT_V2_JOINT_TYPES",
    "AZURE_TO_KINECT",
    "ARM_FROM_KINECT",
    "COLUMNS",
    "FORMATS",
    "MOCAP_FORMATS",
    "LAB_OPTIONS",
    "detect_format",
    "read_azure_json",
    "read_azure_document",
    "read_kinect_v2_csv",
    "read_xyz_csv",
    "read_c3d",
    "read_trc",
    "read_vicon_csv",
    "write_c3d",
    "write_trc",
    "read_recording",
    "drop_untracked",
    "wrist_speed",
    "ReachSegment",
    "segment_reach",
    "check_gaps",
    "rest_pose",
    "relative_to_rest",
    "arm_frames",
    "ERRATA",
]

#: Rotation from the paper's Kinect frame (X left as seen from the sensor, Y up, Z the direction the
#: camera faces) to the shoulder frame of :data:`cpnet_lab.arm.HUMAN_ARM` (x forward, y left,
#: z up) of a subject facing the sensor: forward = −Z, left = −X, up = +Y.  ``p_arm = R @ p_kinect``
#: for directions; its transpose maps shoulder-frame directions to the Kinect frame.
ARM_FROM_KINECT = np.array([[0.0, 0.0, -1.0],
                            [-1.0, 0.0, 0.0],
                            [0.0, 1.0, 0.0]])

#: ``format=`` key of :func:`read_recording` → reader.
FORMATS = {"azure_json": read_azure_json, "kinect_v2_csv": read_kinect_v2_csv, "xyz_csv": read_xyz_csv,
           "c3d": read_c3d, "trc": read_trc, "vicon_csv": read_vicon_csv}
#: The optical motion-capture formats (a lab frame, several markers); the others are Kinect formats.
MOCAP_FORMATS = ("c3d", "trc", "vicon_csv")
#: Options only the motion-capture readers take; a Kinect format refuses them.
LAB_OPTIONS = ("marker", "up", "forward")


def _first_line(path: Path) -> str:
    """The file's first line, or '' when it cannot be read (the reader then says why)."""
    try:
        with path.open(encoding="utf-8-sig") as handle:
            return handle.readline()
    except (OSError, UnicodeDecodeError):
        return ""


def detect_format(path, joint_column: str = "JointType") -> str:
    """The ``format=`` key for a file, from its extension and first bytes.

    ``.c3d`` or a C3D parameter key at byte 2 → ``"c3d"``; ``.trc`` or a ``PathFileType`` first
    line → ``"trc"``; ``.json`` → ``"azure_json"``; a first line opening a Nexus section
    (``Trajectories``, ``Devices``) → ``"vicon_csv"``; a CSV whose first line names
    ``joint_column`` → ``"kinect_v2_csv"``; anything else → ``"xyz_csv"``.  A file that cannot
    be read falls through to a reader, which says why.

    Parameters
    ----------
    path : str or os.PathLike
    joint_column : str, optional
        The Kinect v2 joint column name.

    Returns
    -------
    str
        A key of :data:`FORMATS`.

    Examples
    --------
    >>> from cpnet_lab import paths
    >>> [detect_format(paths.real_dir() / "pyomeca" / name) for name in ("markers_analogs.c3d", "markers.csv")]
    ['c3d', 'vicon_csv']
    """
    path = check_path(path)
    suffix = path.suffix.lower()
    if suffix == ".c3d" or (suffix not in (".json", ".csv", ".trc", ".txt") and looks_like_c3d(path)):
        return "c3d"
    if suffix == ".json":
        return "azure_json"
    first = _first_line(path)
    if suffix == ".trc":
        return "trc"
    sniffed = text_format(first)
    if sniffed is not None:
        return sniffed
    return "kinect_v2_csv" if isinstance(joint_column, str) and joint_column in first else "xyz_csv"


def read_recording(path, format: str = "auto", **options) -> pd.DataFrame:
    """Read a recording in any supported format.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    format : {"auto", "azure_json", "kinect_v2_csv", "xyz_csv", "c3d", "trc", "vicon_csv"}
        ``"auto"``: by extension and header (:func:`detect_format`).
    **options
        Passed to the reader (``joint``, ``body``, ``units``, ...; ``marker``, ``up``,
        ``forward`` for the motion-capture formats); only the keywords of the chosen reader are
        accepted.  ``marker``/``up``/``forward`` given for a Kinect format are an InputError
        (its frame is known; a lab axis there is a mistake, not something to ignore).

    Returns
    -------
    pandas.DataFrame
        Columns ``t`` (s), ``x, y, z`` (m, paper's Kinect frame), ``tracked``; one row per frame.

    Raises
    ------
    InputError
        A path that is not a str or os.PathLike, an unknown format, or an option the chosen reader
        does not take (the message lists those it takes).
    RecordingError
        The file cannot be read as that format (see the readers).

    Examples
    --------
    >>> from pathlib import Path
    >>> import cpnet_lab
    >>> data = Path(cpnet_lab.__file__).parents[1] / "tests/data/recordings"
    >>> [len(read_recording(data / name)) for name in ("reach_azure.json", "reach_kinect_v2.csv", "reach_xyz.csv")]
    [75, 75, 75]
    >>> from cpnet_lab import paths
    >>> frame = read_recording(paths.real_dir() / "pyomeca/markers_analogs.c3d", marker="WRIST", forward="-x")
    >>> frame.attrs["marker"], len(frame)
    ('Daphnee:WRIST', 580)
    >>> read_recording(data / "reach_xyz.csv", up="+y")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: .../reach_xyz.csv: up='+y' apply to motion-capture files ('c3d', 'trc', 'vicon_csv') only; this is a 'xyz_csv' (Kinect) recording, already in the paper's camera frame — leave them out
    >>> read_recording(None)
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: the recording path must be a str or os.PathLike naming a file, got NoneType None
    """
    path = check_path(path)
    if not isinstance(format, str) or format not in ("auto", *FORMATS):
        raise InputError(f"{path}: unknown recording format {format!r}; choose 'auto' or one of {tuple(FORMATS)}")
    if format == "auto":
        format = detect_format(path, options.get("joint_column", "JointType"))
    reader = FORMATS[format]
    allowed = [name for name in inspect.signature(reader).parameters if name != "path"]
    lab_only = [name for name in LAB_OPTIONS if name in options and name not in allowed]
    if lab_only:
        raise InputError(f"{path}: {', '.join(f'{name}={shown(options[name])}' for name in lab_only)} "
                         f"apply to motion-capture files {MOCAP_FORMATS} only; this is a {format!r} (Kinect) "
                         "recording, already in the paper's camera frame — leave them out")
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise InputError(f"{path}: unknown option(s) {unknown} for the {format!r} reader "
                         f"({reader.__name__}); allowed: {allowed}")
    return reader(path, **options)


# --- errata --------------------------------------------------------------------------------------

ERRATA = (
    Erratum(
        key="recording-kinect-frame",
        where="§2.3, Kinect coordinate system",
        kind="interpretation",
        paper="'The positive axis of X extends left (from the view of Kinect), the positive axis of Y "
              "extends upward, the Z axis points the direction that Kinect camera faces' (Kinect v1/v2).",
        ours="All readers return the paper's frame. Azure Kinect Body Tracking reports millimetres in "
             "the depth-camera frame (X right, Y down, Z forward); read_azure_json rotates by 180° "
             "about Z (x, y → −x, −y) and converts to metres. Kinect v2 camera space already is the "
             "paper's frame.",
        why="One frame for every source keeps eq. (3)–(5) and the figures comparable. The rotation is "
            "proper, so handedness is kept; the encoding only uses distances and is unaffected.",
    ),
)
