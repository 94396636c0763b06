"""The solver portfolio: every CasADi-bundled solver that solves an NLP read from a ``.nl``.

Each solver is an AMPL-protocol program of its own name (``uno stub -AMPL key=value ...``)
built on :mod:`pyamplify.solvers.driver`: same command line, option sources, exit codes
and ``.sol`` layout as ``ipopt``.  Input: the program name (``sys.argv[0]``) and its
arguments.  Output: the solver log on stdout and ``stub.sol`` whose message reads
``<solver> <version>: <outcome> (return status ..., N iterations)``.

:data:`SOLVERS` maps program names to their specs; :data:`NOT_EXPOSED` lists the CasADi
plugins that were tried and why they are not programs.
"""
from __future__ import annotations

import ctypes
import sys
from dataclasses import dataclass
from pathlib import Path

from pyamplify.solvers.amplsol import SolFile
from pyamplify.solvers.driver import (BONMIN, EXIT_USAGE, IPOPT, NlProblem, SolverSpec,
                                      _casadi_libraries, _floats, casadi_version,
                                      ipopt_version, library_version, run)


@dataclass(frozen=True)
class Outcomes:
    """How a solver's ``return_status`` values read: a local optimum, or local infeasibility.

    Anything else is judged by CasADi's ``unified_return_status`` (a limit or a failure);
    CasADi's ``success`` flag is not used (SLEQP reports success at a dead point).
    """

    optimal: frozenset
    infeasible: frozenset = frozenset()


def _code(stats: dict, outcomes: Outcomes) -> tuple[int, str]:
    """AMPL ``solve_result_num`` and a short text for one CasADi run."""
    status, unified = stats.get("return_status"), stats.get("unified_return_status")
    if status in outcomes.optimal:
        return 0, "Locally optimal solution found"
    if status in outcomes.infeasible or unified == "SOLVER_RET_INFEASIBLE":
        return 200, "Converged to a locally infeasible point"
    if unified == "SOLVER_RET_LIMITED":
        return 400, "Iteration or time limit reached"
    return 500, "Solver failure"


def portfolio_sol(label: str, outcomes: Outcomes, problem: NlProblem, result: dict,
                  stats: dict) -> SolFile:
    """The ``.sol`` contents: primal point, AMPL-signed duals and the outcome.

    CasADi returns the multipliers of every plugin in one convention (those of min f), so
    the duals are signed as in :func:`pyamplify.solvers.driver.ipopt_sol`.
    """
    code, text = _code(stats, outcomes)
    sign = 1.0 if problem.maximize else -1.0
    message = (f"{label}: {text} (return status {stats.get('return_status')!r}, "
               f"{stats.get('iter_count', 0)} iterations)")
    return SolFile(message=message, n_con=problem.n_con, n_var=problem.n_var,
                   solve_result_num=code, duals=[sign * v for v in _floats(result["lam_g"])],
                   primals=_floats(result["x"]))


@dataclass(frozen=True)
class Entry:
    """One portfolio solver: CasADi plugin, display name, outcomes and documentation."""

    name: str
    plugin: str
    label: str
    outcomes: Outcomes
    docs: str
    nested_options: bool = True
    defaults: tuple = ()

    def version(self) -> str:
        """The solver's version (its library's, or CasADi's for CasADi's own methods)."""
        return _VERSIONS.get(self.name, casadi_version)()

    def spec(self) -> SolverSpec:
        """The driver spec of this solver."""
        return SolverSpec(
            name=self.name, plugin=self.plugin, discrete=False, option_prefix="",
            sol=lambda p, r, s: portfolio_sol(f"{self.label} {self.version()}", self.outcomes,
                                              p, r, s),
            version=lambda: (f"{self.label} {self.version()} (CasADi {casadi_version()} "
                             f"bundle, plugin {self.plugin}), AMPL driver pyamplify"),
            docs=self.docs, infeasible_status="inconsistent bounds",
            nested_options=self.nested_options, defaults=dict(self.defaults))


def uno_version() -> str:
    """Uno's version from its C API ``uno_get_version(int*, int*, int*)``."""
    libs = _casadi_libraries("libuno.so")
    if not libs:
        return "unknown"
    parts = [ctypes.c_int32() for _ in range(3)]
    ctypes.CDLL(str(libs[0])).uno_get_version(*(ctypes.byref(p) for p in parts))
    return ".".join(str(p.value) for p in parts)


