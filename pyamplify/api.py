"""Python entry points: ``solve`` a problem file on a data file, evaluate ``dynamics``.

Both build the same Pyomo model the CLI and ``pyomo solve`` build; nothing is computed
outside the model's own Expressions.
"""
from __future__ import annotations

import importlib.util
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pyomo.environ import Constraint, Objective, value

from pyamplify.datafile import DataSource, data_portal, instantiate, normalise
from pyamplify.errors import AmplifyError, DataError
from pyamplify.evaluate import evaluate

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS, DATA = ROOT / "problems", ROOT / "data"
JSON_KEYS = ("demo", "objective", "status", "iterations", "n_vars", "n_eq", "n_ineq",
             "build_s", "solve_s", "total_s", "solver", "versions")


@dataclass
class SolveResult:
    """Outcome of one solve. Times in seconds; trajectory arrays at integer grid points."""

    demo: str
    objective: float | None
    status: str
    iterations: int | None
    n_vars: int | None
    n_eq: int | None
    n_ineq: int | None
    build_s: float
    write_s: float | None
    solve_s: float
    total_s: float
    solver: str
    versions: dict[str, str]
    max_violation: float | None = None
    reported: dict[str, float] = field(default_factory=dict)
    trajectory: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    instance: Any = field(default=None, repr=False)

    def to_json(self) -> dict:
        """The stable JSON record of ``pyamplify run --json`` (JSON_KEYS first, then the
        other fields, then the problem's REPORTED quantities such as Spot's ``obj2``)."""
        d = asdict(self)
        for k in ("trajectory", "instance"):
            d.pop(k)
        reported = d.pop("reported")
        return {k: d.pop(k) for k in JSON_KEYS} | d | reported

    def summary(self) -> str:
        """Human-readable multi-line summary."""
        obj = "n/a" if self.objective is None else f"{self.objective:.10g}"
        return (f"{self.demo}: {self.status}, objective {obj}, {self.iterations} iterations\n"
                f"  NLP: {self.n_vars} variables, {self.n_eq} equalities, "
                f"{self.n_ineq} inequalities; max violation {self.max_violation:.2e}\n"
                f"  time: build {self.build_s:.3f} s, NL write {self.write_s or 0:.3f} s, "
                f"solve {self.solve_s:.3f} s, total {self.total_s:.3f} s\n"
                f"  solver: {self.solver} ({self.versions.get(self.solver, '?')})")


