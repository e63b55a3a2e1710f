"""Rerun the seeded search that reconstructed the 10-trajectory data set (cpnet_lab.reproduction.dataset).

    .venv/bin/python scripts/search_dataset.py                 # the committed seed and length
    .venv/bin/python scripts/search_dataset.py --seed 8 --iterations 8000 --refine-iterations 0
"""

from __future__ import annotations

import argparse

from cpnet_lab.reproduction import dataset


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=dataset.SEARCH_SEED)
    parser.add_argument("--iterations", type=int, default=dataset.SEARCH_ITERATIONS)
    parser.add_argument("--refine-iterations", type=int,
                        default=dataset.SEARCH_REFINE_ITERATIONS)
    parser.add_argument("--optimum-weight", type=float, default=dataset.SEARCH_OPTIMUM_WEIGHT)
    args = parser.parse_args()
    result = dataset.search_dataset(seed=args.seed, iterations=args.iterations,
                                    refine_iterations=args.refine_iterations,
                                    optimum_weight=args.optimum_weight)
    score = result.score
    print(f"violations: {result.violations}; plausibility score {score.total:.3f} = tau "
          f"{score.tau:.3f} + optimum term {score.optimum_term:.3f} (rank "
          f"{score.optimum_rank}) + window term {score.window_term:.3f} (area "
          f"{score.window_area:.4f})")
    print(f"recommended alpha1 = {result.alpha1:.4f}, alpha2 = {result.alpha2:.4f}; alpha2 "
          f"interval [{result.alpha2_interval[0]:.4f}, {result.alpha2_interval[1]:.4f})")
    if result.violations == 0:
        for a1_low, a1_high, a2_low, a2_high in dataset.reproduction_window(result.ranking):
            print(f"exact reproduction for alpha1 in [{a1_low:.4f}, {a1_high:.4f}), "
                  f"alpha2 in [{a2_low:.4f}, {a2_high:.4f})")
    print("ranking, best first:", " > ".join(result.ranking))
    print("committed data set matches:", list(result.ranking) == list(dataset.OUTCOMES))
    print("committed score:", f"{dataset.plausibility_score(dataset.OUTCOMES).total:.3f}")


if __name__ == "__main__":
    main()
