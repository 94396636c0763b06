"""The AMPL-protocol solver programs (``ipopt``, ``bonmin``, the portfolio) on CasADi's solvers.

``ipopt stub[.nl] -AMPL [key=value ...]`` reads the ``.nl`` file Pyomo (or AMPL) wrote,
solves it with the Ipopt 3.14 (MUMPS) shipped in the casadi wheel, prints Ipopt's own
log on stdout and writes ``stub.sol`` with the multipliers in AMPL's sign convention
and the ``solve_result_num`` that the AMPL build of Ipopt reports.  ``bonmin`` does the
same for mixed-integer models; :mod:`pyamplify.solvers.portfolio` adds the other CasADi
solvers through the same machinery.  Options: see :mod:`pyamplify.solvers.options`.

Exit status: 0 the solver ran (whatever its outcome; the outcome is in the ``.sol``
file), 1 the ``.nl`` file is missing, unreadable or uses an unsupported feature,
2 bad command line or option, 3 the solver could not be run.
"""
from __future__ import annotations

import contextlib
import math
import os
import re
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterator

import importlib.metadata
import importlib.util

from pyamplify.solvers.amplsol import SolFile, write_sol
from pyamplify.solvers.options import OptionError, SolverOptions, gather_options

EXIT_OK, EXIT_NL, EXIT_USAGE, EXIT_SOLVER = 0, 1, 2, 3

#: Ipopt ApplicationReturnStatus -> (solve_result_num, message), as in Ipopt's AmplTNLP.
IPOPT_RESULTS: dict[str, tuple[int, str]] = {
    "Solve_Succeeded": (0, "Optimal Solution Found"),
    "Solved_To_Acceptable_Level": (1, "Solved To Acceptable Level."),
    "Feasible_Point_Found": (2, "Found feasible point for square problem."),
    "Infeasible_Problem_Detected": (
        200, "Converged to a locally infeasible point. Problem may be infeasible."),
    "Diverging_Iterates": (300, "Iterates diverging; problem might be unbounded."),
    "Maximum_Iterations_Exceeded": (400, "Maximum Number of Iterations Exceeded."),
    "Maximum_CpuTime_Exceeded": (401, "Maximum CPU Time Exceeded."),
    "Maximum_WallTime_Exceeded": (402, "Maximum Wallclock Time Exceeded."),
    "Search_Direction_Becomes_Too_Small": (500, "Search Direction becomes Too Small."),
    "Restoration_Failed": (501, "Restoration Phase Failed."),
}
IPOPT_OTHER = 502

#: Bonmin TMINLP status -> (solve_result_num, message, has_solution), as in Bonmin's AmplTMINLP.
BONMIN_RESULTS: dict[str, tuple[int, str, bool]] = {
    "SUCCESS": (3, "Optimal", True),
    "INFEASIBLE": (220, "Infeasible problem", False),
    "CONTINUOUS_UNBOUNDED": (300, "Continuous relaxation is unbounded.", False),
    "LIMIT_EXCEEDED": (421, "Optimization interrupted on limit.", True),
    "USER_INTERRUPT": (422, "Optimization interrupted by user.", True),
}
BONMIN_NO_SOLUTION = {421: 410, 422: 411}
BONMIN_ERROR = 500


class DriverError(Exception):
    """A failure reported as one line on stderr with exit status ``code``."""

    def __init__(self, message: str, code: int) -> None:
        super().__init__(message)
        self.code = code


@dataclass(frozen=True)
class SolverSpec:
    """What differs between the solver programs (``ipopt``, ``bonmin`` and the portfolio).

    ``sol`` turns (problem, CasADi result, CasADi stats) into the ``.sol`` contents;
    ``version`` gives the ``-v`` line; ``nested_options`` says whether the solver's own
    options go in ``opts[plugin]`` (the wrapped solvers) or at the top level (CasADi's own
    methods); ``defaults`` are CasADi options set before the user's; ``infeasible_status``
    is the ``return_status`` reported for inconsistent bounds.
    """

    name: str
    plugin: str
    discrete: bool
    option_prefix: str
    sol: Callable[["NlProblem", dict, dict], SolFile]
    version: Callable[[], str]
    docs: str
    infeasible_status: str
    nested_options: bool = True
    defaults: dict = field(default_factory=dict)

