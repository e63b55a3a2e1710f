"""Reading wrist recordings and turning them into 11-point trajectories (§2.3, Alg. 1, eq. 3–5).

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
  ``offline_processor`` sample (:func:`read_azure_json`).  Its positions are
  millimetres in the *depth camera* frame (X right, Y down, Z forward), so the
  reader rotates them by 180° about Z into the paper's frame;
* Kinect v2 joint CSV, one row per frame and joint (:func:`read_kinect_v2_csv`);
* a plain CSV ``t,x,y,z`` (:func:`read_xyz_csv`).

The reader-side steps of the §2.3 chain are public functions here:
:func:`drop_untracked` (Alg. 1: skip and count untracked frames),
:func:`segment_reach` (start/end from wrist speed), :func:`check_gaps`,
:func:`rest_pose` (D0) and :func:`relative_to_rest` (eq. 3–5).  The one-call
chain (read → tracked frames → segment → D0 → filter → resample) lives in
:mod:`cpnet_lab.recordings.preprocessing`, which comes after filtering and resampling in
the pipeline; this module imports nothing later than itself.

:data:`ARM_FROM_KINECT` is the one rotation from the paper's Kinect frame to
the shoulder frame of :data:`cpnet_lab.arm.kinematics.HUMAN_ARM` for a subject
facing the sensor.  No input file is ever modified.
"""

from __future__ import annotations

import inspect
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError, RecordingError

