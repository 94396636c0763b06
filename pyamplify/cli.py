"""Command line: ``pyamplify run | import-amplify | ...``."""
from __future__ import annotations

import argparse
import json
import sys

from pyamplify.errors import AmplifyError


def _cmd_import_amplify(args: argparse.Namespace) -> int:
    from pyamplify.amplify_dat import import_amplify

    for path in args.files:
        dat, js = import_amplify(path, args.output, args.name if len(args.files) == 1 else None)
        print(f"{path} -> {dat}, {js}")
    return 0


def _options(words: list[str]) -> dict[str, str]:
    """KEY=VALUE words of -o as a dict; a word without '=' is a usage error."""
    bad = [w for w in words if "=" not in w or w.startswith("=")]
    if bad:
        raise AmplifyError(f"solver option {bad[0]!r} is not KEY=VALUE (e.g. -o max_iter=50)")
    return dict(w.split("=", 1) for w in words)


def _cmd_run(args: argparse.Namespace) -> int:
    from pyamplify.api import solve

    result = solve(args.demo, problem=args.problem, data=args.data, solver=args.solver,
                   options=_options(args.option), tee=args.tee)
    print(result.summary())
    if args.json:
        print(json.dumps(result.to_json()))
    return 0 if result.status == "optimal" else 1


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pyamplify", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    imp = sub.add_parser("import-amplify", help="convert original Amplify (AMPL) .dat files")
    imp.add_argument("files", nargs="+", help="Amplify .dat file(s)")
    imp.add_argument("-o", "--output", default="data", help="output folder (default: data)")
    imp.add_argument("--name", default=None, help="demo name for the outputs (one file only)")
    imp.set_defaults(func=_cmd_import_amplify)
    run = sub.add_parser("run", help="solve a demo (problems/DEMO.py on data/DEMO.dat)")
    run.add_argument("demo", nargs="?", help="demo name, e.g. acrobot")
    run.add_argument("--problem", help="problem file (default problems/DEMO.py)")
    run.add_argument("--data", help="data file (default data/DEMO.dat)")
    run.add_argument("--solver", default=None,
                     help="ipopt or bonmin (default: the demo's solver, else ipopt)")
    run.add_argument("-o", "--option", action="append", default=[], metavar="KEY=VALUE",
                     help="solver option, repeatable (e.g. -o max_iter=50)")
    run.add_argument("--tee", action="store_true", help="stream the solver log")
    run.add_argument("--json", action="store_true",
                     help="print one JSON record of the run on the last line")
    run.set_defaults(func=_cmd_run)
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
