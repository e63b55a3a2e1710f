"""Synthetic Kinect recordings of the paper's reaching protocol (§2.3) — documented, seeded.

The paper's recordings were never published.  This generator produces
recordings that follow its protocol, so the series runs out of the box:

* **subject** — one right-handed male, 175 cm, right arm of
  :data:`cpnet_lab.arm.kinematics.HUMAN_ARM` (upper arm + forearm =
  :data:`~cpnet_lab.arm.kinematics.UPPER_ARM_LENGTH` +
  :data:`~cpnet_lab.arm.kinematics.FOREARM_LENGTH` ≈ 0.5535 m), shoulder still;
* **motion** — rest with the arm hanging (D0), a reach of 3.9 s of motion
  (3.2 s of it above the chain's speed threshold in the noise-free plan), rest at the target; start
  and end at zero velocity.  The path is minimum jerk (Flash & Hogan 1985)
  through via points at fixed times — a piecewise quintic solved exactly — in
  three parts: a short onset from rest that reaches a set speed just as the
  chain's speed threshold is to detect the start, the body through the nine
  passing points at the instants the chain will resample, and a short offset
  to rest at the target (see :func:`plan_reach` for how the detected start and
  end are made to fall on planned frames);
* **reachability** — every sample is checked against the arm: the geometric
  shell ``|L_u − L_f| … L_u + L_f`` around the shoulder and position IK with
  :func:`cpnet_lab.arm.kinematics.solve_ik` within the joint limits;
* **sensor** — a virtual Kinect 2.5 m in front of the subject (2–3 m is where
  the paper quotes its best precision, 1.5–3 cm), lens 1.2 m above the floor,
  level, facing the subject, centred on the subject's midline; 30 Hz; error =
  a constant per-recording offset (σ 1.5 cm per axis) + slow pose-dependent
  drift (σ 0.4 cm, 0.5 s) + white jitter (σ 0.5 cm, 0.8 cm along the depth
  axis) + rare spikes (1 % of frames, σ 4 cm, "wrist shaking") — about 2.9 cm
  RMS 3-D error — and untracked frames (2 % single frames, rare 2–5 frame
  bursts), written as Azure Kinect Body Tracking JSON (``offline_processor``
  layout; millimetres, depth-camera axes X right / Y down / Z forward; joint
  orientations are not simulated and omitted).

:func:`simulate_reach` can be asked for a pattern and guarantees it: the
planner places the passing points on the requested sides of the Fig. 5
reference *for the reach the default chain will detect*, and the generator
runs the chain (:func:`cpnet_lab.recordings.preprocessing.process_frame`) on every noisy
candidate and keeps the first whose encoding is the pattern, drawing fresh
noise (deterministically, from ``seed``) otherwise.  All 512 patterns are
realised (``benchmarks/bench_roundtrip.py``).

What is guaranteed, and what is only measured:

* **noise-free plan** (:attr:`ReachPlan.clean_trajectory`, the chain run on the
  true wrist): guaranteed detected exactly at the planned frames — start at
  ``rest_before`` (1.2 s), end ``duration`` (3.2 s) later — and encoding to the
  pattern; every passing point is aimed at ≥ 0.8 × ``margin`` × |target|/10
  (≈ 1.75 cm for the default target) on its side, which the best plan need not
  reach (over all 512 patterns the smallest |bit margin| is 15.9–21.7 mm);
* **after noise** (the written recording, :attr:`SimulatedRecording.trajectory`):
  only the encoding is guaranteed — noise is redrawn until the default chain
  encodes the pattern.  The detected duration and the margins move with the
  noise and are measured, not guaranteed: over the 13 committed recordings of
  ``data/raw`` the detected duration is 2.80–3.40 s (learn10_T9 2.80 s,
  fig4_T1 2.97 s) and the smallest |bit margin| 0.8–15.3 mm, after 1–5 noise
  draws; over all 512 patterns at seed 1 the duration is 2.90–3.40 s (median
  3.23 s), the detected start 1.10–1.37 s, the smallest |bit margin| 0.2–20.3 mm
  (median 9.1 mm) and a third of the patterns needed more than one draw (at
  most 3).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from cpnet_lab.recordings import encoding
from cpnet_lab.arm import kinematics
from cpnet_lab import paths
from cpnet_lab.recordings import preprocessing
from cpnet_lab.recordings import readers as recording
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError, RecordingError
from cpnet_lab.rng import make_rng

__all__ = [
    "FPS",
    "KinectPlacement",
    "KinectNoise",
    "DEFAULT_TARGET",
    "ReachPlan",
    "SimulatedRecording",
    "minimum_jerk_through",
    "plan_reach",
    "arm_reachable",
    "simulate_reach",
    "write_recordings",
    "sha256",
    "ERRATA",
]

#: Kinect frame rate, Hz.
FPS = 30
#: Default reach target in the shoulder frame (x forward, y left, z up), metres: in front of the
#: chest, 0.49 m from D0.
DEFAULT_TARGET = np.array([0.38, 0.05, -0.25])

ERRATA = (
    Erratum(
        key="simulate-synthetic-recordings",
        where="§2.3 (data acquisition), Fig. 3–4, Table 1",
        kind="reconstruction",
        paper="One subject's Kinect reaches (3–4 s, shoulder still, zero velocity at both ends); the "
              "recordings were not published.",
        ours="Synthetic recordings from cpnet_lab.recordings.simulate: minimum-jerk reaches (Flash & Hogan 1985) "
             "with a via point, further via points at the passing instants where a requested pattern "
             "needs them, checked reachable by HUMAN_ARM, seen by a virtual Kinect at 2.5 m with "
             "≈2.9 cm RMS error and untracked frames, guaranteed to encode to the requested pattern "
             "through the default §2.3 chain.",
        why="Without the data the series can only run on recordings that follow the protocol; the "
            "generator is documented and seeded so every number downstream is reproducible.",
    ),
    Erratum(
        key="simulate-via-points",
        where="§2.3, 'the model can take any way to the point'",
        kind="reconstruction",
        paper="The subject reaches the same target along different ways (Fig. 4); no motion model.",
        ours="Minimum jerk through via points at fixed times (C4 piecewise quintic): the nine passing "
             "points are via points at the instants the default chain resamples, in the directions of a "
             "base path (one via point at mid-time, 4 cm off the straight line towards the shoulder), at "
             "the Fig. 5 reference distance ± margin (0.45 × |target|/10, sign from the pattern); radii are "
             "corrected until the chain, on the noise-free recording, sees every passing point at least "
             "0.8 margin on the requested side. Samples beyond the arm's length are pulled back onto the "
             "reach sphere.",
        why="A single via point gives four degrees of freedom, not enough for all 512 patterns; extra "
            "via points at fixed times keep the minimum-jerk character between them.",
    ),
    Erratum(
        key="simulate-planned-detection",
        where="§2.3 protocol ('started at zero velocity … ended at the target at zero velocity', 'three "
              "or four seconds') and the speed-threshold segmentation of cpnet_lab.recordings.readers",
        kind="reconstruction",
        paper="No rule for where a reach starts and ends; slow starts and finishes are what patterns such "
              "as 000010000 or 111101111 describe.",
        ours="The generator plans the segment the chain will detect: the detected start S and end E are "
             "fixed frames (1.2 s and 4.4 s), the passing instants S + (i/10)(E − S) are known in advance. "
             "The onset is a quintic from rest (D0) to edge_speed (0.12 m/s) in lead = 0.25 s, the offset a "
             "quintic from edge_speed to rest at the target in lag = 0.3 s; their times are found by "
             "bisection so that the chain detects exactly S and E (a few alternative edge profiles, "
             "EDGE_PROFILES, are tried in order when the first cannot be detected on time). Motion lasts "
             "3.7–4.0 s, of which 3.2 s are above the speed threshold; segmentation defaults unchanged. "
             "Guaranteed only for the noise-free plan: detection exactly at S and E (duration 3.2 s) and "
             "the encoding; its passing points are aimed at ≥ 0.8 margin (≈ 1.75 cm), measured "
             "15.9–21.7 mm over all 512 patterns. After Kinect noise only the encoding is guaranteed "
             "(noise is redrawn until it encodes): the detected duration of the 13 committed recordings "
             "is 2.80–3.40 s and their smallest bit margin 0.8–15.3 mm (all 512 patterns, seed 1: "
             "2.90–3.40 s, 0.2–20.3 mm).",
        why="With the speed threshold finding the ends, a slow start moves the detected start and with it "
            "every passing instant, so a plan must be made for the detected segment; a brisk onset and "
            "arrival make the threshold crossing sharp, so Kinect noise shifts it by at most a frame.",
    ),
)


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
    return kinematics.UPPER_ARM_LENGTH, kinematics.FOREARM_LENGTH


def rest_wrist() -> np.ndarray:
    """D0 in the shoulder frame: the arm hanging straight down, (0, 0, -(L_u + L_f)), m."""
    upper, fore = _arm_lengths()
    return np.array([0.0, 0.0, -(upper + fore)])


# --- minimum jerk ----------------------------------------------------------------------------------


#: j! / (j - d)! for derivative d (rows) of the power u^j (columns), j = 0..5.
_FALLING = np.array([[float(np.prod(np.arange(j - d + 1, j + 1))) if j >= d else 0.0 for j in range(6)]
                     for d in range(5)])


def minimum_jerk_through(knot_times, knot_points, start_velocity=None, end_velocity=None):
    """Minimum-jerk trajectory through points at fixed times, at rest at both ends (Flash & Hogan 1985).

    Minimising the integrated squared jerk with the positions fixed at the knot
    times and zero velocity and acceleration at the first and last knot gives a
    piecewise quintic, continuous up to the 4th derivative at interior knots.
    With two knots it is the classic ``10 s³ − 15 s⁴ + 6 s⁵`` reach.

    Parameters
    ----------
    knot_times : array_like, shape (m + 1,)
        Strictly increasing times, seconds.
    knot_points : array_like, shape (m + 1, d)
        Positions at those times, metres.
    start_velocity, end_velocity : array_like, shape (d,), optional
        Velocity (m/s) at the first and last knot; default zero (at rest). The
        acceleration there is always zero. With two knots and one velocity given
        this is the unique quintic joining rest to a moving state.

    Returns
    -------
    callable
        ``f(t) -> positions`` of shape ``(len(t), d)``; before the first knot it
        returns the first point, after the last the last point.
    """
    t = np.asarray(knot_times, dtype=float)
    p = np.asarray(knot_points, dtype=float)
    if t.ndim != 1 or p.ndim != 2 or p.shape[0] != t.shape[0] or t.shape[0] < 2:
        raise InputError(f"need knot_times (m+1,) and knot_points (m+1, d), got {t.shape}, {p.shape}")
    if np.any(np.diff(t) <= 0):
        raise InputError(f"knot times must increase strictly, got {t.tolist()}")
    m = t.shape[0] - 1
    h = np.diff(t)

    def row(u, derivative):
        powers = np.arange(6) - derivative
        return np.where(powers >= 0, _FALLING[derivative] * float(u) ** np.maximum(powers, 0), 0.0)

    a = np.zeros((6 * m, 6 * m))
    b = np.zeros((6 * m, p.shape[1]))
    r = 0
    ends = [np.zeros(p.shape[1]) if v is None else np.asarray(v, dtype=float).reshape(p.shape[1])
            for v in (start_velocity, end_velocity)]
    for d in range(3):  # start: position, velocity (zero = at rest), zero acceleration
        a[r, 0:6] = row(0.0, d)
        b[r] = p[0] if d == 0 else (ends[0] if d == 1 else 0.0)
        r += 1
    for d in range(3):  # end likewise
        a[r, 6 * (m - 1):6 * m] = row(h[-1], d)
        b[r] = p[-1] if d == 0 else (ends[1] if d == 1 else 0.0)
        r += 1
    for i in range(1, m):
        left, right = slice(6 * (i - 1), 6 * i), slice(6 * i, 6 * (i + 1))
        a[r, left] = row(h[i - 1], 0)
        b[r] = p[i]
        r += 1
        a[r, right] = row(0.0, 0)
        b[r] = p[i]
        r += 1
        for d in range(1, 5):
            a[r, left] = row(h[i - 1], d)
            a[r, right] = -row(0.0, d)
            r += 1
    coefficients = np.linalg.solve(a, b).reshape(m, 6, p.shape[1])

    def evaluate(times):
        times = np.atleast_1d(np.asarray(times, dtype=float))
        k = np.clip(np.searchsorted(t, times, side="right") - 1, 0, m - 1)
        u = np.clip(times, t[0], t[-1]) - t[k]
        powers = u[:, None] ** np.arange(6)[None, :]
        return np.einsum("nj,njd->nd", powers, coefficients[k])

    return evaluate


# --- planning a reach for a pattern --------------------------------------------------------------


@dataclass
class ReachPlan:
    """A noise-free reach in the shoulder frame and how it was built.

    Attributes
    ----------
    pattern : numpy.ndarray, shape (9,)
        Requested bits.
    times : numpy.ndarray, shape (n,)
        Frame times from the start of the recording, s.
    wrist : numpy.ndarray, shape (n, 3)
        Wrist in the shoulder frame, m.
    knot_times, knot_points : numpy.ndarray
        Via points of the minimum-jerk path (knot_points relative to D0, m).
    clean_trajectory : numpy.ndarray, shape (11, 3)
        What the default §2.3 chain makes of the noise-free recording.
    reach_start : float
        Time the reach starts (s).
    duration : float
        Planned reach duration ``E − S`` (s): what the chain detects on the noise-free
        recording, not on a noisy one (see the module docstring).
    """

    pattern: np.ndarray
    times: np.ndarray
    wrist: np.ndarray
    knot_times: np.ndarray
    knot_points: np.ndarray
    clean_trajectory: np.ndarray
    reach_start: float
    duration: float


def _frames_from_positions(times, camera_points, source="plan"):
    import pandas as pd

    frame = pd.DataFrame({"t": times - times[0], "x": camera_points[:, 0], "y": camera_points[:, 1],
                          "z": camera_points[:, 2], "tracked": np.ones(len(times), dtype=bool)})
    frame.attrs["source"] = source
    return frame


def _pipeline(frame, options):
    return preprocessing.process_frame(frame, **options)


def _inside_reach(wrist: np.ndarray) -> np.ndarray:
    """Pull wrist positions (shoulder frame) beyond the arm's length back onto the reach sphere."""
    upper, fore = _arm_lengths()
    reach = upper + fore
    distance = np.linalg.norm(wrist, axis=1)
    scale = np.where(distance > reach, reach / np.maximum(distance, 1e-12), 1.0)
    return wrist * scale[:, None]