__all__ = [
    "AZURE_JOINT_NAMES",
    "KINECT_V2_JOINT_TYPES",
    "AZURE_TO_KINECT",
    "ARM_FROM_KINECT",
    "COLUMNS",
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

#: Columns of every reader's DataFrame.
COLUMNS = ("t", "x", "y", "z", "tracked")

#: The 32 joints of Azure Kinect Body Tracking, in k4abt_joint_id_t order.
AZURE_JOINT_NAMES = (
    "PELVIS", "SPINE_NAVEL", "SPINE_CHEST", "NECK", "CLAVICLE_LEFT", "SHOULDER_LEFT", "ELBOW_LEFT",
    "WRIST_LEFT", "HAND_LEFT", "HANDTIP_LEFT", "THUMB_LEFT", "CLAVICLE_RIGHT", "SHOULDER_RIGHT",
    "ELBOW_RIGHT", "WRIST_RIGHT", "HAND_RIGHT", "HANDTIP_RIGHT", "THUMB_RIGHT", "HIP_LEFT",
    "KNEE_LEFT", "ANKLE_LEFT", "FOOT_LEFT", "HIP_RIGHT", "KNEE_RIGHT", "ANKLE_RIGHT", "FOOT_RIGHT",
    "HEAD", "NOSE", "EYE_LEFT", "EAR_LEFT", "EYE_RIGHT", "EAR_RIGHT",
)

#: Kinect for Windows v2 JointType values.
KINECT_V2_JOINT_TYPES = {
    "SpineBase": 0, "SpineMid": 1, "Neck": 2, "Head": 3, "ShoulderLeft": 4, "ElbowLeft": 5,
    "WristLeft": 6, "HandLeft": 7, "ShoulderRight": 8, "ElbowRight": 9, "WristRight": 10,
    "HandRight": 11, "HipLeft": 12, "KneeLeft": 13, "AnkleLeft": 14, "FootLeft": 15, "HipRight": 16,
    "KneeRight": 17, "AnkleRight": 18, "FootRight": 19, "SpineShoulder": 20, "HandTipLeft": 21,
    "ThumbLeft": 22, "HandTipRight": 23, "ThumbRight": 24,
}
_V2_TRACKING = {"nottracked": 0, "inferred": 1, "tracked": 2}
_TRACKED_WORDS = {"true": 1, "false": 0}

#: Azure depth-camera frame (X right, Y down, Z forward) → paper's Kinect frame (X left, Y up, Z forward).
AZURE_TO_KINECT = np.diag([-1.0, -1.0, 1.0])

#: Rotation from the paper's Kinect frame (X left as seen from the sensor, Y up, Z the direction the
#: camera faces) to the shoulder frame of :data:`cpnet_lab.arm.kinematics.HUMAN_ARM` (x forward, y left,
#: z up) of a subject facing the sensor: forward = −Z, left = −X, up = +Y.  ``p_arm = R @ p_kinect``
#: for directions; its transpose maps shoulder-frame directions to the Kinect frame.  The one
#: definition of the convention (imported by :mod:`cpnet_lab.recordings.simulate` and :mod:`cpnet_lab.planning.metrics`).
ARM_FROM_KINECT = np.array([[0.0, 0.0, -1.0],
                            [-1.0, 0.0, 0.0],
                            [0.0, 1.0, 0.0]])

_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
_TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "usec": 1e-6, "100ns": 1e-7}
#: A Kinect sees 0.5–8 m; coordinates beyond this (in metres) mean a unit mix-up.
_MAX_PLAUSIBLE_M = 12.0
#: Below this, over a whole recording, the data cannot be metres from a Kinect.
_MIN_PLAUSIBLE_SPAN_M = 0.02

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
    Erratum(
        key="recording-alg1-untracked",
        where="Algorithm 1",
        kind="interpretation",
        paper="'retrieve the framework and checks whether skeletons are tracked … Else continue'.",
        ours="Frames without the chosen body, or with the wrist not tracked (Kinect v2 state "
             "NotTracked, and Inferred unless accept_inferred=True), are dropped and counted. The "
             "remaining frames keep their own timestamps; a gap longer than max_gap_s (0.3 s) inside "
             "the reach is an error rather than something to interpolate over.",
        why="'continue' skips the frame; interpolating across a long gap would invent a path.",
    ),
    Erratum(
        key="recording-d0-rest-pose",
        where="§2.3, eq. (3)–(5)",
        kind="reconstruction",
        paper="'When the model arm falls naturally, the coordinate of right hand … is D0'; the "
              "trajectory is D0, d1 = D1 − D0, …, with D0 := (0, 0, 0).",
        ours="D0 = component-wise median of the tracked wrist positions during the rest before the "
             "reach (the last rest_window_s = 0.5 s before the detected start), or a user-given d0. "
             "Row 0 of the 11-point trajectory is D0 itself, i.e. exactly (0, 0, 0).",
        why="The paper does not say how D0 was measured. The protocol starts every reach at rest "
            "with the arm hanging, so the rest frames are the measurement; the median resists the "
            "occasional tracking spike.",
    ),
    Erratum(
        key="recording-segmentation",
        where="§2.3, protocol: 'All movements started at zero velocity and ended at the target at "
              "zero velocity'",
        kind="reconstruction",
        paper="No rule for where a reach starts and ends in the stream.",
        ours="Wrist speed from central differences of the mean-filtered positions (smoothing radius "
             "7 frames); threshold = max(speed_threshold 0.05 m/s, speed_fraction 0.05 × peak speed). "
             "Start = first frame of the first run of ≥ min_moving_frames (5) frames above the "
             "threshold, end = last frame of the last such run; the target (row 10) is the filtered "
             "wrist at the end frame.",
        why="A speed threshold realises the protocol's zero-velocity start and end; both thresholds "
            "are parameters. Kinect jitter makes raw frame-to-frame speed useless, hence smoothing.",
    ),
)


# --- helpers --------------------------------------------------------------------------------------


def _scale(units: str, path) -> float:
    if units not in _UNITS:
        raise InputError(f"{path}: unknown length unit {units!r}; choose one of {tuple(_UNITS)}")
    return _UNITS[units]


def _time_scale(unit: str, path) -> float:
    if unit not in _TIME_UNITS:
        raise InputError(f"{path}: unknown time unit {unit!r}; choose one of {tuple(_TIME_UNITS)}")
    return _TIME_UNITS[unit]


def _read_text(path) -> str:
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: no such recording file")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise RecordingError(f"{path}: not UTF-8 text (byte {exc.start}: {exc.reason}); is this a "
                             "recording file?") from None
    if not text.strip():
        raise RecordingError(f"{path}: the file is empty")
    return text


def _read_csv(path) -> pd.DataFrame:
    """Read a CSV recording, turning every parse failure into a RecordingError that names the file."""
    _read_text(path)
    try:
        return pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise RecordingError(f"{path}: not a readable CSV ({exc})") from None