# --------------------------------------------------------------------------- .nl files
# CasADi's reader stops at "#" comments (Pyomo writes them with symbolic labels) and at
# suffix (S) segments, so the text is cleaned first: comments are dropped and suffix
# segments skipped (the AMPL build of Ipopt also ignores suffixes it does not know).

#: AMPL opcodes CasADi's reader rejects: name and how to avoid it.
UNSUPPORTED_OPCODES: dict[int, tuple[str, str]] = {
    4: ("mod (o4)", "remove the modulo or model it with an integer variable"),
    6: ("less (o6)", "write max(x - y, 0) smoothly"),
    11: ("min (o11)", "introduce an epigraph variable or a smooth approximation"),
    12: ("max (o12)", "introduce an epigraph variable or a smooth approximation"),
    35: ("Expr_if (Pyomo Expr_if / if-then-else, o35)",
         "rewrite with smooth functions or split the model"),
    47: ("atanh (o47)", "use 0.5*log((1 + x)/(1 - x))"),
    50: ("asinh (o50)", "use log(x + sqrt(x**2 + 1))"),
    52: ("acosh (o52)", "use log(x + sqrt(x**2 - 1))"),
    55: ("intdiv (o55)", "use an integer variable"),
    56: ("precision (o56)", "remove the rounding"),
    57: ("round (o57)", "remove the rounding or use an integer variable"),
    58: ("trunc (o58)", "remove the rounding or use an integer variable"),
    59: ("count (o59)", "use binary variables"),
    60: ("numberof (o60)", "use binary variables"),
    61: ("numberofs (o61)", "use binary variables"),
    64: ("piecewise-linear term (o64)", "use Pyomo's Piecewise with an SOS/binary formulation"),
    65: ("string if-then-else (o65)", "rewrite with smooth functions or split the model"),
    70: ("n-ary and/forall (o70)", "use binary variables"),
    71: ("n-ary or/exists (o71)", "use binary variables"),
    72: ("implies (o72)", "rewrite with smooth functions or split the model"),
    73: ("iff (o73)", "use binary variables"),
    74: ("alldiff (o74)", "use binary variables"),
}

#: CasADi reader messages (without location prefix) that need no opcode lookup.
READER_LIMITS = {
    "Imported function description unsupported": "external functions (Pyomo ExternalFunction) "
    "are not supported by the .nl reader: replace them with algebraic expressions",
    "Logical constraint expression unsupported": "logical constraints are not supported by "
    "the .nl reader: reformulate them with binary variables",
    "Complementary constraints unsupported": "complementarity constraints are not supported "
    "by the .nl reader: reformulate them (e.g. with pyomo.mpec transformations)",
    "Circular dependencies not supported": "circular defined variables are not supported by "
    "the .nl reader",
}

_IF_THEN_ELSE_OPCODES = (35, 65, 72)


class NlReadError(Exception):
    """The ``.nl`` file is missing, malformed or uses an unsupported feature."""


@dataclass
class NlProblem:
    """An imported problem: CasADi builder plus what the builder does not record."""

    builder: object  # casadi.NlpBuilder
    maximize: bool
    n_var: int
    n_con: int
    ignored_suffixes: list[str] = field(default_factory=list)


def _strip_comment(line: str) -> str:
    """Drop a ``#`` comment; string-constant lines (``h``) are kept verbatim."""
    return line if line.startswith("h") else line.split("#", 1)[0].rstrip()


