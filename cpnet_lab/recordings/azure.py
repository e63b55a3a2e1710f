"""Azure Kinect Body Tracking JSON (Microsoft's ``offline_processor`` sample) → the tidy frame table.

The file holds ``{"joint_names": [...], "frames": [{"timestamp_usec", "bodies": [{"body_id",
"joint_positions": [[x, y, z], ...]}]}]}`` with positions in millimetres in the
*depth camera* frame (X right, Y down, Z forward); :data:`AZURE_TO_KINECT`
rotates them by 180° about Z into the paper's frame (X left, Y up, Z forward).
:func:`read_azure_json` streams the frames (see
:mod:`cpnet_lab.recordings.jsonstream`) and keeps one joint per frame, so a
long recording needs memory for its text, not for every joint of every frame.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pandas as pd

from cpnet_lab.errors import InputError, RecordingError
from cpnet_lab.recordings.jsonstream import JSONLimitError, parse_streaming
from cpnet_lab.recordings.tidy import finish, length_scale, read_text, shown

__all__ = ["AZURE_JOINT_NAMES", "AZURE_TO_KINECT", "read_azure_json", "read_azure_document", "arm_frames"]

#: The 32 joints of Azure Kinect Body Tracking, in k4abt_joint_id_t order.
AZURE_JOINT_NAMES = (
    "PELVIS", "SPINE_NAVEL", "SPINE_CHEST", "NECK", "CLAVICLE_LEFT", "SHOULDER_LEFT", "ELBOW_LEFT",
    "WRIST_LEFT", "HAND_LEFT", "HANDTIP_LEFT", "THUMB_LEFT", "CLAVICLE_RIGHT", "SHOULDER_RIGHT",
    "ELBOW_RIGHT", "WRIST_RIGHT", "HAND_RIGHT", "HANDTIP_RIGHT", "THUMB_RIGHT", "HIP_LEFT",
    "KNEE_LEFT", "ANKLE_LEFT", "FOOT_LEFT", "HIP_RIGHT", "KNEE_RIGHT", "ANKLE_RIGHT", "FOOT_RIGHT",
    "HEAD", "NOSE", "EYE_LEFT", "EAR_LEFT", "EYE_RIGHT", "EAR_RIGHT",
)

#: Azure depth-camera frame (X right, Y down, Z forward) → paper's Kinect frame (X left, Y up, Z forward).
AZURE_TO_KINECT = np.diag([-1.0, -1.0, 1.0])


_JOINT_NAMES_KEY = re.compile(r'"joint_names"\s*:\s*')


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


class _Frames:
    """The per-frame part of the reader: follows one body and keeps one joint of it, frame by frame.

    ``add`` raises the reader's RecordingError for a malformed frame; ``collect`` keeps the first
    one instead (see :meth:`collect`) so that a streamed file reports document-level faults first.
    """

    def __init__(self, source: str, joint: str, j: int, followed):
        self.source, self.joint, self.j, self.followed = source, joint, j, followed
        self.times, self.points, self.tracked = [], [], []
        self.error: RecordingError | None = None

    def add(self, k: int, entry) -> None:
        source = self.source
        try:
            stamp = entry["timestamp_usec"]
            bodies = entry.get("bodies", [])
        except (KeyError, TypeError, IndexError, AttributeError) as exc:
            raise RecordingError(f"{source}: frame {k} has no valid 'timestamp_usec' ({exc!r})") from None
        if not _is_number(stamp):
            raise RecordingError(f"{source}: frame {k}: 'timestamp_usec' must be a number, got {shown(stamp)}")
        try:
            self.times.append(float(stamp) * 1e-6)
        except OverflowError:
            raise RecordingError(f"{source}: frame {k}: 'timestamp_usec' {stamp} is too large") from None
        if not isinstance(bodies, list):
            raise RecordingError(f"{source}: frame {k}: 'bodies' must be a list of bodies, got "
                                 f"{type(bodies).__name__} {shown(bodies)}")
        chosen = None
        for b, candidate in enumerate(bodies):
            if not isinstance(candidate, dict):
                raise RecordingError(f"{source}: frame {k}: bodies[{b}] must be an object with "
                                     f"'body_id' and 'joint_positions', got {type(candidate).__name__} "
                                     f"{shown(candidate)}")
            if chosen is None and (self.followed is None or candidate.get("body_id") == self.followed):
                chosen = candidate
        if chosen is not None and self.followed is None:
            self.followed = chosen.get("body_id")  # follow the first body seen from then on
        point, ok = [np.nan] * 3, False
        if chosen is not None:
            point, ok = self._joint(k, chosen), True
        self.points.append(point)
        self.tracked.append(ok)

    def _joint(self, k: int, body: dict) -> list:
        joints, j, joint = body.get("joint_positions"), self.j, self.joint
        if not isinstance(joints, list) or len(joints) <= j:
            raise RecordingError(f"{self.source}: frame {k}: body {body.get('body_id')} has no "
                                 f"position for joint {joint!r} (index {j})")
        value = joints[j]
        if not isinstance(value, (list, tuple, np.ndarray)) or not all(_is_number(v) for v in value):
            raise RecordingError(f"{self.source}: frame {k}: joint {joint!r} position "
                                 f"{shown(value)} is not three numbers")
        if len(value) != 3:
            raise RecordingError(f"{self.source}: frame {k}: joint {joint!r} position has "
                                 f"{len(value)} values, expected 3")
        try:
            return [float(v) for v in value]
        except OverflowError:
            raise RecordingError(f"{self.source}: frame {k}: joint {joint!r} position {shown(value)} is "
                                 "too large for a float") from None

    def collect(self, k: int, entry) -> None:
        """Like :meth:`add`, but keep the first frame error and ignore the frames after it."""
        if self.error is None:
            try:
                self.add(k, entry)
            except RecordingError as exc:
                self.error = exc

    def finish(self, scale: float, units: str) -> pd.DataFrame:
        if self.error is not None:
            raise self.error
        positions = np.asarray(self.points, dtype=float).reshape(-1, 3) * scale
        return finish(self.times, positions @ AZURE_TO_KINECT.T, self.tracked, self.source, units)


def _joint_index(names, joint, source) -> int:
    if names is None:
        names = AZURE_JOINT_NAMES
    if not isinstance(names, (list, tuple)) or not all(isinstance(n, str) for n in names):
        raise RecordingError(f"{source}: 'joint_names' must be a list of joint name strings, got "
                             f"{type(names).__name__} {str(names)[:60]!r}")
    if not isinstance(joint, str) or joint not in names:
        raise RecordingError(f"{source}: unknown joint {joint!r}; the file names {len(names)} joints, "
                             f"e.g. {list(names)[:4]} … (Azure names such as 'WRIST_RIGHT')")
    return list(names).index(joint)


def _followed(body, source):
    if isinstance(body, str) and body == "first":
        return None
    if isinstance(body, (bool, np.bool_)) or not isinstance(body, (int, np.integer)):
        raise InputError(f"{source}: body must be 'first' or an integer body_id, got {body!r}")
    return int(body)


def _header(document, frames_is_list, source, joint, body, units):
    """The document-level checks, in the reader's order: (scale, joint index, followed body)."""
    scale = length_scale(units, source)
    if not isinstance(document, dict) or "frames" not in document:
        raise RecordingError(f"{source}: not an Azure Kinect body-tracking document (no 'frames' list)")
    j = _joint_index(document.get("joint_names"), joint, source)
    if not frames_is_list:
        raise RecordingError(f"{source}: 'frames' must be a list")
    return scale, j, _followed(body, source)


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

    Examples
    --------
    >>> frames = [{"timestamp_usec": 33333 * k, "bodies": [{"body_id": 1,
    ...            "joint_positions": [[100.0, -200.0, 2500.0 + k]]}]} for k in range(3)]
    >>> read_azure_document({"joint_names": ["WRIST_RIGHT"], "frames": frames}).round(4)
            t    x    y      z  tracked
    0  0.0000 -0.1  0.2  2.500     True
    1  0.0333 -0.1  0.2  2.501     True
    2  0.0667 -0.1  0.2  2.502     True
    """
    frames = document.get("frames") if isinstance(document, dict) else None
    scale, j, followed = _header(document, isinstance(frames, list), source, joint, body, units)
    reader = _Frames(source, joint, j, followed)
    for k, entry in enumerate(frames):
        reader.add(k, entry)
    return reader.finish(scale, units)


def _guess_joint_index(text: str, joint) -> int:
    """The joint's index in the file's ``joint_names`` if the list is easy to find, else in the SDK's list.

    A guess, checked against the parsed document afterwards (a wrong guess costs a second pass).
    """
    decoder = json.JSONDecoder()
    for at in (text.find('"joint_names"'), text.rfind('"joint_names"')):
        match = _JOINT_NAMES_KEY.match(text, at) if at >= 0 else None
        if match is None:
            continue
        try:
            names, _ = decoder.raw_decode(text, match.end())
        except (ValueError, RecursionError):
            continue
        if isinstance(names, list) and joint in names:
            return names.index(joint)
    return AZURE_JOINT_NAMES.index(joint) if joint in AZURE_JOINT_NAMES else 0


def _stream(text: str, path, joint: str, j: int, followed):
    """One streaming pass over the file: (document, streamed, the last 'frames' array's reader)."""
    readers = []
    try:
        document, streamed = parse_streaming(
            text, "frames", lambda k, entry: readers[-1].collect(k, entry),
            on_start=lambda: readers.append(_Frames(str(path), joint, j, followed)))
    except json.JSONDecodeError as exc:
        raise RecordingError(f"{path}: not valid JSON (truncated?) — {exc.msg} at line {exc.lineno}, "
                             f"column {exc.colno}") from None
    except JSONLimitError as exc:
        raise RecordingError(f"{path}: the JSON cannot be read: {exc}") from None
    return document, streamed, (readers[-1] if streamed else None)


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
        Missing, empty, truncated or too deeply nested file, unknown joint, bad
        timestamps, NaN coordinates or implausible magnitudes; the message names the file.

    Examples
    --------
    >>> from pathlib import Path
    >>> import cpnet_lab
    >>> path = Path(cpnet_lab.__file__).parents[1] / "tests/data/recordings/reach_azure.json"
    >>> frame = read_azure_json(path)
    >>> len(frame), int(frame["tracked"].sum()), frame.loc[0, ["x", "y", "z"]].round(3).tolist()
    (75, 73, [-0.2, -0.1, 2.5])
    """
    text = read_text(path)
    source = str(path)
    try:
        followed = _followed(body, source)
    except InputError:
        followed = None                 # reported after the document-level checks, as for a document
    guess = _guess_joint_index(text, joint)
    document, streamed, reader = _stream(text, path, joint, guess, followed)
    if not streamed:
        return read_azure_document(document, source=source, joint=joint, body=body, units=units)
    scale, j, followed = _header(document, True, source, joint, body, units)
    if j != guess:                      # the file's joint_names put the joint elsewhere: stream again
        reader = _stream(text, path, joint, j, followed)[2]
    return reader.finish(scale, units)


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