def _detected(times, wrist, placement, options):
    """The default chain's reach segment of a noise-free shoulder-frame wrist path."""
    frame = _frames_from_positions(times, placement.to_camera(wrist))
    return recording.segment_reach(recording.drop_untracked(frame),
                                   **{k: options[k] for k in _SEGMENT_OPTIONS if k in options})


_SEGMENT_OPTIONS = ("speed_threshold", "speed_fraction", "min_moving_frames", "smoothing_radius")


def _solve_monotone(detect, want_frame, low, high, increasing, rounds=20):
    """Bisection for ``x`` in [low, high] at which the integer ``detect(x)`` equals ``want_frame``.

    ``detect`` is monotone in ``x`` (non-decreasing if ``increasing``, else non-increasing) and
    changes by one frame at a time. Returns ``(x, frame)`` of the closest try.
    """
    best = None
    for _ in range(rounds):
        x = 0.5 * (low + high)
        frame = detect(x)
        if best is None or abs(frame - want_frame) < abs(best[1] - want_frame):
            best = (x, frame)
        if frame == want_frame:
            break
        if (frame < want_frame) == increasing:
            low = x
        else:
            high = x
    return best


#: Onset/offset profiles tried in order by :func:`plan_reach`: (edge_speed m/s, lead s, lag s).
EDGE_PROFILES = ((0.12, 0.25, 0.3), (0.16, 0.25, 0.3), (0.12, 0.4, 0.4), (0.1, 0.4, 0.4),
                 (0.16, 0.25, 0.4), (0.12, 0.25, 0.4), (0.2, 0.25, 0.3), (0.14, 0.3, 0.35),
                 (0.14, 0.25, 0.25))