def _finish(times_s, positions_m, tracked, source, units) -> pd.DataFrame:
    """Validate a reader's columns and assemble the tidy DataFrame."""
    times_s = np.asarray(times_s, dtype=float)
    positions_m = np.asarray(positions_m, dtype=float).reshape(-1, 3)
    tracked = np.asarray(tracked, dtype=bool)
    if times_s.size == 0:
        raise RecordingError(f"{source}: the recording has no frames")
    if not np.all(np.isfinite(times_s)):
        k = int(np.argmax(~np.isfinite(times_s)))
        raise RecordingError(f"{source}: timestamp of frame {k} is not a finite number")
    steps = np.diff(times_s)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        kind = "duplicated" if steps[k] == 0 else "non-monotonic (decreasing)"
        raise RecordingError(f"{source}: {kind} timestamps at frames {k} and {k + 1} "
                             f"({times_s[k]:.6f} s, {times_s[k + 1]:.6f} s)")
    bad = tracked & ~np.all(np.isfinite(positions_m), axis=1)
    if np.any(bad):
        k = int(np.argmax(bad))
        raise RecordingError(f"{source}: NaN or inf wrist coordinates in tracked frame {k} "
                             f"(t = {times_s[k]:.3f} s)")
    positions_m = positions_m.copy()
    positions_m[~tracked] = np.nan
    if np.any(tracked):
        seen = positions_m[tracked]
        largest = float(np.max(np.abs(seen)))
        if largest > _MAX_PLAUSIBLE_M:
            raise RecordingError(
                f"{source}: wrist coordinates up to {largest:.1f} m read as {units!r} are implausible "
                f"for a Kinect (0.5–8 m); are these millimetres read as metres? Pass units='mm'")
        span = float(np.max(np.ptp(seen, axis=0))) if seen.shape[0] > 1 else np.inf
        if largest < _MIN_PLAUSIBLE_SPAN_M and span < _MIN_PLAUSIBLE_SPAN_M:
            raise RecordingError(
                f"{source}: all wrist coordinates are below {_MIN_PLAUSIBLE_SPAN_M * 100:.0f} cm read as "
                f"{units!r}; are these metres read as millimetres? Pass units='m'")
    frame = pd.DataFrame({"t": times_s - times_s[0], "x": positions_m[:, 0], "y": positions_m[:, 1],
                          "z": positions_m[:, 2], "tracked": tracked})
    frame.attrs["source"] = str(source)
    return frame


# --- readers --------------------------------------------------------------------------------------


def read_azure_document(document: dict, source: str = "<azure document>", joint: str = "WRIST_RIGHT",
                        body="first", units: str = "mm") -> pd.DataFrame:
    """Read an already-parsed Azure Kinect ``offline_processor`` JSON document.

    Parameters
    ----------
    document : dict
        ``{"joint_names": [...], "frames": [{"timestamp_usec", "bodies": [{"body_id",
        "joint_positions": [[x, y, z], ...]}]}]}``.
    source : str, optional
        Name used in error messages and ``attrs["source"]``.
    joint, body, units
        See :func:`read_azure_json`.

    Returns
    -------
    pandas.DataFrame
        Columns ``t, x, y, z, tracked`` in seconds and metres, paper's Kinect frame.
    """
    scale = _scale(units, source)
    if not isinstance(document, dict) or "frames" not in document:
        raise RecordingError(f"{source}: not an Azure Kinect body-tracking document (no 'frames' list)")
    names = document.get("joint_names")
    if names is None:
        names = list(AZURE_JOINT_NAMES)
    if not isinstance(names, (list, tuple)) or not all(isinstance(n, str) for n in names):
        raise RecordingError(f"{source}: 'joint_names' must be a list of joint name strings, got "
                             f"{type(names).__name__} {str(names)[:60]!r}")
    if joint not in names:
        raise RecordingError(f"{source}: unknown joint {joint!r}; the file names {len(names)} joints, "
                             f"e.g. {list(names)[:4]} … (Azure names such as 'WRIST_RIGHT')")
    j = list(names).index(joint)
    frames = document["frames"]
    if not isinstance(frames, list):
        raise RecordingError(f"{source}: 'frames' must be a list")
    if body != "first" and (isinstance(body, bool) or not isinstance(body, (int, np.integer))):
        raise InputError(f"{source}: body must be 'first' or an integer body_id, got {body!r}")
    followed = None if body == "first" else int(body)
    times, positions, tracked = [], [], []
    for k, entry in enumerate(frames):
        try:
            times.append(float(entry["timestamp_usec"]) * 1e-6)
            bodies = entry.get("bodies", [])
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise RecordingError(f"{source}: frame {k} has no valid 'timestamp_usec' ({exc!r})") from None
        if not isinstance(bodies, list):
            raise RecordingError(f"{source}: frame {k}: 'bodies' must be a list of bodies, got "
                                 f"{type(bodies).__name__} {bodies!r}")
        for b, candidate in enumerate(bodies):
            if not isinstance(candidate, dict):
                raise RecordingError(f"{source}: frame {k}: bodies[{b}] must be an object with "
                                     f"'body_id' and 'joint_positions', got {type(candidate).__name__} "
                                     f"{candidate!r}")
        chosen = None
        for candidate in bodies:
            if followed is None or candidate.get("body_id") == followed:
                chosen = candidate
                break
        if chosen is not None and followed is None:
            followed = chosen.get("body_id")  # follow the first body seen from then on
        point = [np.nan] * 3
        ok = False
        if chosen is not None:
            joints = chosen.get("joint_positions")
            if not isinstance(joints, list) or len(joints) <= j:
                raise RecordingError(f"{source}: frame {k}: body {chosen.get('body_id')} has no "
                                     f"position for joint {joint!r} (index {j})")
            try:
                point = [float(v) for v in joints[j]]
            except (TypeError, ValueError):
                raise RecordingError(f"{source}: frame {k}: joint {joint!r} position "
                                     f"{joints[j]!r} is not three numbers") from None
            if len(point) != 3:
                raise RecordingError(f"{source}: frame {k}: joint {joint!r} position has "
                                     f"{len(point)} values, expected 3")
            ok = True
        positions.append(point)
        tracked.append(ok)
    positions = np.asarray(positions, dtype=float).reshape(-1, 3) * scale
    positions = positions @ AZURE_TO_KINECT.T
    return _finish(times, positions, tracked, source, units)


