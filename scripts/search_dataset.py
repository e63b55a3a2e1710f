"""Rerun the seeded search that reconstructed the 10-reach data set (cpnet_lab.reproduction.search).

    .venv/bin/python scripts/search_dataset.py              # the committed seed and lengths (~30 s)
    .venv/bin/python scripts/search_dataset.py --seed 3 --no-recordings

Prints the violations, the (alpha1, alpha2) window, the three targets and whether the result is
the committed data set (cpnet_lab.reproduction.reconstruction).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from cpnet_lab.reproduction import reconstruction, search


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=reconstruction.SEARCH_SEED)
    parser.add_argument("--iterations", type=int, default=600)
    parser.add_argument("--refine-iterations", type=int, default=300)
    parser.add_argument("--recording-iterations", type=int, default=300)
    parser.add_argument("--no-recordings", action="store_true", help="skip phase 3 (planned likeness only)")
    args = parser.parse_args(argv)
    result = search.search_dataset(seed=args.seed, iterations=args.iterations,
                                   refine_iterations=args.refine_iterations,
                                   recording_iterations=args.recording_iterations,
                                   recordings=not args.no_recordings)
    d = result.deficits
    print(f"violations: {result.violations}; best energies per phase: {result.energies}")
    for a1_low, a1_high, a2_low, a2_high in result.window.rectangles:
        print(f"exact reproduction for alpha1 in [{a1_low}, {a1_high}), alpha2 in [{a2_low}, {a2_high})")
    print(f"window area {result.window.area:.4f}; recommended (alpha1, alpha2) = {result.window.recommended()}")
    print(f"targets: optimum wins {d['wins']} (need >= {search.TARGETS['optimum_wins']}); "
          f"agreement {d['agree']}/{len(result.judgments)} = {d['agree'] / len(result.judgments):.3f} "
          f"(need >= {search.TARGETS['agreement']}); log-likelihood {d['ll']:.2f}, "
          f"{d['log_likelihood']:.2f} below the {search.TARGETS['percentile']:g}th-percentile threshold")
    codes = set(result.codes)
    index = dict(zip(reconstruction.NAMES, reconstruction.OUTCOMES))
    committed = {(index[b], index[w]) for b, w in reconstruction.JUDGMENTS}
    found = {(result.codes[w], result.codes[l]) for w, l in np.asarray(result.judgments).tolist()}
    same = codes == set(reconstruction.OUTCOMES) and found == committed
    print("codes:", " ".join(result.codes))
    print("committed data set matches:", same)
    return 0 if result.violations == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