def clean_nl_text(text: str) -> tuple[str, list[str]]:
    """Remove comments and suffix segments; return the text and the skipped suffix names."""
    lines = [_strip_comment(line) for line in text.splitlines()]
    kept, skipped, i = [], [], 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("S"):
            _kind, count, name = line[1:].split(None, 2)
            skipped.append(name.strip())
            i += int(count) + 1
            continue
        kept.append(line)
        i += 1
    return "\n".join(kept) + "\n", skipped


#: First characters of the lines after the 10-line header: segment keys, expression nodes
#: and numbers.  CasADi's reader can loop on other text, so it is refused before reading.
_BODY_START = set("CFGJLOSVbdkrx" "fhlnosv" "0123456789+-.")
_HEADER_LINE = re.compile(r"[0-9\s.eE+-]*")


def _structure_error(text: str) -> str | None:
    """Why ``text`` (comments removed) is not laid out as an .nl file, or None."""
    lines = text.splitlines()
    for number, line in enumerate(lines[1:10], start=2):
        if not _HEADER_LINE.fullmatch(line):
            return f"line {number} of the header is not a list of numbers: {line[:40]!r}"
    for number, line in enumerate(lines[10:], start=11):
        if line.strip() and line.lstrip()[0] not in _BODY_START:
            return f"line {number} is not part of an .nl file: {line[:40]!r}"
    return None


def _header_counts(text: str) -> tuple[int, int]:
    """Numbers of variables and constraints from header line 2."""
    fields = text.splitlines()[1].split()
    return int(fields[0]), int(fields[1])


def _is_maximize(text: str) -> bool:
    """True when the first objective segment (``O<i> <sense>``) has sense 1."""
    match = re.search(r"^O\d+\s+(\d+)", text, re.MULTILINE)
    return bool(match) and match.group(1) != "0"


def _used_opcodes(text: str) -> set[int]:
    """All operator codes ``o<N>`` appearing in expression lines."""
    return {int(n) for n in re.findall(r"^o(\d+)$", text, re.MULTILINE)}


def _unsupported_message(reason: str, text: str) -> str:
    """Explain a CasADi reader error: the operator involved and how to rewrite it."""
    if reason in READER_LIMITS:
        return READER_LIMITS[reason]
    opcode = re.search(r'operation: "?(\d+)', reason)
    if opcode:
        codes = [int(opcode.group(1))]
    elif "If-then-else" in reason:
        codes = [c for c in _IF_THEN_ELSE_OPCODES if c in _used_opcodes(text)] or [35]
    elif "Piecewise" in reason:
        codes = [64]
    else:
        return f"the .nl reader failed ({reason}); the file may be truncated or corrupt"
    name, fix = UNSUPPORTED_OPCODES.get(codes[0], (f"operator o{codes[0]}", "rewrite it"))
    return f"{name} is not supported by the .nl reader: {fix}"


def _casadi_reason(err: RuntimeError) -> str:
    """The CasADi message without its ``.../file.cpp:123:`` location prefixes."""
    text = re.sub(r"\S*\.[ch]pp:\d+:\s*", "", str(err)).strip()
    unknown = re.search(r"^Unknown option: \S+", text, re.MULTILINE)
    if unknown:  # CasADi's own methods follow it with a list of similar options
        return unknown.group(0)
    return text.rstrip(".").splitlines()[-1].strip().rstrip(".")


def read_nl(path: Path) -> NlProblem:
    """Import ``path`` (a text ``.nl`` file); raise :class:`NlReadError` on any problem."""
    try:
        raw = path.read_text(errors="replace")
    except OSError as err:
        raise NlReadError(f"cannot open {path}: {err.strerror}") from None
    if not raw.startswith("g") or raw.count("\n") < 10:
        raise NlReadError(f"{path} is not a text-format .nl file (binary .nl is not supported)")
    text, skipped = clean_nl_text(raw)
    broken = _structure_error(text)
    if broken:
        raise NlReadError(f"{path}: {broken}; the file may be truncated or corrupt")
    import casadi  # imported here: `ipopt -v` must not pay for it

    builder = casadi.NlpBuilder()
    with tempfile.TemporaryDirectory() as tmp:
        clean = Path(tmp) / "clean.nl"
        clean.write_text(text)
        try:
            builder.import_nl(str(clean), {})
            n_var, n_con = _header_counts(text)
        except (RuntimeError, ValueError, IndexError) as err:
            reason = _casadi_reason(err) if isinstance(err, RuntimeError) else str(err)
            raise NlReadError(f"{path}: {_unsupported_message(reason, text)}") from None
    return NlProblem(builder, _is_maximize(text), n_var, n_con, skipped)


