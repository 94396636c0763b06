"""Solving an instance with Pyomo's ASL interface: a local portfolio program, or NEOS.

Input: a built instance, a solver name, options, ``tee`` and ``manager`` (``None``: the
local AMPL-protocol program of that name, see :mod:`pyamplify.solvers.portfolio`;
``"neos"``: Pyomo's NEOS solver manager, unchanged, see :mod:`pyamplify.neos_client`).
Output: the dict ``pyamplify.api.solve`` builds its SolveResult from (status, iterations,
write_s, sizes, versions, loaded: whether a point came back).  The status is the termination condition Pyomo reads from the
``.sol`` file; iterations are read from the ``.sol`` message when the solver wrote them
there (the portfolio programs do; Ipopt's message, as in its AMPL build, does not).
"""
from __future__ import annotations

import logging
import re
import shutil

from pyamplify.errors import AmplifyError

_ITERATIONS = re.compile(r"(\d+) iterations")
_VERSION = re.compile(r"^[^:]*?(\d+\.\d+(?:\.\d+)?)[^:]*:")


class _Collect(logging.Handler):
    """Keeps the messages Pyomo's NEOS manager logs (the server's error lines among them)."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.lines: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.lines += [line for line in record.getMessage().splitlines() if line.strip()]


def _local(inst, solver: str, options: dict, tee: bool):
    """Solve with the local program ``solver`` through Pyomo's ASL interface."""
    from pyomo.environ import SolverFactory

    from pyamplify.solvers.path import ensure_solvers_on_path
    from pyamplify.solvers.portfolio import SOLVERS

    if solver not in SOLVERS:
        raise AmplifyError(f"solver {solver!r} is not one of the local solvers "
                           f"{sorted(SOLVERS)} (`pyamplify solvers` lists them)")
    ensure_solvers_on_path()
    if shutil.which(solver) is None:
        raise AmplifyError(f"the solver program {solver!r} is not on PATH "
                           "(fix: reinstall pyamplify, e.g. pip install -e .)")
    return SolverFactory(solver).solve(inst, tee=tee, load_solutions=False, options=options,
                                       symbolic_solver_labels=False)


def _neos(inst, solver: str, options: dict, tee: bool):
    """Solve on NEOS (or a ``pyamplify neos-serve``) with Pyomo's NEOS solver manager."""
    from pyomo.opt import SolverManagerFactory
    from pyomo.opt.parallel.manager import ActionManagerError

    from pyamplify.neos_client import configure, require_email, server_address

    require_email()
    configure()
    manager = SolverManagerFactory("neos")
    if manager.kestrel.neos is None:
        raise AmplifyError(f"the NEOS server {server_address()} cannot be reached: "
                           f"{manager.kestrel.connect_error}")
    collect = _Collect()
    log = logging.getLogger("pyomo.neos")
    log.addHandler(collect)
    log.propagate = False  # the failure is raised below with the server's words
    try:
        return manager.solve(inst, opt=solver, options=options, tee=tee, load_solutions=False,
                             symbolic_solver_labels=False)
    except (ActionManagerError, RuntimeError) as err:
        said = "; ".join([ln for ln in collect.lines if ln.startswith("Error: ")][:3]
                         or collect.lines[-3:]) or "no message"
        raise AmplifyError(f"NEOS ({server_address()}) job with solver {solver!r} failed: "
                           f"{' '.join(str(err).split())} (server: {said})") from None
    finally:
        log.removeHandler(collect)
        log.propagate = True


def _sizes(inst, results) -> tuple[int, int, int]:
    """(variables, equalities, inequalities) of the NLP sent: the variable count of the
    ``.sol`` header (counted on the instance when no point came back), the constraints
    counted on the instance (all active ones are written)."""
    from pyamplify.api import problem_sizes

    n_vars, n_eq, n_ineq = problem_sizes(inst)
    return results.problem[0].number_of_variables or n_vars, n_eq, n_ineq


def solve_asl(inst, solver: str, options: dict, tee: bool, manager: str | None) -> dict:
    """Solve ``inst``; load the returned point (if any) and return the route's figures."""
    from pyamplify.api import _versions
    from pyamplify.solvers.portfolio import version_number

    if manager not in (None, "neos"):
        raise AmplifyError(f"unknown solver manager {manager!r} (fix: manager='neos' or None)")
    results = (_local if manager is None else _neos)(inst, solver, options, tee)
    sizes = _sizes(inst, results)
    loaded = len(results.solution) > 0  # Pyomo reads no point for a solver failure (5xx)
    if loaded:
        inst.solutions.load_from(results)
    message = str(results.solver.message or "").replace("\\x3a", ":")  # Pyomo escapes ':'
    iterations = _ITERATIONS.search(message)
    version = _VERSION.match(message)
    versions = _versions(None) | {solver: version.group(1) if version else (
        version_number(solver) if manager is None else "unknown")}
    return {"status": str(results.solver.termination_condition),
            "iterations": int(iterations.group(1)) if iterations else None,
            "write_s": None, "sizes": sizes, "versions": versions, "loaded": loaded}
