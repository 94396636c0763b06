"""Command line: ``pyamplify run | import-amplify | urdf | solvers | neos-serve``."""
from __future__ import annotations

import argparse
import json
import sys

from pyamplify.demos import DEMOS
from pyamplify.errors import AmplifyError


def _cmd_import_amplify(args: argparse.Namespace) -> int:
    from pyamplify.amplify_dat import import_amplify

    for path in args.files:
        dat, js = import_amplify(path, args.output, args.name if len(args.files) == 1 else None)
        print(f"{path} -> {dat}, {js}")
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    import warnings
    from pathlib import Path

    from pyamplify.errors import DataError
    from pyamplify.urdf import robot_from_urdf

    formats = {".dat": "to_dat", ".json": "to_json"}
    suffix = Path(args.output).suffix
    if suffix not in formats:
        raise DataError(f"unknown output format {suffix!r}", file=args.output, field="-o",
                        fix="name a .dat or .json output file")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = robot_from_urdf(args.file, floating_base=args.floating_base)
    for w in caught:
        print(f"pyamplify: warning: {w.message}", file=sys.stderr)
    out = getattr(robot, formats[suffix])(args.output)
    print(f"{args.file} -> {out}: {robot.nq} joints ({', '.join(robot.joint_names)})")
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
                   options=_options(args.option), tee=args.tee, manager=args.manager)
    print(result.summary())
    if args.json:
        print(json.dumps(result.to_json()))
    return 0 if result.status == "optimal" else 1


def _cmd_solvers(args: argparse.Namespace) -> int:
    from pyamplify.solvers.portfolio import NOT_EXPOSED, SOLVERS

    for name, spec in SOLVERS.items():
        print(f"{name:10s} {spec.version()}")
    print(f"{'appsi_highs':10s} HiGHS {_highs_version()} through Pyomo's appsi (LP/MILP only)")
    if args.all:
        print("\nCasADi plugins not exposed:")
        for name, why in NOT_EXPOSED.items():
            print(f"  {name:18s} {why}")
    return 0


def _highs_version() -> str:
    """The installed highspy version, or a note that it is missing."""
    import importlib.metadata

    try:
        return importlib.metadata.version("highspy")
    except importlib.metadata.PackageNotFoundError:
        return "(highspy not installed)"


def _cmd_neos_serve(args: argparse.Namespace) -> int:
    import os

    from pyamplify.neos_server import TOKEN_VAR, Limits, create_server, serve

    limits = Limits(max_request_bytes=int(args.max_job_mb * 2**20),
                    max_nl_bytes=int(args.max_nl_mb * 2**20), max_seconds=args.time_limit,
                    max_running=args.max_running, max_waiting=args.max_waiting)
    serve(create_server(args.host, args.port, args.token or os.environ.get(TOKEN_VAR), limits))
    return 0


def _positive(kind):
    """An argparse type: ``kind`` values greater than zero."""
    def convert(text: str):
        value = kind(text)
        if value <= 0:
            raise argparse.ArgumentTypeError(f"must be greater than 0, got {text}")
        return value
    return convert


def _neos_parser(sub) -> None:
    neos = sub.add_parser("neos-serve", help="serve the solvers to Pyomo's NEOS client (XML-RPC)")
    neos.add_argument("--host", default="127.0.0.1",
                      help="address to bind (default 127.0.0.1; others need a token)")
    neos.add_argument("--port", type=int, default=8765, help="port (default 8765)")
    neos.add_argument("--token", help="token clients must send (default: $PYAMPLIFY_NEOS_TOKEN)")
    neos.add_argument("--time-limit", type=_positive(float), default=600.0,
                      help="run time per job in seconds (default 600)")
    neos.add_argument("--max-running", type=_positive(int), default=2,
                      help="jobs solved at once (default 2)")
    neos.add_argument("--max-waiting", type=_positive(int), default=100,
                      help="jobs queued beyond those; more are refused (default 100)")
    neos.add_argument("--max-job-mb", type=_positive(float), default=64.0,
                      help="largest request (job XML) in MiB (default 64)")
    neos.add_argument("--max-nl-mb", type=_positive(float), default=256.0,
                      help="largest decompressed .nl file in MiB (default 256)")
    neos.set_defaults(func=_cmd_neos_serve)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pyamplify", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    imp = sub.add_parser("import-amplify", help="convert original Amplify (AMPL) .dat files")
    imp.add_argument("files", nargs="+", help="Amplify .dat file(s)")
    imp.add_argument("-o", "--output", default="data", help="output folder (default: data)")
    imp.add_argument("--name", default=None, help="demo name for the outputs (one file only)")
    imp.set_defaults(func=_cmd_import_amplify)
    urdf = sub.add_parser("urdf", help="convert a URDF robot into robot data (.dat or .json)")
    urdf.add_argument("file", help="URDF file")
    urdf.add_argument("-o", "--output", required=True, help="output data file (.dat or .json)")
    urdf.add_argument("--floating-base", choices=["planar", "6dof"], default=None,
                      help="put a floating-base joint chain in front of the root link")
    urdf.set_defaults(func=_cmd_urdf)
    run = sub.add_parser("run", help="solve a demo (problems/DEMO.py on data/DEMO.dat)")
    run.add_argument("demo", nargs="?", help=f"demo name: {', '.join(DEMOS)}")
    run.add_argument("--problem", help="problem file (default problems/DEMO.py)")
    run.add_argument("--data", help="data file (default data/DEMO.dat)")
    run.add_argument("--solver", default=None,
                     help="solver program (see `pyamplify solvers`; default: the demo's "
                          "solver, else ipopt)")
    run.add_argument("--manager", choices=["neos"], default=None,
                     help="solve through Pyomo's NEOS client (needs NEOS_EMAIL)")
    run.add_argument("-o", "--option", action="append", default=[], metavar="KEY=VALUE",
                     help="solver option, repeatable (e.g. -o max_iter=50)")
    run.add_argument("--tee", action="store_true", help="stream the solver log")
    run.add_argument("--json", action="store_true",
                     help="print one JSON record of the run on the last line")
    run.set_defaults(func=_cmd_run)
    solvers = sub.add_parser("solvers", help="list the solver programs and their versions")
    solvers.add_argument("--all", action="store_true",
                         help="also list the CasADi plugins not exposed, with the reason")
    solvers.set_defaults(func=_cmd_solvers)
    _neos_parser(sub)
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
