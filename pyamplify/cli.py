"""Command line: ``pyamplify run | import-amplify | ...``."""
from __future__ import annotations

import argparse
import sys

from pyamplify.errors import AmplifyError


def _cmd_import_amplify(args: argparse.Namespace) -> int:
    from pyamplify.amplify_dat import import_amplify

    for path in args.files:
        dat, js = import_amplify(path, args.output, args.name if len(args.files) == 1 else None)
        print(f"{path} -> {dat}, {js}")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pyamplify", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    imp = sub.add_parser("import-amplify", help="convert original Amplify (AMPL) .dat files")
    imp.add_argument("files", nargs="+", help="Amplify .dat file(s)")
    imp.add_argument("-o", "--output", default="data", help="output folder (default: data)")
    imp.add_argument("--name", default=None, help="demo name for the outputs (one file only)")
    imp.set_defaults(func=_cmd_import_amplify)
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return args.func(args)
    except AmplifyError as err:
        print(f"pyamplify: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
