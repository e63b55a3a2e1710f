"""The virtual subject and Kinect of the synthetic recordings: skeleton, camera, noise, JSON layout.

Used by :mod:`cpnet_lab.synthetic.simulate` (see its docstring for the protocol).

Examples
--------
>>> from cpnet_lab.synthetic.sensor import rest_wrist
>>> rest_wrist().round(4).tolist()
[0.0, 0.0, -0.5535]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cpnet_lab import arm
from cpnet_lab.recordings import readers as recording

__all__ = ["FPS", "DEFAULT_TARGET", "KinectPlacement", "KinectNoise", "NO_NOISE", "rest_wrist"]

#: Kinect frame rate, Hz.
FPS = 30
#: Default reach target in the shoulder frame (x forward, y left, z up), metres: in front of the
#: chest, 0.49 m from D0.
DEFAULT_TARGET = np.array([0.38, 0.05, -0.25])


# --- the subject and the sensor -------------------------------------------------------------------


@dataclass(frozen=True)
class KinectPlacement:
    """Where the virtual Kinect stands relative to the subject.

    The subject faces the camera. Attributes are metres.

    Attributes
    ----------
    distance : float
        From the lens to the subject's frontal (shoulder) plane, along the optical axis.
    camera_height : float
        Lens height above the floor; the camera is level (no tilt).
    shoulder_height : float
        Right-shoulder joint centre above the floor (0.818 × 175 cm).
    shoulder_offset : float
        Right shoulder's distance to the subject's right of the optical axis
        (the camera is centred on the subject's midline).
    """

    distance: float = 2.5
    camera_height: float = 1.2
    shoulder_height: float = 1.43
    shoulder_offset: float = 0.19

    @property
    def shoulder_in_camera(self) -> np.ndarray:
        """The right shoulder in the paper's Kinect frame (X left of the sensor, Y up, Z forward), m."""
        return np.array([self.shoulder_offset, self.shoulder_height - self.camera_height, self.distance])

    #: Rotation shoulder frame → Kinect frame: subject forward = −Z, subject left = −X, up = +Y; the
    #: transpose of :data:`cpnet_lab.recordings.readers.ARM_FROM_KINECT` (the subject faces the sensor).
    rotation = recording.ARM_FROM_KINECT.T

    def to_camera(self, points) -> np.ndarray:
        """Shoulder-frame points → paper's Kinect frame.

        Parameters
        ----------
        points : array_like, shape (n, 3) or (3,)
            Points in the shoulder frame (x forward, y left, z up), metres.

        Returns
        -------
        numpy.ndarray, same shape as ``points``
            The points in the paper's Kinect frame (X left, Y up, Z forward), metres.
        """
        return np.asarray(points, dtype=float) @ self.rotation.T + self.shoulder_in_camera

    def to_shoulder(self, points) -> np.ndarray:
        """Paper's Kinect frame → shoulder frame (the inverse of :meth:`to_camera`).

        Parameters
        ----------
        points : array_like, shape (n, 3) or (3,)
            Points in the paper's Kinect frame (X left, Y up, Z forward), metres.

        Returns
        -------
        numpy.ndarray, same shape as ``points``
            The points in the shoulder frame (x forward, y left, z up), metres.
        """
        return (np.asarray(points, dtype=float) - self.shoulder_in_camera) @ self.rotation


@dataclass(frozen=True)
class KinectNoise:
    """Kinect-like measurement error and tracking loss (metres, per axis of the Kinect frame).

    Defaults give ≈ 2.9 cm RMS 3-D error, within the paper's 1.5–3 cm at 2–3 m.
    """

    offset_sd: float = 0.015
    drift_sd: float = 0.004
    drift_time_constant: float = 0.5
    jitter_sd: tuple = (0.005, 0.005, 0.008)
    spike_probability: float = 0.01
    spike_sd: float = 0.04
    dropout_probability: float = 0.02
    burst_probability: float = 0.004
    burst_frames: tuple = (2, 5)

    def rms_error(self) -> float:
        """Expected RMS 3-D error of a wrist sample, spikes included.

        Returns
        -------
        float
            sqrt(Σ over the three axes of offset² + drift² + jitter² + p_spike · spike²), metres.
        """
        per_axis = [self.offset_sd ** 2 + self.drift_sd ** 2 + j ** 2 + self.spike_probability * self.spike_sd ** 2
                    for j in self.jitter_sd]
        return float(np.sqrt(sum(per_axis)))


NO_NOISE = KinectNoise(0.0, 0.0, 0.5, (0.0, 0.0, 0.0), 0.0, 0.0, 0.0, 0.0)

# Static joints in the shoulder frame (x forward, y left, z up), metres; midline at y = 0.19.
_STATIC = {
    "PELVIS": (0.0, 0.19, -0.50), "SPINE_NAVEL": (0.0, 0.19, -0.32), "SPINE_CHEST": (0.0, 0.19, -0.12),
    "NECK": (0.0, 0.19, 0.10), "CLAVICLE_LEFT": (0.0, 0.23, 0.04), "SHOULDER_LEFT": (0.0, 0.38, 0.0),
    "ELBOW_LEFT": (0.0, 0.40, -0.283), "WRIST_LEFT": (0.0, 0.41, -0.553), "HAND_LEFT": (0.0, 0.41, -0.60),
    "HANDTIP_LEFT": (0.0, 0.41, -0.64), "THUMB_LEFT": (0.03, 0.41, -0.60), "CLAVICLE_RIGHT": (0.0, 0.15, 0.04),
    "SHOULDER_RIGHT": (0.0, 0.0, 0.0), "HIP_LEFT": (0.0, 0.28, -0.55), "KNEE_LEFT": (0.0, 0.28, -0.98),
    "ANKLE_LEFT": (0.0, 0.28, -1.37), "FOOT_LEFT": (0.12, 0.28, -1.42), "HIP_RIGHT": (0.0, 0.10, -0.55),
    "KNEE_RIGHT": (0.0, 0.10, -0.98), "ANKLE_RIGHT": (0.0, 0.10, -1.37), "FOOT_RIGHT": (0.12, 0.10, -1.42),
    "HEAD": (0.02, 0.19, 0.25), "NOSE": (0.11, 0.19, 0.24), "EYE_LEFT": (0.09, 0.22, 0.27),
    "EAR_LEFT": (0.0, 0.27, 0.25), "EYE_RIGHT": (0.09, 0.16, 0.27), "EAR_RIGHT": (0.0, 0.11, 0.25),
}
_PARENT = (None, 0, 1, 2, 2, 4, 5, 6, 7, 8, 7, 2, 11, 12, 13, 14, 15, 14, 0, 18, 19, 20, 0, 22, 23, 24,
           3, 26, 26, 26, 26, 26)


def _arm_lengths():
    return arm.UPPER_ARM_LENGTH, arm.FOREARM_LENGTH


def rest_wrist() -> np.ndarray:
    """D0 in the shoulder frame: the arm hanging straight down, (0, 0, -(L_u + L_f)), m."""
    upper, fore = _arm_lengths()
    return np.array([0.0, 0.0, -(upper + fore)])



# --- the sensor --------------------------------------------------------------------------------


def _elbow(wrist):
    """Elbow positions (shoulder frame) for wrist positions: lowest, slightly outward, on the elbow circle."""
    upper, fore = _arm_lengths()
    d = np.linalg.norm(wrist, axis=1).clip(1e-9, upper + fore)
    axis = wrist / d[:, None]
    along = (upper ** 2 - fore ** 2 + d ** 2) / (2 * d)
    radius = np.sqrt(np.clip(upper ** 2 - along ** 2, 0.0, None))
    hint = np.array([0.0, -0.3, -1.0])
    swivel = hint[None, :] - (axis @ hint)[:, None] * axis
    swivel /= np.maximum(np.linalg.norm(swivel, axis=1), 1e-12)[:, None]
    return along[:, None] * axis + radius[:, None] * swivel


def _skeleton(wrist):
    """All 32 Azure joints (n, 32, 3) in the shoulder frame for wrist positions (n, 3)."""
    n = wrist.shape[0]
    joints = np.zeros((n, len(recording.AZURE_JOINT_NAMES), 3))
    for j, name in enumerate(recording.AZURE_JOINT_NAMES):
        if name in _STATIC:
            joints[:, j] = _STATIC[name]
    elbow = _elbow(wrist)
    forearm = wrist - elbow
    forearm /= np.maximum(np.linalg.norm(forearm, axis=1), 1e-12)[:, None]
    hand = arm.HAND_LENGTH
    index = {name: j for j, name in enumerate(recording.AZURE_JOINT_NAMES)}
    joints[:, index["ELBOW_RIGHT"]] = elbow
    joints[:, index["WRIST_RIGHT"]] = wrist
    joints[:, index["HAND_RIGHT"]] = wrist + 0.5 * hand * forearm
    joints[:, index["HANDTIP_RIGHT"]] = wrist + hand * forearm
    joints[:, index["THUMB_RIGHT"]] = wrist + 0.4 * hand * forearm + np.array([0.03, 0.0, 0.0])
    return joints


def _measure(camera_joints, noise: KinectNoise, rng):
    """Add Kinect-like error to (n, J, 3) camera-frame joints; return (noisy, tracked)."""
    n, count, _ = camera_joints.shape
    offset = rng.normal(0.0, noise.offset_sd, size=(1, count, 3))
    drift = np.zeros((n, count, 3))
    phi = np.exp(-1.0 / (FPS * noise.drift_time_constant))
    drift[0] = rng.normal(0.0, noise.drift_sd, size=(count, 3))
    shocks = rng.normal(0.0, noise.drift_sd * np.sqrt(1 - phi ** 2), size=(n, count, 3))
    for k in range(1, n):
        drift[k] = phi * drift[k - 1] + shocks[k]
    jitter = rng.normal(0.0, 1.0, size=(n, count, 3)) * np.asarray(noise.jitter_sd)[None, None, :]
    noisy = camera_joints + offset + drift + jitter
    wrist_chain = [recording.AZURE_JOINT_NAMES.index(name) for name in
                   ("WRIST_RIGHT", "HAND_RIGHT", "HANDTIP_RIGHT", "THUMB_RIGHT")]
    spikes = rng.random(n) < noise.spike_probability
    kicks = rng.normal(0.0, noise.spike_sd, size=(n, 3))
    for j in wrist_chain:
        noisy[spikes, j] += kicks[spikes]
    tracked = rng.random(n) >= noise.dropout_probability
    burst_starts = np.flatnonzero(rng.random(n) < noise.burst_probability)
    lengths = rng.integers(noise.burst_frames[0], noise.burst_frames[1] + 1, size=burst_starts.size)
    for s, length in zip(burst_starts, lengths):
        tracked[s:s + length] = False
    return noisy, tracked


def _document(times, camera_joints, tracked, name: str, pattern: str, seed: int):
    """The Azure Kinect offline_processor JSON structure (mm, depth-camera axes)."""
    azure = camera_joints @ recording.AZURE_TO_KINECT.T * 1000.0  # the map is its own inverse
    bones = [[recording.AZURE_JOINT_NAMES[p], recording.AZURE_JOINT_NAMES[j]]
             for j, p in enumerate(_PARENT) if p is not None]
    frames = []
    for k, t in enumerate(times):
        stamp = 1_000_000 + int(round(t * 1e6))
        if not tracked[k]:
            frames.append({"bodies": [], "frame_id": k, "num_bodies": 0, "timestamp_usec": stamp})
            continue
        positions = [[round(float(v), 2) for v in joint] for joint in azure[k]]
        frames.append({"bodies": [{"body_id": 1, "joint_positions": positions}], "frame_id": k,
                       "num_bodies": 1, "timestamp_usec": stamp})
    return {
        "k4abt_sdk_version": "synthetic (cpnet_lab.synthetic.simulate; not a real Azure Kinect recording)",
        "source_file": f"{name}.mkv (none: simulated)",
        "synthetic": {"generator": "cpnet_lab.synthetic.simulate.simulate_reach", "pattern": pattern, "seed": seed,
                      "note": "SYNTHETIC DATA: minimum-jerk reach of a virtual subject seen by a virtual "
                              "Kinect; joint_orientations are not simulated"},
        "joint_names": list(recording.AZURE_JOINT_NAMES),
        "bone_list": bones,
        "frames": frames,
    }