# --------------------------------------------------------------------------- versions

def _casadi_libraries(pattern: str) -> list[Path]:
    """Solver libraries in the casadi package directory matching ``pattern`` (no plugins)."""
    folder = Path(importlib.util.find_spec("casadi").submodule_search_locations[0])
    return [p for p in sorted(folder.glob(pattern)) if "casadi" not in p.name and p.is_file()]


def ipopt_version() -> str:
    """Ipopt's version, read from the banner string compiled into the bundled library."""
    for lib in _casadi_libraries("*ipopt*"):
        if lib.suffix == ".la" or "sipopt" in lib.name:
            continue
        found = re.search(rb"This is Ipopt version (\d+\.\d+\.\d+)", lib.read_bytes())
        if found:
            return found.group(1).decode()
    return "unknown"


def library_version(name: str) -> str:
    """The version suffix of a bundled ``lib<name>.so.X.Y.Z`` (e.g. ``4.8.9``), or ``unknown``."""
    for lib in _casadi_libraries(f"lib{name}.so.*"):
        found = re.search(r"(\d+\.\d+\.\d+)$", lib.name)
        if found:
            return found.group(1)
    return "unknown"


def casadi_version() -> str:
    """The version of the installed casadi wheel."""
    return importlib.metadata.version("casadi")


def _ipopt_version_line() -> str:
    return (f"Ipopt {ipopt_version()} (CasADi {casadi_version()} bundle, linear solver MUMPS), "
            "AMPL driver pyamplify")


def _bonmin_version_line() -> str:
    return (f"bonmin (CasADi {casadi_version()} bundle, libbonmin {library_version('bonmin')}, "
            f"Ipopt {ipopt_version()}), AMPL driver pyamplify")


# --------------------------------------------------------------------------- solving

@contextlib.contextmanager
def _working_directory(path: Path) -> Iterator[None]:
    """Run the block inside ``path`` (the solvers read ``*.opt`` from the cwd themselves)."""
    previous = Path.cwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(previous)


@contextlib.contextmanager
def _silenced_output() -> Iterator[None]:
    """Send file descriptors 1 and 2 to /dev/null for the block (C++ solver output too)."""
    sys.stdout.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        os.dup2(null.fileno(), 2)
    try:
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)


def solver_option_dict(spec: SolverSpec, options: SolverOptions) -> dict[str, object]:
    """Options for the CasADi plugin: names without the ``bonmin.`` prefix, files absolute."""
    result: dict[str, object] = {}
    for name, value in options.solver.items():
        if spec.option_prefix and name.startswith(spec.option_prefix):
            name = name[len(spec.option_prefix):]
        if name == "output_file":
            value = str(Path(str(value)).resolve())
        result[name] = value
    return result


def _nlpsol_options(spec: SolverSpec, plugin_opts: dict, discrete: list[bool]) -> dict:
    """The full CasADi ``nlpsol`` options (CasADi's own timing table switched off).

    ``expand`` turns the MX graph the .nl import builds into SX before the derivatives
    are generated: for the 18-DOF Spot model evaluation is ~10x faster and the Hessian
    graph is built ~4x faster than on MX.
    """
    opts: dict[str, object] = {"print_time": False, "expand": True, **spec.defaults}
    if spec.nested_options:
        opts[spec.plugin] = plugin_opts
    else:
        opts.update(plugin_opts)
    if spec.discrete:
        opts["discrete"] = discrete
    return opts