def plan_reach(pattern, target=DEFAULT_TARGET, duration: float = 3.2, rest_before: float = 1.2,
               rest_after: float = 1.0, bulge: float = 0.04, margin: float = 0.45,
               placement: KinectPlacement = KinectPlacement(), pipeline_options: dict | None = None,
               iterations: int = 12, edge_profiles=EDGE_PROFILES) -> ReachPlan:
    """Plan a noise-free minimum-jerk reach whose §2.3 encoding is ``pattern``.

    The planner knows the chain, so it plans the reach *the chain will detect*:
    the detected start ``S`` is the frame at ``rest_before`` and the detected
    end ``E`` the frame ``duration`` later; the nine passing instants are then
    known in advance, ``τ_i = S + (i/10)(E − S)``.  The path is minimum jerk
    (:func:`minimum_jerk_through`) through knots at fixed times: at rest at D0
    at the onset ``S − lead``, a knot at ``S``, the nine passing points at
    ``τ_i``, a knot at ``E`` and at rest at the target at ``E + lag``:

    1. directions: the base path, minimum jerk from D0 to the target through one
       via point at mid-time ``bulge`` metres off the straight line towards the
       shoulder, gives the direction of each passing point from D0;
    2. radii: each passing point's distance from D0 is the Fig. 5 reference
       (i/10)|target| ± ``margin`` × |target|/10, the sign from the pattern;
    3. onset and offset: how far the wrist has got at ``S`` (a fraction of the
       first passing point's distance) is found by bisection so that the chain's
       speed threshold detects the start exactly at frame ``S`` (the further it
       has got, the earlier the detected start); how far it still has to go at
       ``E`` likewise for the detected end;
    4. the noise-free recording is run through the default §2.3 chain and every
       radius corrected by what it misses against the chain's own target (the
       filtered wrist at ``E``); steps 3–4 repeat until the chain detects
       exactly ``[S, E]`` and every passing point lies at least ``0.8 margin``
       on the requested side.

    Constraints (recorded in :data:`ERRATA`): the wrist rests at D0 for
    ``rest_before − lead`` s, moves for ``duration + lead + lag`` s (3.9 s with
    the defaults: the protocol's "three or four seconds"; the speed threshold
    does not count the slow ``lead`` and ``lag`` tails) and rests at the target
    afterwards; samples beyond the arm's length are pulled back onto the reach
    sphere; :func:`simulate_reach` checks the path with :func:`arm_reachable`.

    Parameters
    ----------
    pattern : str or array_like of 9 bits
        Requested Fig. 5 code, e.g. ``"000000111"``.
    target : array_like, shape (3,)
        Target wrist position in the shoulder frame, m.
    duration : float
        Reach duration ``E − S`` the chain detects on the *noise-free* recording, s
        (protocol: 3–4 s). After noise the detected duration varies (2.80–3.40 s over
        the committed recordings); see the module docstring.
    rest_before : float
        Time of the detected start ``S`` from the start of the recording, s.
    rest_after : float
        Recording time after the detected end ``E``, s.
    bulge : float
        Offset of the base path's via point from the straight line, m.
    margin : float
        Wanted |Q − Q_reference| of every passing point, as a fraction of the
        reference spacing |target| / 10.
    placement : KinectPlacement
        Virtual camera (the chain runs in the camera frame).
    pipeline_options : dict, optional
        Options of :func:`cpnet_lab.recordings.preprocessing.process_frame` the plan is made for.
    iterations : int
        Rounds of steps 3–4.
    edge_profiles : sequence of (edge_speed, lead, lag)
        Onset/offset profiles tried in order (default :data:`EDGE_PROFILES`): the
        wrist leaves D0 at rest and reaches ``edge_speed`` (m/s) ``lead`` s later
        near ``S``; it leaves the body of the path at ``edge_speed`` near ``E``
        and comes to rest at the target ``lag`` s later. The first profile whose
        plan the chain detects on time with the required margin is used.

    Returns
    -------
    ReachPlan

    Raises
    ------
    InputError
        Bad arguments, or no plan encodes to the pattern.
    """
    bits = encoding.string_to_pattern(pattern) if isinstance(pattern, str) else encoding._bits(pattern)
    if not 1.0 <= duration <= 6.0:
        raise InputError(f"reach duration {duration} s is outside 1–6 s (protocol: 3–4 s)")
    for edge_speed, lead, lag in edge_profiles:
        if not 0.05 <= edge_speed <= 0.5 or not 0.1 <= lead <= 0.5 or not 0.1 <= lag <= 0.5:
            raise InputError(f"edge profile {(edge_speed, lead, lag)}: need edge_speed in 0.05–0.5 m/s "
                             "and lead, lag in 0.1–0.5 s")
    if rest_before < 0.5 + 0.15 + max(p[1] for p in edge_profiles) or rest_after < 0.3 + max(p[2] for p in edge_profiles):
        raise InputError("need rest_before >= lead + 0.65 s and rest_after >= lag + 0.3 s so that D0 and "
                         "the end of the reach can be found")
    if not 0.0 < margin < 1.0:
        raise InputError(f"margin {margin} must lie in (0, 1) (fraction of the reference spacing)")
    d0 = rest_wrist()
    goal = np.asarray(target, dtype=float) - d0
    length = float(np.linalg.norm(goal))
    if goal.shape != (3,) or length < 0.1:
        raise InputError(f"target {target} is {length:.3f} m from D0; a reach needs at least 0.1 m")
    options = dict(pipeline_options or {})
    direction = goal / length
    towards_shoulder = -d0 - np.dot(-d0, direction) * direction
    norm = np.linalg.norm(towards_shoulder)
    side = towards_shoulder / norm if norm > 1e-9 else np.array([0.0, 1.0, 0.0])
    base = minimum_jerk_through([0.0, duration / 2, duration],
                                [np.zeros(3), goal / 2 + bulge * side, goal])
    start_frame = int(round(rest_before * FPS))
    end_frame = start_frame + int(round(duration * FPS))
    times = np.arange(end_frame + int(round(rest_after * FPS)) + 1) / FPS
    start_t, end_t = float(times[start_frame]), float(times[end_frame])
    fractions = np.arange(1, 10) / 10
    want = np.where(bits == 1, 1.0, -1.0)
    instants = start_t + fractions * (end_t - start_t)
    natural = base(fractions * duration)
    radial = np.linalg.norm(natural, axis=1)
    directions = np.where(radial[:, None] > 1e-3, natural / np.maximum(radial, 1e-12)[:, None],
                          (direction + side) / np.linalg.norm(direction + side))
    via_r = (fractions + want * margin / 10) * length
    best = None
    for edge_speed, lead, lag in edge_profiles:
        found = _plan_edges(edge_speed, lead, lag, times, instants, start_t, end_t, start_frame, end_frame,
                            directions, via_r.copy(), goal, d0, want, fractions, margin, placement, options,
                            iterations)
        if found is not None and (best is None or found[0] > best[0]):
            best = found
        if best is not None and best[0] >= 0.8 * margin:
            break
    if best is None or best[0] <= 0:
        got = "the chain never detected the planned reach" if best is None else \
            f"best margin {best[0]:.2f} of the reference spacing"
        raise InputError(f"no noise-free reach encodes to {encoding.pattern_to_string(bits)} with target "
                         f"{np.round(target, 3).tolist()} ({got})")
    score, knots_t, knots_p, wrist, clean = best
    return ReachPlan(bits, times, wrist, knots_t, knots_p, clean, start_t, end_t - start_t)


