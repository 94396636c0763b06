"""Run the benchmarks: ``python benchmarks/run.py [--only NAME] [--repeats N]``.

Each entry of MODULES is a module in this folder defining ``REPEATS`` (its default number
of runs) and ``run(repeats)``, which writes results/NAME.md and prints a summary.
"""
from __future__ import annotations

import argparse
import importlib
import sys

MODULES = [
    "optimtraj",
    "bipeds",
    "urdf",
    "spot",
    "solvers",
    "scaling",
]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--only", choices=MODULES, help="run this benchmark only")
    p.add_argument("--repeats", type=int, help="runs per case (default: each benchmark's own)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the selected benchmark modules in MODULES order."""
    args = _parser().parse_args(argv)
    if args.repeats is not None and args.repeats < 1:
        _parser().error("--repeats must be at least 1")
    for name in [args.only] if args.only else MODULES:
        module = importlib.import_module(name)
        module.run(args.repeats or module.REPEATS)
    return 0


if __name__ == "__main__":
    sys.exit(main())
