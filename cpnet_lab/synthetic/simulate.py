"""Synthetic Kinect recordings of the paper's reaching protocol (§2.3) — documented, seeded.

The paper's recordings were never published.  This generator produces
recordings that follow its protocol, so the series runs out of the box:

* **subject** — one right-handed male, 175 cm, right arm of
  :data:`cpnet_lab.arm.HUMAN_ARM` (upper arm + forearm =
  :data:`~cpnet_lab.arm.UPPER_ARM_LENGTH` +
  :data:`~cpnet_lab.arm.FOREARM_LENGTH` ≈ 0.5535 m), shoulder still;
* **motion** — rest with the arm hanging (D0), a reach of about 2.9–3.1 s of
  motion (detected as 3.2 s by the chain's speed threshold in the noise-free plan),
  rest at the target; start and end at zero velocity.  The path is minimum jerk
  (Flash & Hogan 1985) through via points at fixed times — a piecewise quintic
  solved exactly — in three parts: a brief initial submovement from rest
  straight to the first passing point, the body through the other passing
  points at the instants the chain will resample, and a brief final submovement
  from the last passing point to rest at the target (a reach made of a primary
  movement and short corrective submovements: Meyer et al. 1988; see
  :func:`plan_reach` for how the detected start and end are made to fall on
  planned frames for every speed threshold of 0.04–0.06 m/s);
* **reachability** — every sample is checked against the arm: the geometric
  shell ``|L_u − L_f| … L_u + L_f`` around the shoulder and position IK with
  :func:`cpnet_lab.arm.solve_ik` within the joint limits;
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
  pattern; every passing point is aimed at ≥ 0.8 × its margin on its side
  (``margin`` × |target|/10 ≈ 2.2 cm, a slow first or last point
  :data:`~cpnet_lab.synthetic.plan.SUBMOVEMENTS` × |target|/10); the
  plan whose noise-free recording keeps the code best over the robustness grid
  is taken;
* **after noise** (the written recording, :attr:`SimulatedRecording.trajectory`):
  only the encoding is guaranteed — noise is redrawn until the default chain
  encodes the pattern (and, with ``accept_options`` and ``min_margin``, until
  every listed chain setting does with that margin, as ``scripts/make_raw_data.py``
  asks through :data:`cpnet_lab.synthetic.grid.ROBUST_ACCEPTANCE`:
  all 24 settings of the filter × radius × speed-threshold grid, 5 mm).  The
  noise itself is never reduced; the detected duration and the margins move
  with it and are measured, not guaranteed: ``data/raw/README.md`` states the
  detected durations, the margins over the grid and the noise draws each
  committed recording needed (measured by ``scripts/make_raw_data.py`` when it
  writes them).

The generator lives in three modules: :mod:`~cpnet_lab.synthetic.plan` (minimum
jerk, the planner, reachability), :mod:`~cpnet_lab.synthetic.sensor` (skeleton,
camera, noise, JSON layout) and this one (noise draws, acceptance, writing files).
"""

from __future__ import annotations

import copy
import hashlib
import json
import pickle
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from cpnet_lab import paths
from cpnet_lab.errata import Erratum
from cpnet_lab.errors import InputError, RecordingError
from cpnet_lab.recordings import encoding
from cpnet_lab.recordings import preprocessing
from cpnet_lab.recordings import readers as recording
from cpnet_lab.synthetic.plan import (  # noqa: F401  (re-exported)
    EDGE_PROFILES, ReachPlan, _frames_from_positions, arm_reachable, minimum_jerk_through, plan_reach,
)
from cpnet_lab.synthetic.sensor import (  # noqa: F401  (re-exported)
    DEFAULT_TARGET, FPS, NO_NOISE, KinectNoise, KinectPlacement, _arm_lengths, _document, _measure,
    _skeleton, rest_wrist,
)

#: Re-exported from the generator's two helper modules (tests and notebooks use them from here).
_REEXPORTED = (EDGE_PROFILES, _frames_from_positions, _arm_lengths)
from cpnet_lab.synthetic.grid import accepted
from cpnet_lab.rng import make_rng