def _plan_edges(edge_speed, lead, lag, times, instants, start_t, end_t, start_frame, end_frame, directions,
                via_r, goal, d0, want, fractions, margin, placement, options, iterations):
    """Steps 3–4 of :func:`plan_reach` for one edge profile: (score, knots_t, knots_p, wrist, trajectory)."""
    onset_shift, offset_shift = 0.1, -0.1

    def path_of(onset_shift, offset_shift, via_r):
        via = directions * np.maximum(via_r, 0.0)[:, None]
        approach = (goal - via[-1]) / max(float(np.linalg.norm(goal - via[-1])), 1e-9)
        v_start, v_end = edge_speed * directions[0], edge_speed * approach
        p_start, p_end = 0.5 * lead * v_start, goal - 0.5 * lag * v_end
        t_start, t_end = start_t + onset_shift, end_t + offset_shift
        onset = minimum_jerk_through([t_start - lead, t_start], [np.zeros(3), p_start], end_velocity=v_start)
        body = minimum_jerk_through(np.concatenate([[t_start], instants, [t_end]]),
                                    np.vstack([p_start, via, p_end]), v_start, v_end)
        offset = minimum_jerk_through([t_end, t_end + lag], [p_end, goal], start_velocity=v_end)
        path = np.where((times <= t_start)[:, None], onset(times),
                        np.where((times >= t_end)[:, None], offset(times), body(times)))
        knots_t = np.array([t_start - lead, t_start, *instants, t_end, t_end + lag])
        knots_p = np.vstack([np.zeros(3), p_start, via, p_end, goal])
        return knots_t, knots_p, _inside_reach(d0 + path)

    def start_of(shift):
        return _detected(times, path_of(shift, offset_shift, via_r)[2], placement, options).start

    def end_of(shift):
        return _detected(times, path_of(onset_shift, shift, via_r)[2], placement, options).end

    best = None
    for _ in range(iterations):
        onset_shift, _ = _solve_monotone(start_of, start_frame, -0.15, min(0.25, instants[0] - start_t - 0.05),
                                         increasing=True)
        offset_shift, _ = _solve_monotone(end_of, end_frame, max(-0.25, instants[-1] - end_t + 0.05), 0.15,
                                          increasing=True)
        knots_t, knots_p, wrist = path_of(onset_shift, offset_shift, via_r)
        processed = _pipeline(_frames_from_positions(times, placement.to_camera(wrist)), options)
        trajectory = processed.trajectory
        reach_len = float(np.linalg.norm(trajectory[-1]))
        reference = fractions * reach_len
        achieved = np.linalg.norm(trajectory[1:-1], axis=1)
        on_time = processed.segment.start == start_frame and processed.segment.end == end_frame
        score = float(np.min(want * (achieved - reference))) / (reach_len / 10)
        if on_time and (best is None or score > best[0]):
            best = (score, knots_t, knots_p, wrist, trajectory)
        if on_time and score >= 0.8 * margin:
            break
        desired = reference + want * margin * reach_len / 10
        via_r = via_r + (desired - achieved)
    return best


