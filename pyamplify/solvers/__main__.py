"""``python -m pyamplify.solvers NAME stub[.nl] [-AMPL] [key=value ...]``: run solver NAME.

The same programs as the console scripts (``ipopt``, ``uno``, ...), chosen by an argument
instead of the program name; the NEOS server starts its jobs this way.  Exit status as
in :mod:`pyamplify.solvers.driver`.
"""
import sys

from pyamplify.solvers.driver import EXIT_USAGE
from pyamplify.solvers.portfolio import run_named

if __name__ == "__main__":
    if len(sys.argv) < 2:
        print("usage: python -m pyamplify.solvers NAME stub[.nl] [-AMPL] [key=value ...]",
              file=sys.stderr)
        sys.exit(EXIT_USAGE)
    sys.exit(run_named(sys.argv[1], sys.argv[2:]))