def read_azure_json(path, joint: str = "WRIST_RIGHT", body="first", units: str = "mm") -> pd.DataFrame:
    """Read an Azure Kinect Body Tracking JSON file (Microsoft ``offline_processor`` output).

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.json`` file.
    joint : str, optional
        Joint name as listed in the file's ``joint_names`` (default ``"WRIST_RIGHT"``).
    body : "first" or int, optional
        ``"first"`` follows the body_id of the first body seen; an integer
        follows that body_id. Frames without it are untracked.
    units : {"mm", "m", "cm"}, optional
        Units of ``joint_positions`` (the SDK writes millimetres).

    Returns
    -------
    pandas.DataFrame
        Columns ``t`` (s), ``x, y, z`` (m, paper's Kinect frame: X left, Y up,
        Z forward), ``tracked``.

    Raises
    ------
    RecordingError
        Missing, empty or truncated file, unknown joint, bad timestamps, NaN
        coordinates or implausible magnitudes; the message names the file.
    """
    text = _read_text(path)
    try:
        document = json.loads(text)
    except json.JSONDecodeError as exc:
        raise RecordingError(f"{path}: not valid JSON (truncated?) — {exc.msg} at line {exc.lineno}, "
                             f"column {exc.colno}") from None
    return read_azure_document(document, source=str(path), joint=joint, body=body, units=units)