def _run_casadi(spec: SolverSpec, problem: NlProblem, plugin_opts: dict) -> tuple[dict, dict]:
    """Build and call the CasADi solver; return (result, stats). CasADi errors propagate."""
    b = problem.builder
    import casadi

    start = time.perf_counter()
    nlp = {"x": casadi.vertcat(*b.x), "f": b.f, "g": casadi.vertcat(*b.g)}
    opts = _nlpsol_options(spec, plugin_opts, list(b.discrete))
    solver = casadi.nlpsol("solver", spec.plugin, nlp, opts)
    setup_s = time.perf_counter() - start
    result = solver(x0=b.x_init, lbx=b.x_lb, ubx=b.x_ub, lbg=b.g_lb, ubg=b.g_ub,
                    lam_g0=b.lambda_init)
    return result, solver.stats() | {"setup_s": setup_s}


def _option_rejected(spec: SolverSpec, name: str, value: object) -> bool:
    """True if the solver rejects ``name=value`` on its own (tiny probe, output silenced)."""
    import casadi

    x = casadi.MX.sym("x")
    opts = _nlpsol_options(spec, {name: value}, [False])
    try:
        with _silenced_output():
            casadi.nlpsol("probe", spec.plugin, {"x": x, "f": x ** 2}, opts)(x0=0)
    except RuntimeError:
        return True
    return False


def _option_error(spec: SolverSpec, options: SolverOptions, plugin_opts: dict,
                  reason: str) -> DriverError:
    """Name the rejected option (asking the solver one option at a time if needed)."""
    named = re.search(r"(?:No such \w+ option|Unknown option): (\S+)", reason)
    bad = named.group(1) if named else next(
        (n for n, v in plugin_opts.items() if _option_rejected(spec, n, v)), None)
    if bad is None:
        return DriverError(f"the solver rejected the options: {reason}", EXIT_USAGE)
    full = bad if bad in options.source else spec.option_prefix + bad
    value = plugin_opts.get(bad, options.solver.get(full))
    problem = "unknown option" if named else "invalid value or type"
    origin = options.source.get(full, "options")
    return DriverError(f"{problem} {full}={value!r} (from {origin})", EXIT_USAGE)


def _is_option_failure(reason: str) -> bool:
    """Whether a CasADi error message is about options rather than the problem."""
    return bool(re.search(r"No such \w+ option|Unknown option|Invalid options|type mismatch",
                          reason))


def solve(spec: SolverSpec, problem: NlProblem, options: SolverOptions) -> tuple[dict, dict]:
    """Solve ``problem``; option errors and solver crashes become :class:`DriverError`."""
    plugin_opts = solver_option_dict(spec, options)
    with tempfile.TemporaryDirectory() as empty, _working_directory(Path(empty)):
        try:
            return _run_casadi(spec, problem, plugin_opts)
        except RuntimeError as err:
            reason = _casadi_reason(err)
            if _is_option_failure(reason):
                raise _option_error(spec, options, plugin_opts, reason) from None
            if "Ill-posed problem detected" in reason:
                return _inconsistent_bounds(spec, problem, reason)
            raise DriverError(f"{spec.name} failed: {reason}", EXIT_SOLVER) from None


def _inconsistent_bounds(spec: SolverSpec, problem: NlProblem,
                         reason: str) -> tuple[dict, dict]:
    """Report a lower bound above an upper bound as infeasible, like Ipopt does."""
    print(f"\nEXIT: Problem has inconsistent variable bounds or constraint sides ({reason}).")
    result = {"x": problem.builder.x_init, "lam_g": [0.0] * problem.n_con,
              "lam_x": [0.0] * problem.n_var, "f": math.nan}
    return result, {"return_status": spec.infeasible_status, "iter_count": 0,
                    "unified_return_status": "SOLVER_RET_INFEASIBLE"}


# --------------------------------------------------------------------------- .sol