def arm_reachable(wrist, use_ik: bool = True, tolerance: float = 1e-6,
                  ik_residual: float = 1e-3) -> np.ndarray:
    """Which wrist positions the human arm can reach.

    Geometric test: the distance from the shoulder must lie in the shell from
    the inner radius (set by the elbow-flexion limit of
    :data:`~cpnet_lab.arm.kinematics.HUMAN_ARM`) to ``L_u + L_f``, each bound
    widened by ``tolerance``; with ``use_ik`` also position IK
    (:func:`cpnet_lab.arm.kinematics.solve_ik`, from q = 0, within all joint limits)
    must converge or leave a position residual of at most ``ik_residual``.

    Parameters
    ----------
    wrist : array_like, shape (n, 3) or (3,)
        Wrist positions in the shoulder frame (x forward, y left, z up), metres.
    use_ik : bool, optional
        Also require position IK within the joint limits (default True).
    tolerance : float, optional
        Slack on both radii of the geometric shell, metres (default 1e-6 m = 1 µm:
        only rounding; D0, the fully stretched arm, lies exactly on the outer radius).
    ik_residual : float, optional
        Largest accepted IK position error when the solver stops short, metres
        (default 1e-3 m = 1 mm: damped least squares can stall a fraction of a
        millimetre short near full extension; far below the Kinect's error).

    Returns
    -------
    numpy.ndarray, shape (n,), bool
        True where the position is reachable.

    Raises
    ------
    InputError
        ``wrist`` is not of shape (n, 3) or (3,), or holds NaN/inf.
    """
    given = np.asarray(wrist, dtype=float)
    if given.ndim not in (1, 2) or given.shape[-1] != 3 or not np.all(np.isfinite(given)):
        raise InputError(f"wrist must be finite positions of shape (n, 3) or (3,) in metres, got shape "
                         f"{given.shape}")
    wrist = given.reshape(-1, 3)
    upper, fore = _arm_lengths()
    elbow = kinematics.HUMAN_ARM.joints[2]
    inner_angle = np.pi - float(elbow.upper)  # largest flexion leaves this angle between the segments
    inner = np.sqrt(upper ** 2 + fore ** 2 - 2 * upper * fore * np.cos(inner_angle))
    distance = np.linalg.norm(wrist, axis=1)
    ok = (distance <= upper + fore + tolerance) & (distance >= inner - tolerance)
    if use_ik and ok.any():
        result = kinematics.solve_ik(kinematics.HUMAN_ARM, wrist, q0=np.zeros(kinematics.HUMAN_ARM.nq),
                                     tol=1e-4, seed=0)
        # near full extension (D0 itself is a singular, fully stretched pose) damped least squares
        # can stall a fraction of a millimetre short; ik_residual (1 mm) is far below the Kinect's error
        ok &= np.asarray(result.converged, dtype=bool) | (np.asarray(result.position_error) <= ik_residual)
    return ok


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
    hand = kinematics.HAND_LENGTH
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
        "k4abt_sdk_version": "synthetic (cpnet_lab.recordings.simulate; not a real Azure Kinect recording)",
        "source_file": f"{name}.mkv (none: simulated)",
        "synthetic": {"generator": "cpnet_lab.recordings.simulate.simulate_reach", "pattern": pattern, "seed": seed,
                      "note": "SYNTHETIC DATA: minimum-jerk reach of a virtual subject seen by a virtual "
                              "Kinect; joint_orientations are not simulated"},
        "joint_names": list(recording.AZURE_JOINT_NAMES),
        "bone_list": bones,
        "frames": frames,
    }