def load_problem(path: str | Path):
    """The module-level ``model`` of a problem file."""
    path = Path(path)
    if not path.is_file():
        raise DataError("no such problem file", file=str(path),
                        fix=f"use one of {sorted(p.stem for p in PROBLEMS.glob('*.py'))}")
    spec = importlib.util.spec_from_file_location(f"pyamplify_problem_{path.stem}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    if not hasattr(mod, "model"):
        raise DataError("the problem file defines no module-level `model`", file=str(path))
    return mod.model


def demo_files(demo: str) -> tuple[Path, Path]:
    """(problem file, default data file) of a demo name such as 'acrobot'."""
    from pyamplify.demos import PROBLEM_OF

    return PROBLEMS / f"{PROBLEM_OF.get(demo, demo)}.py", DATA / f"{demo}.dat"


def demo_solver(demo: str | None) -> str:
    """The solver a demo is run with when none is given (ipopt unless DEMO_SOLVERS says)."""
    from pyamplify.demos import DEMO_SOLVERS

    return DEMO_SOLVERS.get(demo, "ipopt")


def _nl_sizes(workdir: Path) -> tuple[int, int, int]:
    """(variables, equalities, inequalities) from the header of the NL file Pyomo wrote."""
    nl = next(workdir.glob("*.nl"))
    with nl.open() as f:
        f.readline()
        n_vars, n_cons, _, _, n_eq = (int(x) for x in f.readline().split()[:5])
    return n_vars, n_eq, n_cons - n_eq


def max_violation(inst) -> float:
    """Largest bound violation of the active constraints at the loaded point."""
    worst, cache = 0.0, {}
    for cd in inst.component_data_objects(Constraint, active=True):
        body = evaluate(cd.body, cache)
        lo, hi = value(cd.lower), value(cd.upper)
        worst = max(worst, 0.0 if lo is None else lo - body, 0.0 if hi is None else body - hi)
    return worst


def trajectory(inst) -> dict[str, np.ndarray]:
    """t, q, v, a, u at the integer grid points (columns), joints as rows."""
    ks = [k for k in inst.GRID0 if float(k) == int(k)]
    out = {"t": np.array([value(inst.t[k]) for k in ks])}
    for name in ("q", "v", "a", "u"):
        var = getattr(inst, name)
        out[name] = np.array([[var[j, k].value for k in ks] for j in inst.Q], dtype=float)
    return out


def _versions(solver_version) -> dict[str, str]:
    import casadi
    import pyomo.version

    from pyamplify import __version__

    v = {"pyamplify": __version__, "pyomo": pyomo.version.version, "casadi": casadi.__version__}
    if solver_version:
        v["ipopt"] = ".".join(str(x) for x in solver_version)
    return v


def _solve_v2(inst, options: dict, tee: bool):
    """Ipopt through pyomo.contrib.solver; the problem statement already presolved the NLP."""
    from pyomo.contrib.solver.common.factory import SolverFactory

    from pyamplify.solvers.path import ensure_solvers_on_path

    ensure_solvers_on_path()
    with tempfile.TemporaryDirectory(prefix="pyamplify-") as tmp:
        res = SolverFactory("ipopt").solve(
            inst, tee=tee, solver_options=options, working_dir=tmp, symbolic_solver_labels=False,
            writer_config={"linear_presolve": False}, raise_exception_on_nonoptimal_result=False,
            load_solutions=False)
        sizes = _nl_sizes(Path(tmp))
    _load_last_point(res)
    timer = res.timing_info.timer
    status = res.termination_condition.name
    return {"status": "optimal" if status == "convergenceCriteriaSatisfied" else status,
            "iterations": res.extra_info.iteration_count,
            "write_s": timer.timers["write_nl_file"].total_time,
            "sizes": sizes, "versions": _versions(res.solver_version)}


def problem_sizes(inst) -> tuple[int, int, int]:
    """(variables, equalities, inequalities) of the active problem, as the NL writer counts."""
    from pyomo.core.expr.visitor import identify_variables

    rows = list(inst.component_data_objects(Constraint, active=True))
    exprs = [cd.body for cd in rows] + [o.expr for o in inst.component_data_objects(
        Objective, active=True)]
    free = {id(x) for e in exprs for x in identify_variables(e, include_fixed=False)}
    n_eq = sum(1 for cd in rows if cd.equality)
    return len(free), n_eq, len(rows) - n_eq


def _load_last_point(res) -> None:
    """Load the solver's final point, optimal or not (an iteration limit keeps its iterate).

    Without a point (a solver error) the variables keep their seeds.
    """
    from pyomo.contrib.solver.common.results import SolutionStatus

    if res.solution_status != SolutionStatus.noSolution:
        res.solution_loader.load_vars()


def solve(demo: str | None = None, *, problem: str | Path | None = None,
          data: DataSource | None = None, solver: str | None = None,
          options: dict | None = None, tee: bool = False,
          manager: str | None = None) -> SolveResult:
    """Build the problem on its data, solve it and return a SolveResult.

    ``solve('acrobot')`` uses problems/acrobot.py and data/acrobot.dat; ``problem=`` and
    ``data=`` (a .dat/.json path or a data dict) override either.  ``solver`` is a program
    of the portfolio (``pyamplify solvers``); None picks the demo's solver
    (``pyamplify.demos.DEMO_SOLVERS``, else ipopt).  Ipopt runs through pyomo.contrib.solver,
    the others through Pyomo's ASL interface.  ``manager='neos'`` sends the job through
    Pyomo's NEOS client (needs NEOS_EMAIL; see pyamplify.neos_client); ``write_s`` is then None.
    """
    if demo is None and problem is None:
        raise AmplifyError("give a demo name or a problem file")
    t0 = time.perf_counter()
    default_problem, default_data = demo_files(demo) if demo else (None, None)
    model = load_problem(problem or default_problem)
    inst = instantiate(model, data if data is not None else default_data)
    build_s = time.perf_counter() - t0
    solver = solver or demo_solver(demo)
    if solver == "ipopt" and manager is None:
        out = _solve_v2(inst, dict(options or {}), tee)
    else:
        from pyamplify.asl_route import solve_asl

        out = solve_asl(inst, solver, dict(options or {}), tee, manager)
    total_s = time.perf_counter() - t0
    obj = next(inst.component_data_objects(Objective, active=True))
    n_vars, n_eq, n_ineq = out["sizes"]
    objective = value(obj, exception=False) if out.get("loaded", True) else None
    return SolveResult(
        demo=demo or Path(problem).stem, objective=objective, status=out["status"],
        iterations=out["iterations"], n_vars=n_vars, n_eq=n_eq, n_ineq=n_ineq, build_s=build_s,
        write_s=out["write_s"], solve_s=total_s - build_s - (out["write_s"] or 0.0),
        total_s=total_s,
        solver=solver, versions=out["versions"], max_violation=max_violation(inst),
        reported=reported(inst), trajectory=trajectory(inst), instance=inst)


def reported(inst) -> dict[str, float]:
    """Values of the components a problem lists in its ``REPORTED`` attribute."""
    return {name: value(getattr(inst, name), exception=False)
            for name in getattr(inst, "REPORTED", ())}


_SINGLE_POINT_GRID = {
    "GRID_MAX": 0, "SUBPHASES": [1.1], "DAT_MODULES": ["DYNAMICS"], "DAT_GRID": {"DYNAMICS": [0]},
    "subphases": {(1.1, "PHASE"): 1, (1.1, "BEG"): 0, (1.1, "END"): 0},
}
_ROBOT_FIELDS = ("nq", "robot", "spat_ag")
_CONSTRAINT_FIELDS = ("nr", "constraint")


def _robot_data(data, fields: tuple[str, ...] = _ROBOT_FIELDS) -> dict:
    """The ``fields`` of a data path, a data dict or an object with ``to_data()``."""
    if hasattr(data, "to_data"):
        data = data.to_data()
    if isinstance(data, (str, Path)):
        portal = data_portal(None, data)
        return {name: portal.data(name) for name in fields if name in portal.keys()}
    d = normalise(data)[None]
    return {name: (d[name][None] if set(d[name]) == {None} else d[name])
            for name in fields if name in d}


def _state_instance(data, q, v, fields: tuple[str, ...], grid: dict):
    """Instance of the core model on ``grid`` with q, v set at every grid point."""
    from pyamplify.core import amplify_model

    robot = _robot_data(data, fields)
    # joint limits only bound q in a solve; random states may lie outside them
    robot["robot"] = {k: x for k, x in robot["robot"].items() if k[1] not in ("Q_LB", "Q_UB")}
    inst = instantiate(amplify_model("state"), normalise(robot | grid))
    q, v = np.asarray(q, float), np.asarray(v, float)
    n = len(inst.Q)
    if q.shape != (n,) or v.shape != (n,):
        raise AmplifyError(f"q and v must have shape ({n},), got {q.shape} and {v.shape}")
    for k in inst.GRID0:
        for j in inst.Q:
            inst.q[j, k].value, inst.v[j, k].value = q[j - 1], v[j - 1]
    return inst


def dynamics(data, q, v) -> tuple[np.ndarray, np.ndarray]:
    """M(q) and b(q, v) (SI units, joint order of the robot table) from the model Expressions.

    ``data``: a data file (.dat/.json, or an original Amplify .dat), a data dict, or robot
    data with ``to_data()`` (e.g. pyamplify.robot_from_urdf); only nq, robot (without the
    joint limits, which do not enter M and b) and spat_ag are used.
    """
    from pyamplify.crba import M_entry

    inst = _state_instance(data, q, v, _ROBOT_FIELDS, _SINGLE_POINT_GRID)
    n = len(inst.Q)
    M, cache = np.zeros((n, n)), {}
    for i in inst.Q:
        for j in inst.Q:
            e = M_entry(inst, i, j, 0)
            M[i - 1, j - 1] = evaluate(e, cache) if e is not None else 0.0
    b = np.array([evaluate(inst.b[j, 0], cache) if j in inst.B_IDX else 0.0 for j in inst.Q])
    return M, b


@dataclass
class PhaseKinematics:
    """Constraint kinematics of one phase at one state (paper Alg. 3).

    ``rows``: the Jacobian rows CON_J (table ROW numbers), ``J[n, j]`` for rows[n] and joint
    j + 1; ``motion_rows``: CON_M; ``phi`` = J-dot q-dot and ``y`` (rad / m) on motion_rows.
    Rows use the frame their F_O chooses (body-fixed {k} or world-aligned {k-bar}).
    """

    rows: list[int]
    J: np.ndarray
    motion_rows: list[int]
    phi: np.ndarray
    y: np.ndarray


def _phase_grid(data) -> dict:
    """One grid point per phase of the constraint table (points 0, 1, ... in phase order)."""
    table = _robot_data(data, _CONSTRAINT_FIELDS).get("constraint", {})
    phases = sorted({int(float(x)) for (e, col), x in table.items() if col == "PHASE"}) or [1]
    subs = [p + 0.1 for p in phases]
    grid = {"GRID_MAX": len(phases) - 1, "SUBPHASES": subs, "DAT_MODULES": ["KINEMATICS"],
            "DAT_GRID": {"KINEMATICS": list(range(len(phases)))}, "subphases": {}}
    for n, s in enumerate(subs):
        grid["subphases"].update({(s, "PHASE"): int(s), (s, "BEG"): n, (s, "END"): n})
    return grid


def constraint_kinematics(data, q, v) -> dict[int, PhaseKinematics]:
    """J, phi = J-dot q-dot and y of every phase at (q, v), from the model's own Expressions.

    ``data``: a data file, a data dict or robot data; nq, robot, spat_ag, nr and constraint
    are used. Units: J in m or 1 per joint unit, phi in m/s^2 or rad/s^2, y in m or rad.
    """
    from pyamplify.tja import jac_view, row_value

    inst = _state_instance(data, q, v, _ROBOT_FIELDS + _CONSTRAINT_FIELDS, _phase_grid(data))
    out, cache = {}, {}
    for n, i in enumerate(inst.PHASES):
        rows, mrows = list(inst.CON_J[i]), list(inst.CON_M[i])
        J = np.zeros((len(rows), len(inst.Q)))
        for a, r in enumerate(rows):
            for j, Jj in jac_view(inst, i, r, n).items():
                J[a, j - 1] = evaluate(Jj, cache)
        out[i] = PhaseKinematics(
            rows=rows, J=J, motion_rows=mrows,
            phi=np.array([evaluate(row_value(inst, "phi", i, r, n), cache) for r in mrows]),
            y=np.array([evaluate(row_value(inst, "y", i, r, n), cache) for r in mrows]))
    return out