def _floats(values: object) -> list[float]:
    """A CasADi DM (or list) as a flat list of floats."""
    return [float(v) for v in (values.full().ravel() if hasattr(values, "full") else values)]


def ipopt_sol(problem: NlProblem, result: dict, stats: dict) -> SolFile:
    """The ``.sol`` contents for an Ipopt run, with multipliers in AMPL's sign convention.

    CasADi returns Ipopt's own multipliers for min f (f negated when maximizing):
    ``lam_g`` = Ipopt's lambda and ``lam_x`` = z_U - z_L.  The AMPL build of Ipopt writes
    -lambda, z_L, -z_U for minimization and lambda, -z_L, z_U for maximization.
    """
    status = stats["return_status"]
    code, text = IPOPT_RESULTS.get(status, (IPOPT_OTHER, f"Unknown Error ({status})"))
    sign = 1.0 if problem.maximize else -1.0
    lam_x = _floats(result["lam_x"])
    z_lower = [max(-v, 0.0) for v in lam_x]
    z_upper = [max(v, 0.0) for v in lam_x]
    return SolFile(
        message=f"Ipopt {ipopt_version()}: {text}", n_con=problem.n_con, n_var=problem.n_var,
        solve_result_num=code, duals=[sign * v for v in _floats(result["lam_g"])],
        primals=_floats(result["x"]),
        var_suffixes={"ipopt_zL_out": [-sign * z for z in z_lower],
                      "ipopt_zU_out": [sign * z for z in z_upper]})


def bonmin_sol(problem: NlProblem, result: dict, stats: dict) -> SolFile:
    """The ``.sol`` contents for a Bonmin run (primal values only, as Bonmin writes)."""
    status = stats["return_status"]
    code, text, has_solution = BONMIN_RESULTS.get(
        status, (BONMIN_ERROR, f"Error encountered in optimization ({status}).", False))
    primals = _floats(result["x"]) if has_solution else []
    if has_solution and not math.isfinite(float(result["f"])):
        code, primals = BONMIN_NO_SOLUTION.get(code, code), []
    return SolFile(message=f"bonmin: {text}", n_con=problem.n_con, n_var=problem.n_var,
                   solve_result_num=code, primals=primals)


# --------------------------------------------------------------------------- command line

USAGE = "usage: {name} stub[.nl] [-AMPL] [key=value ...] | -v | --version | -="


def _options_help(spec: SolverSpec) -> str:
    """Short text for ``-=``: where the options are documented and how to pass them."""
    docs = spec.docs
    return (f"{spec.name} accepts the solver's own options as key=value words, in the "
            f"{spec.name}_options environment variable, or in {spec.name}.opt "
            f"(one 'name value' per line; option_file_name=FILE picks another file).\n"
            f"AMPL keywords: maxit (= max_iter), outlev (= print_level), wantsol, "
            f"halt_on_ampl_error, option_file_name.\nFull list: {docs}")


def _nl_path(stub: str) -> tuple[Path, Path]:
    """The ``.nl`` file for ``stub`` (with or without the suffix) and its ``.sol`` file."""
    base = stub[:-3] if stub.endswith(".nl") else stub
    return Path(base + ".nl"), Path(base + ".sol")


@dataclass
class Invocation:
    """A parsed command line."""

    stub: str | None = None
    ampl: bool = False
    words: list[str] = field(default_factory=list)
    action: str = "solve"


def parse_command_line(args: list[str]) -> Invocation:
    """Split the arguments into stub, ``-AMPL`` flag, option words and special actions."""
    inv = Invocation()
    for arg in args:
        if arg in ("-v", "--version"):
            inv.action = "version"
        elif arg == "-=":
            inv.action = "options"
        elif arg in ("-h", "--help", "-?"):
            inv.action = "help"
        elif arg == "-AMPL":
            inv.ampl = True
        elif arg.startswith("-"):
            raise DriverError(f"unknown flag {arg} ({USAGE})", EXIT_USAGE)
        elif "=" in arg or inv.stub is not None:
            inv.words.append(arg)
        else:
            inv.stub = arg
    if inv.action == "solve" and inv.stub is None:
        raise DriverError("no .nl file given", EXIT_USAGE)
    return inv