@dataclass
class SimulatedRecording:
    """A synthetic recording and everything known about it.

    Attributes
    ----------
    name : str
        Recording name (file stem).
    pattern : str
        The requested (and verified) 9-bit code.
    seed : int
        Seed it was made from.
    attempts : int
        Noise draws needed until the encoding matched (1 = first draw).
    document : dict
        Azure Kinect JSON structure.
    plan : ReachPlan
        The noise-free reach (true wrist in the shoulder frame).
    trajectory : numpy.ndarray, shape (11, 3)
        The default §2.3 chain's trajectory of this recording (encodes to ``pattern``).
    placement : KinectPlacement
        The virtual camera.
    """

    name: str
    pattern: str
    seed: int
    attempts: int
    document: dict
    plan: ReachPlan
    trajectory: np.ndarray
    placement: KinectPlacement = field(default_factory=KinectPlacement)

    def to_json(self) -> str:
        """The document as deterministic compact JSON text.

        Returns
        -------
        str
            Compact JSON of :attr:`document`, keys in insertion order, one trailing newline.
        """
        return json.dumps(self.document, separators=(",", ":"), sort_keys=False) + "\n"

    def write(self, path, overwrite: bool = False, allow_raw: bool = False) -> Path:
        """Write the JSON to ``path``; refuses to overwrite an existing file unless asked.

        Parameters
        ----------
        path : str or pathlib.Path
            Output file.
        overwrite : bool, optional
            Replace an existing file.
        allow_raw : bool, optional
            Allow ``path`` under :func:`cpnet_lab.paths.raw_dir` (immutable);
            only ``scripts/make_raw_data.py`` passes it.

        Returns
        -------
        pathlib.Path
            ``path``.

        Raises
        ------
        InputError
            ``path`` exists and ``overwrite`` is false, or lies under ``data/raw/``
            and ``allow_raw`` is false.
        """
        path = Path(path)
        _refuse_raw(path, allow_raw)
        if path.exists() and not overwrite:
            raise InputError(f"{path} exists; pass overwrite=True to replace it")
        path.write_text(self.to_json(), encoding="utf-8")
        return path


