"""Round trip of all 512 Fig. 5 patterns through the generator and the §2.3 chain.

For every pattern: simulate_reach(pattern, seed=1) → Azure JSON → read → filter → resample →
encode, and check the code comes back.  Reports how many patterns the generator realises, how many
noise draws it needed, and the time per recording. Exits non-zero unless all 512 round-trip.
"""

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import append_results  # noqa: E402

from cpnet_lab.recordings import encoding
from cpnet_lab.synthetic import simulate  # noqa: E402
from cpnet_lab.errors import CpnetLabError  # noqa: E402


def main():
    ok, refused, wrong, attempts, seconds = 0, [], [], [], []
    for bits in encoding.all_patterns():
        code = encoding.pattern_to_string(bits)
        start = time.perf_counter()
        try:
            sim = simulate.simulate_reach(code, seed=1)
        except CpnetLabError:
            refused.append(code)
            continue
        finally:
            seconds.append(time.perf_counter() - start)
        if encoding.pattern_to_string(encoding.encode(sim.trajectory)) == code:
            ok += 1
            attempts.append(sim.attempts)
        else:
            wrong.append(code)
    rows = [["realised and round-tripped", ok], ["refused by the generator", len(refused)],
            ["encoded to another pattern", len(wrong)],
            ["median noise draws (realised)", statistics.median(attempts) if attempts else "-"],
            ["max noise draws (realised)", max(attempts) if attempts else "-"],
            ["median s per recording", statistics.median(seconds)], ["worst s per recording", max(seconds)]]
    notes = (f"Goal: 512 / 512 round trips, none wrong: {'met' if ok == 512 else 'MISSED'} ({ok} / 512). "
             + (f"Refused: {', '.join(refused[:12])}{' …' if len(refused) > 12 else ''}." if refused else ""))
    append_results("Generator round trip of all 512 patterns (seed 1)", ["quantity", "value"], rows, notes)
    return 0 if not wrong and not refused else 1


if __name__ == "__main__":
    raise SystemExit(main())
