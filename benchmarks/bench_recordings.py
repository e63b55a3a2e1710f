"""Reading large recordings: a ~200 MB Azure Kinect JSON and 1-million-frame CSVs.

The big files are generated under ``build/bench_recordings/`` (never committed): the Azure file
tiles the frames of ``tests/data/recordings/reach_azure.json`` (one body, 32 joints, millimetres,
with small per-frame noise) to 210,000 frames; the CSVs hold 1,000,000 frames of ``t,x,y,z`` and of
the Kinect v2 joint format (wrist rows only).  Each read runs in a fresh subprocess, which reports
its wall time and peak resident memory (``ru_maxrss``, including the interpreter and its imports).

Goals: Azure JSON <= 10 s and <= 1 GB peak; each 1-million-frame CSV < 1.8 s.

Usage::

    python benchmarks/bench_recordings.py [--repeat 3] [--baseline-root DIR] [--no-append]

``--baseline-root`` points at another checkout's root (e.g. an older commit unpacked with
``git archive``); its reader is timed on the same files in the same run, giving the ratios.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import append_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "bench_recordings"
SOURCE = ROOT / "tests" / "data" / "recordings" / "reach_azure.json"
AZURE_FRAMES = 210_000
CSV_FRAMES = 1_000_000
GOALS = {"azure_json": (10.0, 1024.0), "xyz_csv": (1.8, None), "kinect_v2_csv": (1.8, None)}

_CHILD = """
import resource, sys, time
sys.path.insert(0, sys.argv[1])
from cpnet_lab.recordings.readers import read_recording
start = time.perf_counter()
frame = read_recording(sys.argv[2])
seconds = time.perf_counter() - start
print(seconds, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, len(frame), int(frame['tracked'].sum()))
"""


def make_azure_json(path: Path, n_frames: int = AZURE_FRAMES) -> None:
    """Write an offline_processor-style JSON of ``n_frames`` frames (keys sorted, as nlohmann writes)."""
    import numpy as np

    document = json.loads(SOURCE.read_text())
    bodies = [f["bodies"][0] for f in document["frames"] if f["bodies"]]
    rng = np.random.default_rng(0)
    with path.open("w", encoding="utf-8") as out:
        out.write('{"bone_list": [], "frames": [')
        for k in range(n_frames):
            body = bodies[k % len(bodies)]
            joints = np.asarray(body["joint_positions"]) + rng.normal(0.0, 2.0, (32, 3))
            positions = ",".join(f"[{x:.4f},{y:.4f},{z:.4f}]" for x, y, z in joints)
            entry = ('{"bodies":[{"body_id":1,"joint_positions":[' + positions + ']}],"frame_id":'
                     f'{k},"num_bodies":1,"timestamp_usec":{round(k * 1e6 / 30)}}}')
            out.write(("," if k else "") + entry)
        out.write('], "joint_names": ' + json.dumps(document["joint_names"]) +
                  ', "k4abt_sdk_version": "bench", "source_file": "bench.mkv"}')


def make_csvs(xyz: Path, v2: Path, n_frames: int = CSV_FRAMES) -> None:
    """Write a t,x,y,z CSV and a Kinect v2 joint CSV (wrist rows) of ``n_frames`` frames."""
    import numpy as np
    import pandas as pd

    rng = np.random.default_rng(1)
    t = np.arange(n_frames) / 30.0
    xyz_m = np.array([-0.2, -0.1, 2.5]) + 0.1 * np.sin(t[:, None] * [1.0, 0.7, 0.3]) + \
        rng.normal(0, 0.002, (n_frames, 3))
    pd.DataFrame({"t": t, "x": xyz_m[:, 0], "y": xyz_m[:, 1], "z": xyz_m[:, 2]}).to_csv(
        xyz, index=False, float_format="%.6f")
    pd.DataFrame({"RelativeTime": np.round(t * 1e7).astype(np.int64), "TrackingId": 72057594037928,
                  "JointType": 10, "TrackingState": 2, "X": xyz_m[:, 0], "Y": xyz_m[:, 1],
                  "Z": xyz_m[:, 2]}).to_csv(v2, index=False, float_format="%.6f")


def read_once(root: Path, path: Path) -> tuple[float, float, int, int]:
    """Read ``path`` with the package at ``root`` in a fresh interpreter: seconds, peak MiB, frames, tracked."""
    env = dict(os.environ, PYTHONPATH=str(root))
    done = subprocess.run([sys.executable, "-c", _CHILD, str(root), str(path)], env=env,
                          capture_output=True, text=True, check=True)
    seconds, mib, frames, tracked = done.stdout.split()
    return float(seconds), float(mib), int(frames), int(tracked)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--baseline-root", type=Path, default=None)
    parser.add_argument("--no-append", action="store_true")
    args = parser.parse_args(argv)

    BUILD.mkdir(parents=True, exist_ok=True)
    files = {"azure_json": BUILD / "big_azure.json", "xyz_csv": BUILD / "big_xyz.csv",
             "kinect_v2_csv": BUILD / "big_kinect_v2.csv"}
    if not files["azure_json"].exists():
        make_azure_json(files["azure_json"])
    if not (files["xyz_csv"].exists() and files["kinect_v2_csv"].exists()):
        make_csvs(files["xyz_csv"], files["kinect_v2_csv"])

    load_before = os.getloadavg()[0]
    roots = {"this tree": ROOT}
    if args.baseline_root is not None:
        roots["baseline"] = args.baseline_root.resolve()
    rows, met = [], True
    for key, path in files.items():
        measured = {}
        for label, root in roots.items():
            samples = [read_once(root, path) for _ in range(args.repeat)]
            measured[label] = (statistics.median(s[0] for s in samples),
                               statistics.median(s[1] for s in samples), samples[0][2], samples[0][3])
        seconds, mib, frames, tracked = measured["this tree"]
        goal_s, goal_mib = GOALS[key]
        ok = seconds <= goal_s and (goal_mib is None or mib <= goal_mib)
        met &= ok
        row = [key, f"{path.stat().st_size / 1e6:.0f} MB", frames, seconds, mib,
               f"<= {goal_s} s" + (f", <= {goal_mib:.0f} MiB" if goal_mib else ""), "met" if ok else "missed"]
        if "baseline" in measured:
            base_s, base_mib = measured["baseline"][:2]
            row += [base_s, base_mib, base_s / seconds, base_mib / mib]
        rows.append(row)
    header = ["file", "size", "frames", "median s", "median peak MiB", "goal", "goal met"]
    if "baseline" in roots:
        header += ["baseline s", "baseline MiB", "speed-up", "memory ratio"]
    notes = (f"read_recording in a fresh subprocess, median of {args.repeat}; peak MiB is ru_maxrss of the "
             "whole process (interpreter, numpy, pandas included). Files generated under build/. "
             f"1-minute load average {load_before:.1f} before and {os.getloadavg()[0]:.1f} after (2 cores shared).")
    if "baseline" in roots:
        notes += f" Baseline: the reader of {roots['baseline']}, timed in the same run."
    if args.no_append:
        for row in [header, *rows]:
            print(row)
    else:
        append_results("Reading large recordings", header, rows, notes)
    return 0 if met else 1


if __name__ == "__main__":
    sys.exit(main())