def simulate_reach(pattern, seed: int = 0, name: str = "reach", target=DEFAULT_TARGET,
                   duration: float = 3.2, noise: KinectNoise = KinectNoise(),
                   placement: KinectPlacement = KinectPlacement(), max_attempts: int = 50,
                   check_reachability: bool = True, pipeline_options: dict | None = None,
                   **plan_options) -> SimulatedRecording:
    """Simulate a Kinect recording of one reach whose §2.3 encoding is ``pattern`` — guaranteed.

    Parameters
    ----------
    pattern : str or array_like of 9 bits
        The wanted code, e.g. ``"000000111"``.
    seed : int
        Seed; the same arguments always give the same bytes.
    name : str
        Recording name stored in the document.
    target : array_like, shape (3,)
        Target in the shoulder frame, m.
    duration : float
        Reach duration (above the speed threshold) of the noise-free plan, s; the noisy
        recording's detected duration varies around it (see :func:`plan_reach` and the
        module docstring). Only the encoding is guaranteed after noise.
    noise : KinectNoise
        Sensor error model (``simulate.NO_NOISE`` for a clean recording).
    placement : KinectPlacement
        Virtual camera.
    max_attempts : int
        Noise draws tried before giving up.
    check_reachability : bool
        Verify the noise-free path with :func:`arm_reachable` (geometry + IK).
    pipeline_options : dict, optional
        Options of :func:`cpnet_lab.recordings.preprocessing.process_frame` under which the
        guarantee holds (default: the chain's defaults).
    **plan_options
        Passed to :func:`plan_reach` (``rest_before``, ``bulge``, ``margin`` ...).

    Returns
    -------
    SimulatedRecording

    Raises
    ------
    InputError
        Unreachable path, or no noise draw in ``max_attempts`` encodes to the pattern.
    """
    bits = encoding.string_to_pattern(pattern) if isinstance(pattern, str) else encoding._bits(pattern)
    code = encoding.pattern_to_string(bits)
    rng = make_rng(seed)
    plan = plan_reach(bits, target=target, duration=duration, placement=placement,
                      pipeline_options=pipeline_options, **plan_options)
    if check_reachability:
        sample = plan.wrist[::3]
        reachable = arm_reachable(sample)
        if not reachable.all():
            k = int(np.argmin(reachable))
            raise InputError(f"pattern {code}: wrist position {np.round(sample[k], 3).tolist()} m (shoulder "
                             f"frame, t = {plan.times[3 * k]:.2f} s) is not reachable by HUMAN_ARM")
    camera = placement.to_camera(_skeleton(plan.wrist).reshape(-1, 3)).reshape(len(plan.times), -1, 3)
    options = dict(pipeline_options or {})
    for attempt in range(1, max_attempts + 1):
        noisy, tracked = _measure(camera, noise, rng)
        document = _document(plan.times, noisy, tracked, name, code, seed)
        try:
            frame = recording.read_azure_document(document, source=f"{name} (simulated)")
            processed = preprocessing.process_frame(frame, **options)
        except RecordingError:
            continue
        if encoding.pattern_to_string(encoding.encode(processed.trajectory)) == code:
            return SimulatedRecording(name, code, seed, attempt, document, plan, processed.trajectory,
                                      placement)
    raise InputError(f"pattern {code}: no recording in {max_attempts} noise draws (seed {seed}) encodes "
                     "back to the pattern; lower the noise or raise margin")