__all__ = [
    "FPS",
    "KinectPlacement",
    "KinectNoise",
    "NO_NOISE",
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
                   accept_options: Sequence[dict] = (), min_margin: float = 0.0,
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
    accept_options : sequence of dict, optional
        Further option sets (e.g. :data:`cpnet_lab.synthetic.grid.FILTER_GRID`)
        under which a noise draw must also encode to the pattern.
    min_margin : float, optional
        Smallest |bit margin| (m) a draw must have under ``pipeline_options`` and every
        ``accept_options`` set (default 0: the encoding alone).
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
    if isinstance(min_margin, bool) or not isinstance(min_margin, (int, float)) or not 0 <= min_margin < 0.05:
        raise InputError(f"min_margin must be a number of metres in [0, 0.05), got {min_margin!r}")
    if isinstance(accept_options, (str, dict)) or not all(isinstance(o, dict) for o in accept_options):
        raise InputError(f"accept_options must be a sequence of option dicts, got {accept_options!r}")
    rng = make_rng(seed)
    plan = _planned(bits, target=target, duration=duration, placement=placement,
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
        if encoding.pattern_to_string(encoding.encode(processed.trajectory)) != code:
            continue
        if min_margin > 0 and float(np.abs(encoding.encoding_margins(processed.trajectory)).min()) < min_margin:
            continue
        if not accepted(frame, code, accept_options, min_margin):
            continue
        return SimulatedRecording(name, code, seed, attempt, document, plan, processed.trajectory,
                                  placement)
    raise InputError(f"pattern {code}: no recording in {max_attempts} noise draws (seed {seed}) encodes "
                     "back to the pattern; lower the noise or raise margin")


#: Noise-free plans already made in this process: :func:`plan_reach` is a pure function of its
#: arguments, and the same code is often simulated with several seeds (several subjects, the
#: same pattern in two recording sets); bounded, oldest dropped first.
_PLANS: "OrderedDict[bytes, ReachPlan]" = OrderedDict()
_PLANS_KEPT = 64


def _planned(bits, **arguments) -> ReachPlan:
    """:func:`plan_reach` of ``bits`` with ``arguments``, remembered for the last :data:`_PLANS_KEPT` calls.

    The caller gets its own copy, so changing a returned plan never changes a later one.
    """
    try:
        key = pickle.dumps((np.asarray(bits).tolist(), sorted(arguments.items(), key=lambda kv: kv[0])),
                           protocol=pickle.HIGHEST_PROTOCOL)
    except (pickle.PicklingError, TypeError, AttributeError):
        return plan_reach(bits, **arguments)            # an argument that cannot be a key: plan afresh
    if key not in _PLANS:
        _PLANS[key] = plan_reach(bits, **arguments)
        while len(_PLANS) > _PLANS_KEPT:
            _PLANS.popitem(last=False)
    _PLANS.move_to_end(key)
    return copy.deepcopy(_PLANS[key])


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


ERRATA = (
    Erratum(
        key="simulate-synthetic-recordings",
        where="§2.3 (data acquisition), Fig. 3–4, Table 1",
        kind="reconstruction",
        paper="One subject's Kinect reaches (3–4 s, shoulder still, zero velocity at both ends); the "
              "recordings were not published.",
        ours="Synthetic recordings from cpnet_lab.synthetic.simulate: minimum-jerk reaches (Flash & Hogan 1985) "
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
             "the Fig. 5 reference distance ± margin (0.45 × |target|/10, 0.3 for a slow first or last point; sign "
             "from the pattern); radii are "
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
             "The reach opens with a brief submovement, a quintic from rest (D0) straight to the first "
             "passing point, arriving at its instant with 0.3 × the speed towards the next one, and closes "
             "with a brief final submovement from the last passing point to rest at the target; their "
             "durations are found by bisection so that the chain detects exactly S and E, and inside the "
             "interval that does so the duration is chosen at which the speed thresholds 0.04 and 0.06 m/s "
             "detect the same frames. A slow first point (code starting with 0) or slow last point (ending "
             "with 1) is aimed at 0.3 of the reference spacing instead of 0.45, since the submovement "
             "must cover the distance at which the smoothed speed crosses the 0.04–0.06 m/s band (about "
             "20–30 mm of travel) before that instant. Of the candidate plans (SUBMOVEMENTS, then the "
             "older onset profiles EDGE_PROFILES) the first whose noise-free recording keeps its code with "
             "12 mm under the whole robustness grid is taken, else the best. Segmentation defaults "
             "unchanged. Guaranteed only for the noise-free plan: detection exactly at S and E (duration "
             "3.2 s) and the encoding. After Kinect noise only the encoding is guaranteed (noise is "
             "redrawn until it holds, for data/raw under all 24 settings of the robustness grid); "
             "data/raw/README.md states the measured durations and margins.",
        why="With the speed threshold finding the ends, a slow start moves the detected start and with it "
            "every passing instant, so a plan must be made for the detected segment. A creeping onset "
            "leaves the smoothed speed inside the 0.04–0.06 m/s band for many frames, so the threshold "
            "decides where the reach begins; a brief submovement crosses the band within a frame. Kinect "
            "noise at rest reaches the lower threshold now and then and still moves the crossing, hence "
            "the redraws.",
    ),
)