def read_kinect_v2_csv(path, joint="WristRight", body=None, units: str = "m",
                       time_column: str = "RelativeTime", time_unit: str = "100ns",
                       joint_column: str = "JointType", state_column: str = "TrackingState",
                       body_column: str = "TrackingId", xyz_columns=("X", "Y", "Z"),
                       accept_inferred: bool = False) -> pd.DataFrame:
    """Read a Kinect v2 joint CSV: one row per frame and joint, camera-space positions.

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV file.
    joint : str or int, optional
        ``JointType`` name (``"WristRight"``) or value (``10``).
    body : int, optional
        TrackingId to follow; default the first one in the file.
    units : {"m", "mm", "cm"}, optional
        Units of the position columns (the SDK's camera space is metres).
    time_column, time_unit
        Frame time column and its unit (``RelativeTime`` is a TimeSpan in 100 ns ticks).
    joint_column, state_column, body_column, xyz_columns
        Column names.
    accept_inferred : bool, optional
        Count ``Inferred`` (1) joints as tracked; by default only ``Tracked`` (2) is.

    Returns
    -------
    pandas.DataFrame
        One row per distinct frame time: ``t, x, y, z, tracked``.
    """
    scale, tscale = _scale(units, path), _time_scale(time_unit, path)
    table = _read_csv(path)
    needed = [time_column, joint_column, state_column, *xyz_columns]
    missing = [c for c in needed if c not in table.columns]
    if missing:
        raise RecordingError(f"{path}: missing column(s) {missing}; found {list(table.columns)}")
    if isinstance(joint, str):
        if joint not in KINECT_V2_JOINT_TYPES:
            raise RecordingError(f"{path}: unknown Kinect v2 joint {joint!r}; e.g. 'WristRight' (10)")
        joint_id = KINECT_V2_JOINT_TYPES[joint]
    elif isinstance(joint, (int, np.integer)) and not isinstance(joint, bool):
        joint_id = int(joint)
    else:
        raise InputError(f"{path}: joint must be a Kinect v2 JointType name such as 'WristRight' or its "
                         f"integer value (10), got {joint!r}")
    joint_values = table[joint_column]
    if joint_values.dtype == object:
        joint_values = joint_values.map(lambda v: KINECT_V2_JOINT_TYPES.get(str(v), v))
    joint_values = pd.to_numeric(joint_values, errors="coerce")
    times_all = pd.to_numeric(table[time_column], errors="coerce").to_numpy(float) * tscale
    if not np.all(np.isfinite(times_all)):
        k = int(np.argmax(~np.isfinite(times_all)))
        raise RecordingError(f"{path}: row {k + 2}: time {table[time_column].iloc[k]!r} is not a number")
    frame_times = pd.unique(times_all)
    rows = table[joint_values.to_numpy() == joint_id]
    if rows.empty:
        raise RecordingError(f"{path}: no rows for joint {joint!r} (JointType {joint_id}) in column "
                             f"{joint_column!r}")
    if body_column in rows.columns:
        ids = rows[body_column]
        followed = ids.iloc[0] if body is None else body
        if body is not None and not (ids == body).any():
            raise RecordingError(f"{path}: no rows for body {body!r} in column {body_column!r}")
        rows = rows[ids == followed]
    states = rows[state_column].map(lambda v: _V2_TRACKING.get(str(v).strip().lower(), v))
    states = pd.to_numeric(states, errors="coerce").to_numpy(float)
    good = states >= (1 if accept_inferred else 2)
    row_times = times_all[rows.index.to_numpy()]
    if len(np.unique(row_times)) != len(row_times):
        dup = row_times[np.argmax(pd.Series(row_times).duplicated().to_numpy())]
        raise RecordingError(f"{path}: duplicated timestamps: joint {joint!r} appears twice at "
                             f"{time_column} = {dup:.6f} s")
    xyz = rows[list(xyz_columns)].apply(pd.to_numeric, errors="coerce").to_numpy(float) * scale
    if np.any(np.diff(frame_times) <= 0):
        k = int(np.argmax(np.diff(frame_times) <= 0))
        raise RecordingError(f"{path}: non-monotonic timestamps in {time_column!r}: frame {k + 1} at "
                             f"{frame_times[k + 1]:.6f} s after {frame_times[k]:.6f} s")
    lookup = {t: i for i, t in enumerate(frame_times)}
    positions = np.full((len(frame_times), 3), np.nan)
    tracked = np.zeros(len(frame_times), dtype=bool)
    for t, p, ok in zip(row_times, xyz, good):
        positions[lookup[t]] = p
        tracked[lookup[t]] = ok
    return _finish(frame_times, positions, tracked, str(path), units)


