"""How robust a recording's code is to the documented preprocessing options.

The §2.3 chain has choices the paper does not fix: the filter (mean or
median), its radius (2–5 frames) and the speed threshold that segments the
reach (0.05 m/s ± 20 %).  :func:`grid_report` runs the chain under every
combination of :data:`FULL_GRID` and reports, per setting, the code and the
smallest distance of a passing point from its reference (the bit margin).
:data:`FILTER_GRID` (both filters, radius 2–5, default speed threshold) is
the default-threshold part; ``scripts/make_raw_data.py`` asks the generator for
:data:`FULL_GRID` with a margin of at least :data:`MIN_MARGIN` (:data:`ROBUST_ACCEPTANCE`).

Examples
--------
>>> len(FULL_GRID), len(FILTER_GRID), MIN_MARGIN
(24, 8, 0.005)
"""

from __future__ import annotations

import itertools

import numpy as np

from cpnet_lab.errata import Erratum
from cpnet_lab.errors import RecordingError
from cpnet_lab.recordings import encoding, preprocessing

__all__ = ["GRID_FILTERS", "RADII", "SPEED_THRESHOLDS", "FILTER_GRID", "FULL_GRID", "MIN_MARGIN", "ROBUST_ACCEPTANCE", "margin_under", "margin_of",
           "accepted", "grid_report", "robustness_summary", "ERRATA"]

#: The filters of the robustness grid (the chain also knows "none", which the grid leaves out).
GRID_FILTERS = ("mean", "median")
RADII = (2, 3, 4, 5)
#: The chain's default speed threshold (0.05 m/s) and ± 20 %.
SPEED_THRESHOLDS = (0.04, 0.05, 0.06)
#: Both filters, radius 2–5, default segmentation.
FILTER_GRID = tuple({"filter": f, "radius": r} for f, r in itertools.product(GRID_FILTERS, RADII))
#: FILTER_GRID x the three speed thresholds.
FULL_GRID = tuple({"filter": f, "radius": r, "speed_threshold": s}
                  for f, r, s in itertools.product(GRID_FILTERS, RADII, SPEED_THRESHOLDS))
#: Smallest bit margin make_raw_data.py asks for under FULL_GRID, m.
MIN_MARGIN = 0.005
#: Keyword arguments of simulate_reach for the committed recordings: every FULL_GRID setting keeps
#: the code with a bit margin of at least MIN_MARGIN (noise draws that miss are redrawn, at most
#: max_attempts of them).
ROBUST_ACCEPTANCE = {"accept_options": FULL_GRID, "min_margin": MIN_MARGIN, "max_attempts": 200}


def margin_under(frame, code: str, options: dict) -> float:
    """Signed smallest bit margin (m) of ``frame`` under chain ``options``: negative if the code changes
    (or the chain fails: -inf)."""
    try:
        trajectory = preprocessing.process_frame(frame, **options).trajectory
    except RecordingError:
        return float("-inf")
    return margin_of(trajectory, code)


def margin_of(trajectory, code: str) -> float:
    """Signed smallest bit margin (m) of an (11, 3) trajectory: negative if it does not encode to ``code``.

    Examples
    --------
    >>> trajectory = np.linspace([0.0, 0.0, 0.0], [0.5, 0.0, 0.0], 11)
    >>> trajectory[1:-1] += [[0.0, 0.0, 0.02]] * 9          # every passing point 2 cm above the line
    >>> round(margin_of(trajectory, encoding.pattern_to_string(encoding.encode(trajectory))), 6) > 0
    True
    """
    margin = float(np.abs(encoding.encoding_margins(trajectory)).min())
    return margin if encoding.pattern_to_string(encoding.encode(trajectory)) == code else -margin


def accepted(frame, code: str, grid, min_margin: float) -> bool:
    """Whether every option set of ``grid`` keeps ``code`` with a bit margin of at least ``min_margin`` (m)."""
    return all(margin_under(frame, code, options) >= min_margin for options in grid)