def _refuse_raw(path: Path, allow_raw: bool) -> None:
    """Raise InputError if ``path`` is ``data/raw/`` or below it and ``allow_raw`` is false."""
    if allow_raw:
        return
    target, raw = Path(path).resolve(), paths.raw_dir().resolve()
    if target == raw or raw in target.parents:
        raise InputError(f"refusing to write {path}: data/raw/ ({raw}) is immutable; only "
                         "scripts/make_raw_data.py writes there (allow_raw=True)")


def sha256(path) -> str:
    """Hex SHA-256 of a file's bytes.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    str
        64 lowercase hex digits.
    """
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def write_recordings(patterns: Sequence, names: Sequence[str], seed: int, directory,
                     overwrite: bool = False, allow_raw: bool = False, **options) -> dict:
    """Simulate and write a named set of recordings as ``<directory>/<name>.json``.

    Recording ``k`` uses seed ``seed + k`` (so adding recordings at the end
    leaves the earlier files byte-identical).

    Parameters
    ----------
    patterns : sequence of str or bit arrays
        One 9-bit code per recording.
    names : sequence of str
        File stems, letters, digits, ``_`` and ``-``.
    seed : int
        Base seed.
    directory : str or pathlib.Path
        Existing output directory (``scripts/make_raw_data.py`` passes ``data/raw``).
    overwrite : bool
        Replace existing files (otherwise an existing file is an error).
    allow_raw : bool
        Allow ``directory`` to be :func:`cpnet_lab.paths.raw_dir` or below it
        (immutable); only ``scripts/make_raw_data.py`` passes it.
    **options
        Passed to :func:`simulate_reach`.

    Returns
    -------
    dict
        name → SimulatedRecording.
    """
    import re

    if len(patterns) != len(names):
        raise InputError(f"{len(patterns)} patterns but {len(names)} names")
    if len(set(names)) != len(names):
        raise InputError(f"recording names must be unique, got {list(names)}")
    bad = [n for n in names if not re.match(r"^[A-Za-z0-9][A-Za-z0-9_\-]*$", str(n))]
    if bad:
        raise InputError(f"recording names {bad} must be letters, digits, '_' or '-'")
    directory = Path(directory)
    _refuse_raw(directory, allow_raw)
    if not directory.is_dir():
        raise InputError(f"{directory} is not a directory")
    made = {}
    for k, (pattern, name) in enumerate(zip(patterns, names)):
        made[name] = simulate_reach(pattern, seed=seed + k, name=name, **options)
    for name, simulated in made.items():
        simulated.write(directory / f"{name}.json", overwrite=overwrite, allow_raw=allow_raw)
    return made