def read_xyz_csv(path, units: str = "m", time_unit: str = "s", columns=("t", "x", "y", "z"),
                 tracked_column: str | None = None) -> pd.DataFrame:
    """Read a plain CSV with columns ``t,x,y,z`` (already in the paper's Kinect frame).

    Parameters
    ----------
    path : str or pathlib.Path
        The CSV file, one row per frame.
    units : {"m", "mm", "cm"}, optional
        Units of ``x, y, z``.
    time_unit : {"s", "ms", "us", "100ns"}, optional
        Unit of ``t``.
    columns : tuple of 4 str, optional
        Names of the time and coordinate columns.
    tracked_column : str, optional
        A column of 0/1 (or true/false) per row, 1 = tracked; any other value,
        including a blank cell, is a :class:`RecordingError` naming the row. By
        default rows with empty coordinates are untracked.

    Returns
    -------
    pandas.DataFrame
        ``t, x, y, z, tracked``.
    """
    scale, tscale = _scale(units, path), _time_scale(time_unit, path)
    table = _read_csv(path)
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise RecordingError(f"{path}: missing column(s) {missing}; found {list(table.columns)}")
    values = table[list(columns)].apply(pd.to_numeric, errors="coerce").to_numpy(float)
    raw = table[list(columns[1:])]
    blank = raw.isna().all(axis=1).to_numpy()
    if tracked_column is not None:
        if tracked_column not in table.columns:
            raise RecordingError(f"{path}: missing column {tracked_column!r}")
        flags = table[tracked_column]
        words = flags.map(lambda v: _TRACKED_WORDS.get(v.strip().lower(), v) if isinstance(v, str) else v)
        numbers = pd.to_numeric(words, errors="coerce").to_numpy(float)
        bad = ~np.isin(numbers, (0.0, 1.0))          # NaN (a blank cell) is not 0 or 1
        if np.any(bad):
            k = int(np.argmax(bad))
            value = flags.iloc[k]
            shown = "blank" if pd.isna(value) else repr(value.item() if hasattr(value, "item") else value)
            raise RecordingError(f"{path}: row {k + 2}: {tracked_column!r} = {shown} is not "
                                 "0/1 or true/false (blank cells are not allowed in the tracked column)")
        tracked = numbers == 1.0
    else:
        tracked = ~blank
    return _finish(values[:, 0] * tscale, values[:, 1:] * scale, tracked, str(path), units)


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
        Unknown format, or an option the chosen reader does not take (the message lists those it takes).
    RecordingError
        The file cannot be read as that format (see the readers).
    """
    readers = {"azure_json": read_azure_json, "kinect_v2_csv": read_kinect_v2_csv, "xyz_csv": read_xyz_csv}
    if format == "auto":
        path = Path(path)
        if path.suffix.lower() == ".json":
            format = "azure_json"
        else:
            head = _read_text(path).splitlines()[0]
            format = "kinect_v2_csv" if options.get("joint_column", "JointType") in head else "xyz_csv"
    if format not in readers:
        raise InputError(f"{path}: unknown recording format {format!r}; choose 'auto' or one of {tuple(readers)}")
    reader = readers[format]
    allowed = [name for name in inspect.signature(reader).parameters if name != "path"]
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise InputError(f"{path}: unknown option(s) {unknown} for the {format!r} reader "
                         f"({reader.__name__}); allowed: {allowed}")
    return reader(path, **options)


# --- Algorithm 1, segmentation, eq. (3)-(5) -------------------------------------------------------


def drop_untracked(recording: pd.DataFrame) -> pd.DataFrame:
    """Algorithm 1: keep the tracked frames; count the skipped ones.

    Parameters
    ----------
    recording : pandas.DataFrame
        A reader's output.

    Returns
    -------
    pandas.DataFrame
        A copy with only tracked rows, index reset; ``attrs["skipped_frames"]``
        is the number of frames dropped.

    Raises
    ------
    RecordingError
        If no frame is tracked.
    """
    source = recording.attrs.get("source", "<recording>")
    missing = [c for c in COLUMNS if c not in recording.columns]
    if missing:
        raise InputError(f"{source}: recording lacks column(s) {missing}")
    mask = recording["tracked"].to_numpy(bool)
    if not mask.any():
        raise RecordingError(f"{source}: no tracked frames ({len(recording)} frames, none with the wrist tracked)")
    kept = recording.loc[mask].reset_index(drop=True).copy()
    kept.attrs = dict(recording.attrs)
    kept.attrs["skipped_frames"] = int((~mask).sum())
    return kept


def _neighbourhood_mean(positions: np.ndarray, radius: int) -> np.ndarray:
    """Mean over the 2 radius + 1 frames centred on each frame, shrunk at the ends, shape of input.

    The same neighbourhood mean as eq. (6) (:func:`cpnet_lab.recordings.filtering.mean_filter`, which a test
    checks it against), computed here so that segmentation does not depend on a later stage.
    """
    if isinstance(radius, bool) or not isinstance(radius, (int, np.integer)) or radius < 0:
        raise InputError(f"smoothing_radius must be a non-negative integer number of frames, got {radius!r}")
    flat = positions.reshape(positions.shape[0], -1)
    n = flat.shape[0]
    sums = np.vstack([np.zeros((1, flat.shape[1])), np.cumsum(flat, axis=0)])
    index = np.arange(n)
    low, high = np.clip(index - radius, 0, n), np.clip(index + radius + 1, 0, n)
    return ((sums[high] - sums[low]) / (high - low)[:, None]).reshape(positions.shape)


def wrist_speed(times, positions, smoothing_radius: int = 7) -> np.ndarray:
    """Wrist speed (m/s) of each frame: central differences of neighbourhood-mean-smoothed positions.

    Parameters
    ----------
    times : array_like, shape (n,)
        Seconds, strictly increasing.
    positions : array_like, shape (n, 3)
        Metres.
    smoothing_radius : int, optional
        Radius (frames) of the neighbourhood mean (as in eq. 6) applied before differencing.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Speed of each frame, m/s.
    """
    t = np.asarray(times, dtype=float)
    p = _neighbourhood_mean(np.asarray(positions, dtype=float), smoothing_radius)
    if t.shape[0] < 2:
        return np.zeros(t.shape[0])
    velocity = np.gradient(p, t, axis=0)
    return np.linalg.norm(velocity, axis=1)


@dataclass(frozen=True)
class ReachSegment:
    """Where the reach is in a sequence of tracked frames.

    Attributes
    ----------
    start, end : int
        Row indices (inclusive) of the first and last moving frame.
    start_time, end_time : float
        Their times, seconds.
    threshold : float
        Speed threshold used, m/s.
    peak_speed : float
        Largest smoothed wrist speed, m/s.
    """

    start: int
    end: int
    start_time: float
    end_time: float
    threshold: float
    peak_speed: float


def _runs(mask: np.ndarray, min_length: int):
    """(first, last) index pairs of runs of True at least ``min_length`` long."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(a, b) for a, b in zip(starts, stops) if b - a + 1 >= min_length]