def grid_report(path, grid=FULL_GRID):
    """The code and bit margin of one recording under every option set of ``grid``.

    Parameters
    ----------
    path : str or pathlib.Path
        A recording file.
    grid : sequence of dict
        Options of :func:`cpnet_lab.recordings.preprocessing.process_frame`.

    Returns
    -------
    pandas.DataFrame
        One row per option set: the options, ``code``, ``kept`` (same code as
        under the defaults) and ``margin_mm`` (smallest |bit margin|).
    """
    import pandas as pd

    from cpnet_lab.recordings import readers

    frame = readers.read_recording(path)
    return _report(frame, grid, pd)


def _report(frame, grid, pd):
    default = encoding.pattern_to_string(encoding.encode(preprocessing.process_frame(frame).trajectory))
    rows = []
    for options in grid:
        try:
            trajectory = preprocessing.process_frame(frame, **options).trajectory
            code = encoding.pattern_to_string(encoding.encode(trajectory))
            margin = float(np.abs(encoding.encoding_margins(trajectory)).min()) * 1000
        except RecordingError:
            code, margin = "chain failed", float("nan")
        rows.append({**options, "code": code, "kept": code == default, "margin_mm": margin})
    return pd.DataFrame(rows)


def robustness_summary(path) -> dict:
    """One recording's robustness in numbers (the row of ``data/raw/README.md``).

    Returns
    -------
    dict
        ``grid_margin_mm``: smallest |bit margin| over :data:`FULL_GRID`, negated where a setting
        changes the code (NaN if the chain fails);
        ``filter_margin_mm``: smallest |bit margin| over :data:`FILTER_GRID`;
        ``kept``: settings of :data:`FULL_GRID` (of 24) that keep the default code;
        ``starts_s``, ``ends_s``: detected start and end of the reach at each of
        :data:`SPEED_THRESHOLDS`, s.
    """
    import pandas as pd

    from cpnet_lab.recordings import readers

    frame = readers.read_recording(path)
    report = _report(frame, FULL_GRID, pd)
    default = report["speed_threshold"] == 0.05
    segments = [preprocessing.process_frame(frame, speed_threshold=s).segment for s in SPEED_THRESHOLDS]
    signed = report["margin_mm"].where(report["kept"], -report["margin_mm"])
    return {"grid_margin_mm": float(signed.min()),
            "filter_margin_mm": float(report.loc[default, "margin_mm"].min()),
            "kept": int(report["kept"].sum()),
            "starts_s": tuple(float(s.start_time) for s in segments),
            "ends_s": tuple(float(s.end_time) for s in segments)}


ERRATA = (
    Erratum(
        key="simulate-preprocessing-robustness",
        where="§2.3 preprocessing choices (filter, radius, segmentation threshold) vs data/raw",
        kind="reconstruction",
        paper="The paper fixes neither the filter radius nor how the reach is segmented.",
        ours="The 13 committed recordings keep their code under the mean and the median filter, radius "
             "2–5 and speed thresholds 0.04, 0.05 and 0.06 m/s (± 20 %): all 13 keep their code in all 24 "
             "settings, with every passing point at least 5.7 mm from its reference; the detected start or "
             "end moves by at most 0.13 s between thresholds. The reaches are planned so that the "
             "noise-free recording crosses the whole 0.04–0.06 m/s band within a frame at both ends (a "
             "brief submovement from rest and to rest); with Kinect noise at the documented level "
             "(about 2.9 cm RMS, spikes and untracked frames) a noise draw that breaks a setting is "
             "redrawn, and data/raw/README.md lists how many draws each file needed.",
        why="A code that starts with 0s needs a slow start, and a creeping onset leaves the speed inside "
            "the threshold band for many frames; a brief submovement makes the crossing sharp. The "
            "Kinect noise alone gives smoothed wrist speeds at rest that reach the 0.04 m/s threshold "
            "now and then, so noise can still move the crossing, which is why draws are checked on the "
            "grid.",
    ),
)
