"""The synthetic generator: ``simulate_reach`` per reach, and ``make raw-data`` as a whole.

``simulate_reach`` is what the example study, the raw-data script and anyone simulating a subject
call.  This benchmark times it at its default acceptance (the default §2.3 chain must encode the
requested code) on a fixed, seeded sample of codes — the slow-start and slow-finish codes the
planner works hardest on among them — and times ``scripts/make_raw_data.py --check`` (every
committed recording regenerated in memory under the 24-setting acceptance and compared with
``data/raw/MANIFEST.sha256``) in a fresh subprocess.  Each code is timed in a fresh subprocess
too, so no cache of one run helps the next; CPU time is reported beside wall time, since the
machine may be shared.

Goals: ``simulate_reach`` <= 1 s a reach (median and worst over the sample); ``make raw-data``
<= 30 s.

Usage::

    python benchmarks/bench_simulate.py [--codes 12] [--no-append]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import append_results  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
#: Codes the planner needs its fallbacks for (slow first or last passing point).
HARD = ("010101011", "000010000", "111101111", "010000000", "011111111")

_CHILD = """
import json, sys, time
sys.path.insert(0, sys.argv[1])
from cpnet_lab.synthetic.simulate import simulate_reach
wall, cpu = time.perf_counter(), time.process_time()
made = simulate_reach(sys.argv[2], seed=1)
print(json.dumps({"wall": time.perf_counter() - wall, "cpu": time.process_time() - cpu,
                  "attempts": made.attempts, "code": made.pattern}))
"""


def sample(count: int) -> list[str]:
    """The hard codes, then ``count`` codes drawn with a fixed seed (the test suite's sample)."""
    sys.path.insert(0, str(ROOT))
    from cpnet_lab.recordings import encoding
    from cpnet_lab.rng import make_rng

    drawn = encoding.all_patterns()[make_rng(3).choice(512, count, replace=False)]
    return list(HARD) + [encoding.pattern_to_string(p) for p in drawn]


def time_code(code: str) -> dict:
    """Run one ``simulate_reach`` in a fresh interpreter; its wall and CPU seconds."""
    done = subprocess.run([sys.executable, "-c", _CHILD, str(ROOT), code], capture_output=True, text=True,
                          check=True, env={"MPLBACKEND": "Agg", "PYTHONHASHSEED": "0", "PATH": "/usr/bin:/bin"})
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--codes", type=int, default=12, help="codes drawn beside the hard ones (default 12)")
    parser.add_argument("--no-append", action="store_true", help="print only, do not append to RESULTS.md")
    args = parser.parse_args(argv)
    rows, walls, cpus = [], [], []
    for code in sample(args.codes):
        result = time_code(code)
        walls.append(result["wall"])
        cpus.append(result["cpu"])
        rows.append([code, "hard" if code in HARD else "sampled", result["wall"], result["cpu"], result["attempts"]])
        print(f"{code}: {result['wall']:.2f} s wall, {result['cpu']:.2f} s CPU, {result['attempts']} draw(s)",
              flush=True)
    start = time.perf_counter()
    # PYTHONPATH: the package of this checkout, as the per-code children use (a script's own directory,
    # not the checkout, heads its sys.path, so an installed cpnet_lab elsewhere would be timed instead)
    done = subprocess.run([sys.executable, "scripts/make_raw_data.py", "--check"], cwd=ROOT, capture_output=True,
                          text=True, env={"MPLBACKEND": "Agg", "PYTHONHASHSEED": "0", "PATH": "/usr/bin:/bin",
                                      "PYTHONPATH": str(ROOT)})
    raw_wall = time.perf_counter() - start
    if done.returncode != 0:
        print(done.stdout, done.stderr, file=sys.stderr)
    median, worst = statistics.median(walls), max(walls)
    rows.append(["(all)", f"median of {len(walls)}", median, statistics.median(cpus), ""])
    rows.append(["(all)", f"worst of {len(walls)}", worst, max(cpus), ""])
    rows.append(["make raw-data --check", "13 recordings, 24-setting acceptance", raw_wall, "",
                 "matches MANIFEST" if done.returncode == 0 else f"FAILED (exit {done.returncode})"])
    notes = (f"simulate_reach at its default acceptance, seed 1, each code in a fresh interpreter. Goal <= 1 s a "
             f"reach: median {median:.2f} s {'met' if median <= 1 else 'MISSED'}, worst {worst:.2f} s "
             f"{'met' if worst <= 1 else 'MISSED'}. make raw-data (--check: regenerated in memory, compared "
             f"with the manifest) {raw_wall:.1f} s, goal <= 30 s: {'met' if raw_wall <= 30 else 'MISSED'}.")
    if not args.no_append:
        append_results("Synthetic generator: simulate_reach and make raw-data",
                       ["code", "kind", "wall s", "CPU s", "noise draws"], rows, notes)
    else:
        print(notes)
    return 0 if done.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