def segment_reach(frames: pd.DataFrame, speed_threshold: float = 0.05, speed_fraction: float = 0.05,
                  min_moving_frames: int = 5, smoothing_radius: int = 7) -> ReachSegment:
    """Find the reach's start and end from wrist speed (protocol: rest → reach → rest).

    Parameters
    ----------
    frames : pandas.DataFrame
        Tracked frames (:func:`drop_untracked`), absolute or D0-relative.
    speed_threshold : float, optional
        Absolute speed threshold, m/s.
    speed_fraction : float, optional
        Threshold as a fraction of the peak speed; the larger of the two is used.
    min_moving_frames : int, optional
        A run above the threshold must last this many frames to count.
    smoothing_radius : int, optional
        Mean-filter radius (frames) before differencing.

    Returns
    -------
    ReachSegment

    Raises
    ------
    RecordingError
        If no sustained motion is found.
    """
    source = frames.attrs.get("source", "<recording>")
    if speed_threshold < 0 or not 0 <= speed_fraction < 1 or min_moving_frames < 1:
        raise InputError(f"{source}: bad segmentation thresholds speed_threshold={speed_threshold}, "
                         f"speed_fraction={speed_fraction}, min_moving_frames={min_moving_frames}")
    t = frames["t"].to_numpy(float)
    p = frames[["x", "y", "z"]].to_numpy(float)
    speed = wrist_speed(t, p, smoothing_radius)
    peak = float(speed.max()) if speed.size else 0.0
    threshold = max(speed_threshold, speed_fraction * peak)
    runs = _runs(speed > threshold, min_moving_frames)
    if not runs:
        raise RecordingError(f"{source}: no reach found — the smoothed wrist speed never stays above "
                             f"{threshold:.3f} m/s for {min_moving_frames} frames (peak {peak:.3f} m/s)")
    start, end = int(runs[0][0]), int(runs[-1][1])
    return ReachSegment(start, end, float(t[start]), float(t[end]), threshold, peak)


