"""Command line: ``python -m cpnet_lab reproduce [--alpha1 A] [--alpha2 B] [--source S]``.

Prints Table 2 (the rows the paper prints) and the optimal outcome.
"""

from __future__ import annotations

import argparse
import sys

from cpnet_lab.errors import CpnetLabError


def main(argv=None) -> int:
    """Command-line entry point: ``python -m cpnet_lab reproduce [--alpha1 A] [--alpha2 B]``; returns the exit status."""
    from cpnet_lab.reproduction import dataset

    parser = argparse.ArgumentParser(prog="python -m cpnet_lab",
                                     description="cpnet_lab: reproduce the paper's results")
    sub = parser.add_subparsers(dest="command", required=True)
    rep = sub.add_parser("reproduce", help="learn Fig. 6 / Table 2 and print them with the optimum")
    rep.add_argument("--alpha1", type=float, default=dataset.ALPHA1)
    rep.add_argument("--alpha2", type=float, default=dataset.ALPHA2)
    rep.add_argument("--source", choices=("auto", "raw", "dataset"), default="auto")
    rep.add_argument("--all-rows", action="store_true", help="also print the unprinted CPT rows")
    args = parser.parse_args(argv)
    from cpnet_lab.reproduction.pipeline import reproduce_paper

    try:
        result = reproduce_paper(alpha1=args.alpha1, alpha2=args.alpha2, source=args.source)
    except CpnetLabError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    table = result.table2 if args.all_rows else result.table2[result.table2.printed]
    print(f"source: {result.source}; {len(result.database)} comparisons; "
          f"alpha1 = {result.alpha1:g}, alpha2 = {result.alpha2:g}")
    print(f"structure: {result.learned.structure.label()}")
    print("Table 2:")
    print(table[["Variable", "Condition", "Preference"]].to_string(index=False))
    print(f"optimum: {result.optimum}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