def _wants_sol(inv: Invocation, options: SolverOptions) -> bool:
    """A ``.sol`` file is written with ``-AMPL`` or when ``wantsol`` has bit 1 set."""
    wantsol = options.driver.get("wantsol", 0)
    return inv.ampl or (isinstance(wantsol, int) and bool(wantsol & 1))


def _solve_stub(spec: SolverSpec, inv: Invocation) -> None:
    """Read the ``.nl``, solve, print the outcome and write the ``.sol`` file."""
    try:
        options = gather_options(spec.name, inv.words)
    except (OptionError, OSError) as err:
        raise DriverError(str(err), EXIT_USAGE) from None
    nl_path, sol_path = _nl_path(inv.stub)
    start = time.perf_counter()
    try:
        problem = read_nl(nl_path)
    except NlReadError as err:
        raise DriverError(str(err), EXIT_NL) from None
    read_s = time.perf_counter() - start
    _announce(spec, problem, options)
    result, stats = solve(spec, problem, options)
    sol = spec.sol(problem, result, stats)
    print(f"\n{sol.message}\n", flush=True)
    if str(options.solver.get("print_timing_statistics", "no")).lower() == "yes":
        print(f"pyamplify driver: .nl read {read_s:.3f} s, derivative setup "
              f"{stats.get('setup_s', 0.0):.3f} s (before the solver's own timing)", flush=True)
    if _wants_sol(inv, options):
        write_sol(sol_path, sol)


def _announce(spec: SolverSpec, problem: NlProblem, options: SolverOptions) -> None:
    """Print the notes real Ipopt prints before solving (options file, ignored items)."""
    if options.option_file is not None and options.option_file.name != f"{spec.name}.opt":
        print(f'Using option file "{options.option_file}".\n')
    for name in problem.ignored_suffixes:
        print(f"Note: suffix {name!r} in the .nl file is ignored.")
    n_discrete = sum(problem.builder.discrete)
    if n_discrete and not spec.discrete:
        print(f"==> Warning: Treating {n_discrete} binary and integer variables as continuous.\n")
    sys.stdout.flush()


def run(spec: SolverSpec, args: list[str]) -> int:
    """Run the program ``spec`` with ``args``; return the exit status."""
    try:
        inv = parse_command_line(args)
        if inv.action == "version":
            print(spec.version())
        elif inv.action == "options":
            print(_options_help(spec))
        elif inv.action == "help":
            print(USAGE.format(name=spec.name))
        else:
            _solve_stub(spec, inv)
    except DriverError as err:
        sys.stdout.flush()
        message = str(err).replace("\n", "; ").replace("{name}", spec.name)
        print(f"{spec.name}: error: {message}", file=sys.stderr)
        return err.code
    return EXIT_OK


IPOPT = SolverSpec(name="ipopt", plugin="ipopt", discrete=False, option_prefix="", sol=ipopt_sol,
                   version=_ipopt_version_line, docs="https://coin-or.github.io/Ipopt/OPTIONS.html",
                   infeasible_status="Infeasible_Problem_Detected")
BONMIN = SolverSpec(name="bonmin", plugin="bonmin", discrete=True, option_prefix="bonmin.",
                    sol=bonmin_sol, version=_bonmin_version_line,
                    docs="https://coin-or.github.io/Bonmin/option_table.html",
                    infeasible_status="INFEASIBLE")


def ipopt_main(argv: list[str] | None = None) -> int:
    """Console entry point of ``ipopt``."""
    return run(IPOPT, sys.argv[1:] if argv is None else argv)


def bonmin_main(argv: list[str] | None = None) -> int:
    """Console entry point of ``bonmin``."""
    return run(BONMIN, sys.argv[1:] if argv is None else argv)