def check_gaps(frames: pd.DataFrame, segment: ReachSegment, max_gap_s: float | None = 0.3) -> float:
    """Refuse to interpolate over a long tracking gap inside the reach.

    Parameters
    ----------
    frames : pandas.DataFrame
        Tracked frames (:func:`drop_untracked`), column ``t`` in seconds.
    segment : ReachSegment
        The reach found by :func:`segment_reach` in ``frames``.
    max_gap_s : float or None, optional
        Longest allowed time between consecutive tracked frames inside the
        reach, seconds (default 0.3 s); ``None`` disables the check.

    Returns
    -------
    float
        The longest gap between consecutive tracked frames inside the segment, seconds.

    Raises
    ------
    RecordingError
        If that gap exceeds ``max_gap_s``.
    """
    t = frames["t"].to_numpy(float)[segment.start:segment.end + 1]
    longest = float(np.max(np.diff(t))) if t.size > 1 else 0.0
    if max_gap_s is not None and longest > max_gap_s:
        k = int(np.argmax(np.diff(t)))
        source = frames.attrs.get("source", "<recording>")
        raise RecordingError(f"{source}: the wrist is untracked for {longest:.3f} s inside the reach "
                             f"(from t = {t[k]:.3f} s), longer than max_gap_s = {max_gap_s} s; "
                             "refusing to interpolate over it")
    return longest


def rest_pose(frames: pd.DataFrame, segment: ReachSegment, rest_window_s: float = 0.5,
              min_rest_frames: int = 3) -> np.ndarray:
    """D0: the wrist at rest with the arm hanging, before the reach (eq. 3–5).

    Parameters
    ----------
    frames : pandas.DataFrame
        Tracked frames in the camera frame.
    segment : ReachSegment
        The reach found by :func:`segment_reach`.
    rest_window_s : float, optional
        Length of the rest window ending at the reach's start, seconds.
    min_rest_frames : int, optional
        Fewest tracked frames the window must hold.

    Returns
    -------
    numpy.ndarray, shape (3,)
        Component-wise median of the wrist positions in the window, metres.
    """
    t = frames["t"].to_numpy(float)
    window = (t < segment.start_time) & (t >= segment.start_time - rest_window_s)
    if window.sum() < min_rest_frames:
        source = frames.attrs.get("source", "<recording>")
        raise RecordingError(f"{source}: only {int(window.sum())} tracked frames of rest before the reach "
                             f"starts at t = {segment.start_time:.3f} s; cannot measure D0 — record a "
                             "rest before the motion or pass d0 explicitly")
    return np.median(frames.loc[window, ["x", "y", "z"]].to_numpy(float), axis=0)


def relative_to_rest(positions, d0) -> np.ndarray:
    """Eq. (3)–(5): d_k = D_k − D0, so that D0 becomes (0, 0, 0).

    Parameters
    ----------
    positions : array_like, shape (n, 3)
        Wrist positions D_k, metres.
    d0 : array_like, shape (3,)
        Rest position D0, metres.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        d_k, metres; a new array (``positions`` is not modified).
    """
    d0 = np.asarray(d0, dtype=float)
    if d0.shape != (3,) or not np.all(np.isfinite(d0)):
        raise InputError(f"d0 must be a finite 3-vector in metres, got {d0!r}")
    return np.asarray(positions, dtype=float) - d0[None, :]


# --- figures --------------------------------------------------------------------------------------


def arm_frames(path, joints=("SHOULDER_RIGHT", "ELBOW_RIGHT", "WRIST_RIGHT"), **reader_options):
    """Positions of several joints of an Azure recording (used for Fig. 3).

    Parameters
    ----------
    path : str or pathlib.Path
        Azure Kinect Body Tracking JSON file.
    joints : sequence of str, optional
        Azure joint names (default shoulder, elbow and wrist of the right arm).
    **reader_options
        Passed to :func:`read_azure_json` (``body``, ``units``).

    Returns
    -------
    positions : numpy.ndarray, shape (n_frames, len(joints), 3)
        Joint positions in the paper's Kinect frame, metres; NaN where untracked.
    times : numpy.ndarray, shape (n_frames,)
        Frame times from the first frame, seconds.
    """
    frames = [read_azure_json(path, joint=j, **reader_options) for j in joints]
    return np.stack([f[["x", "y", "z"]].to_numpy(float) for f in frames], axis=1), frames[0]["t"].to_numpy()