_VERSIONS = {
    "uno": uno_version,
    "fatrop": lambda: library_version("fatrop"),
    "sleqp": lambda: library_version("sleqp"),
}

#: CasADi's SQP methods stop on a failed QP subproblem with a status instead of an exception.
_QP_FAILURE_IS_A_STATUS = (("qpsol_options", {"error_on_fail": False}),)

ENTRIES = [
    Entry("uno", "uno", "Uno", Outcomes(frozenset({"Converged with feasible KKT point"}),
                                        frozenset({"Converged with infeasible stationary point"})),
          "https://github.com/cvanaret/Uno/blob/main/docs/options.md (preset=filtersqp by "
          "default; note: CasADi's Uno interface ignores unknown option names)"),
    Entry("fatrop", "fatrop", "Fatrop", Outcomes(frozenset({0})),
          "https://github.com/meco-group/fatrop (options as in Ipopt: max_iter, tol, ...)"),
    Entry("sleqp", "sleqp", "SLEQP", Outcomes(frozenset({"optimal"}), frozenset({"infeasible"})),
          "https://github.com/chrhansk/sleqp"),
    Entry("sqpmethod", "sqpmethod", "CasADi sqpmethod",
          Outcomes(frozenset({"Solve_Succeeded"})),
          "https://web.casadi.org/python-api/#nlpsol (sqpmethod; options at the top level, "
          "e.g. max_iter, qpsol)", nested_options=False, defaults=_QP_FAILURE_IS_A_STATUS),
    Entry("qrsqp", "qrsqp", "CasADi qrsqp", Outcomes(frozenset({"Solve_Succeeded"})),
          "https://web.casadi.org/python-api/#nlpsol (qrsqp; options at the top level)",
          nested_options=False, defaults=_QP_FAILURE_IS_A_STATUS),
]

#: Program name -> driver spec, ipopt and bonmin first.
SOLVERS: dict[str, SolverSpec] = {"ipopt": IPOPT, "bonmin": BONMIN,
                                  **{e.name: e.spec() for e in ENTRIES}}

#: CasADi nlpsol plugins tried on HS071 and the demos and not exposed, with the reason.
NOT_EXPOSED = {
    "blocksqp": "needs the HSL linear solver MA27, which the wheel does not ship "
                "(with linsol=mumps CasADi reports that MUMPS gives no inertia)",
    "alpaqa": "solves HS071 but stops at its iteration limit, infeasible, on every demo",
    "feasiblesqpmethod": "needs a feasible initial point (No_Feasible_Initialization on "
                         "HS071 and every demo)",
    "scpgen": "has no default QP solver ('qpsol' must be set) and is meant for lifted "
              "Newton on problems with explicit structure",
    "madnlp": "plugin present but its Julia library libMad.so is not shipped",
    "ccopt": "plugin present but its library libMad.so is not shipped",
    "knitro": "commercial: libknitro.so is not shipped",
    "snopt": "commercial: libsnopt7.so is not shipped",
    "worhp": "commercial: libworhp.so is not shipped",
    "conopt": "commercial: libconopt.so.4 is not shipped",
    "ampl": "calls an external AMPL solver program itself (and needs SX expressions)",
}


def version_number(name: str) -> str:
    """The bare version of solver program ``name`` (e.g. ``3.14.19`` for ipopt)."""
    numbers = {"ipopt": ipopt_version, "bonmin": lambda: library_version("bonmin"),
               **{e.name: e.version for e in ENTRIES}}
    return numbers[name]()


def run_named(name: str, args: list[str]) -> int:
    """Run the solver program ``name`` with ``args``; an unknown name is a usage error."""
    spec = SOLVERS.get(name)
    if spec is None:
        print(f"pyamplify solver driver: error: unknown solver {name!r}; "
              f"expected one of {sorted(SOLVERS)}", file=sys.stderr)
        return EXIT_USAGE
    return run(spec, args)


def main(argv: list[str] | None = None) -> int:
    """Console entry point shared by the portfolio programs: the program name picks the solver."""
    return run_named(Path(sys.argv[0]).stem, sys.argv[1:] if argv is None else argv)
