"""Reading wrist recordings: one call for every format, and the camera-frame conventions (§2.3).

Readers return one tidy :class:`pandas.DataFrame` per recording, one row per
frame, with columns

* ``t`` — time in seconds from the first frame;
* ``x``, ``y``, ``z`` — the wrist in metres, in the Kinect camera frame of the
  paper (§2.3, Kinect for Windows v2 "camera space"): X to the left as seen
  from the sensor, Y up, Z forward (the direction the camera faces);
* ``tracked`` — whether the skeleton and the wrist were tracked in that frame
  (untracked rows have NaN coordinates).

``frame.attrs["source"]`` names the file.  Three formats are read:

* Azure Kinect Body Tracking JSON as written by Microsoft's
  ``offline_processor`` sample (:func:`~cpnet_lab.recordings.azure.read_azure_json`),
  millimetres in the depth-camera frame, rotated into the paper's frame;
* Kinect v2 joint CSV, one row per frame and joint
  (:func:`~cpnet_lab.recordings.csv_readers.read_kinect_v2_csv`);
* a plain CSV ``t,x,y,z`` (:func:`~cpnet_lab.recordings.csv_readers.read_xyz_csv`).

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
from cpnet_lab.recordings.azure import (AZURE_JOINT_NAMES, AZURE_TO_KINECT, arm_frames, read_azure_document,
                                        read_azure_json)
from cpnet_lab.recordings.csv_readers import KINECT_V2_JOINT_TYPES, read_kinect_v2_csv, read_xyz_csv
from cpnet_lab.recordings.segmentation import (ReachSegment, check_gaps, drop_untracked, relative_to_rest,
                                               rest_pose, segment_reach, wrist_speed)
from cpnet_lab.recordings.tidy import COLUMNS, check_path

__all__ = [
    "AZURE_JOINT_NAMES",
    "KINECT_V2_JOINT_TYPES",
    "AZURE_TO_KINECT",
    "ARM_FROM_KINECT",
    "COLUMNS",
    "FORMATS",
    "read_azure_json",
    "read_azure_document",
    "read_kinect_v2_csv",
    "read_xyz_csv",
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
FORMATS = {"azure_json": read_azure_json, "kinect_v2_csv": read_kinect_v2_csv, "xyz_csv": read_xyz_csv}


def _first_line(path: Path) -> str:
    """The file's first line, or '' when it cannot be read (the reader then says why)."""
    try:
        with path.open(encoding="utf-8-sig") as handle:
            return handle.readline()
    except (OSError, UnicodeDecodeError):
        return ""


def read_recording(path, format: str = "auto", **options) -> pd.DataFrame:
    """Read a recording in any supported format.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    format : {"auto", "azure_json", "kinect_v2_csv", "xyz_csv"}
        ``"auto"``: ``.json`` → Azure; a CSV with a ``JointType`` column →
        Kinect v2; any other CSV → ``t,x,y,z``.
    **options
        Passed to the reader (``joint``, ``body``, ``units``, ...); only the
        keywords of the chosen reader are accepted.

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
    >>> read_recording(None)
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: the recording path must be a str or os.PathLike naming a file, got NoneType None
    """
    path = check_path(path)
    if not isinstance(format, str) or format not in ("auto", *FORMATS):
        raise InputError(f"{path}: unknown recording format {format!r}; choose 'auto' or one of {tuple(FORMATS)}")
    if format == "auto":
        if path.suffix.lower() == ".json":
            format = "azure_json"
        else:
            marker = options.get("joint_column", "JointType")
            format = "kinect_v2_csv" if isinstance(marker, str) and marker in _first_line(path) else "xyz_csv"
    reader = FORMATS[format]
    allowed = [name for name in inspect.signature(reader).parameters if name != "path"]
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
