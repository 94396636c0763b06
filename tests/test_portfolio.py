"""The solver portfolio: every exposed CasADi solver on HS071 and a demo; the kinematic car;
HiGHS through Pyomo's appsi for MILPs.  All solves are real."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pyomo.environ as pyo
import pytest

import pyamplify
from pyamplify.demos import PUBLISHED
from pyamplify.errors import AmplifyError
from pyamplify.solvers.portfolio import ENTRIES, SOLVERS
from paths import pyomo_cli_objective  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures"
sys.path.insert(0, str(FIXTURES))
HS071_OBJ = 17.014017145179164
HS071_DUALS = {"prod": 0.55229366, "sumsq": -0.16146856}
CAR = 1.9589704802783663
PORTFOLIO = [e.name for e in ENTRIES]


@pytest.fixture(autouse=True)
def _no_inherited_solver_options(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in SOLVERS:
        monkeypatch.delenv(f"{name}_options", raising=False)


def hs071() -> pyo.ConcreteModel:
    from hs071 import model

    inst = model.create_instance(str(FIXTURES / "hs071.dat"))
    inst.dual = pyo.Suffix(direction=pyo.Suffix.IMPORT)
    return inst


@pytest.mark.parametrize("name", PORTFOLIO)
def test_hs071_through_pyomo_solver_factory(name: str) -> None:
    m = hs071()
    results = pyo.SolverFactory(name).solve(m)
    assert results.solver.termination_condition == pyo.TerminationCondition.optimal
    assert pyo.value(m.obj) == pytest.approx(HS071_OBJ, rel=1e-6)
    for con, dual in HS071_DUALS.items():  # AMPL signs, as for ipopt
        assert m.dual[getattr(m, con)] == pytest.approx(dual, abs=1e-4)


@pytest.mark.parametrize("name", ["bonmin", *PORTFOLIO])
def test_demo_through_pyamplify_solve(name: str) -> None:
    r = pyamplify.solve("moving_block", solver=name)
    assert r.status == "optimal" and r.solver == name
    assert r.objective == pytest.approx(PUBLISHED["moving_block"], rel=1e-6)
    assert (r.n_vars, r.n_eq, r.n_ineq) == (116, 88, 0)
    assert r.versions[name][0].isdigit()
    assert name == "bonmin" or r.iterations >= 1


def test_versions_and_listing() -> None:
    out = subprocess.run([sys.executable, "-m", "pyamplify.cli", "solvers", "--all"],
                         capture_output=True, text=True, check=True).stdout
    for name, spec in SOLVERS.items():
        assert f"{name:10s} {spec.version()}" in out
        program = subprocess.run([name, "-v"], capture_output=True, text=True, check=True)
        assert program.stdout.strip() == spec.version()
    assert "appsi_highs" in out and "blocksqp" in out and "MA27" in out


def test_unknown_option_of_a_casadi_method_is_named(tmp_path: Path) -> None:
    nl = tmp_path / "hs.nl"
    hs071().write(str(nl), format="nl")
    out = subprocess.run(["sqpmethod", str(nl), "-AMPL", "max_iterz=3"], capture_output=True,
                         text=True, env={k: v for k, v in os.environ.items()})
    assert out.returncode == 2
    assert out.stderr.strip() == ("sqpmethod: error: unknown option max_iterz=3 "
                                  "(from command line)")


def test_unknown_solver_is_a_clear_error() -> None:
    with pytest.raises(AmplifyError, match="'snopt' is not one of the local solvers"):
        pyamplify.solve("moving_block", solver="snopt")


def test_kinematic_car_ipopt_reaches_the_published_optimum() -> None:
    r = pyamplify.solve("kinematic_car")
    assert r.status == "optimal"
    assert r.objective == pytest.approx(CAR, rel=1e-5)
    assert (r.n_vars, r.n_eq, r.n_ineq) == (391, 341, 0)
    assert r.max_violation < 1e-8
    u_l = [pyo.value(r.instance.u_L[k]) for k in r.instance.GRID0]
    assert max(abs(u) for u in u_l) == pytest.approx(1.0, abs=1e-6)  # bang-bang inputs


def test_kinematic_car_uno_default_options_stop_infeasible() -> None:
    """From the zero seed Uno's default (filter SQP) preset stops at an infeasible
    stationary point, as filterSQP/MINOS/SNOPT do in the paper; reported as a status."""
    r = pyamplify.solve("kinematic_car", solver="uno")
    assert r.status == "infeasible"


@pytest.mark.parametrize(("solver", "options", "objective"), [
    ("bonmin", {}, 1.9590243219206969),             # CONOPT's local optimum in the paper
    ("uno", {"preset": "ipopt"}, PUBLISHED["kinematic_car"]),
])
def test_kinematic_car_other_local_solvers(solver, options, objective) -> None:
    """Bonmin (default options) and Uno's interior-point preset also solve the car."""
    r = pyamplify.solve("kinematic_car", solver=solver, options=options)
    assert r.status == "optimal"
    assert r.objective == pytest.approx(objective, rel=1e-6)
    assert r.max_violation < 1e-8


def test_kinematic_car_pyomo_and_cli_routes(tmp_path: Path) -> None:
    assert pyomo_cli_objective(tmp_path, "kinematic_car", "TIME", "--solver=ipopt") == (
        pytest.approx(CAR, rel=1e-5))
    run = subprocess.run([sys.executable, "-m", "pyamplify.cli", "run", "kinematic_car",
                          "--json"], capture_output=True, text=True, check=True)
    assert json.loads(run.stdout.splitlines()[-1])["objective"] == pytest.approx(CAR, rel=1e-5)


def test_appsi_highs_solves_a_milp() -> None:
    m = pyo.ConcreteModel()
    items = {"a": (5, 4), "b": (4, 3), "c": (3, 2), "d": (2, 1)}  # value, weight
    m.x = pyo.Var(list(items), domain=pyo.Binary)
    m.value = pyo.Objective(expr=sum(v * m.x[i] for i, (v, _) in items.items()),
                            sense=pyo.maximize)
    m.weight = pyo.Constraint(expr=sum(w * m.x[i] for i, (_, w) in items.items()) <= 6)
    solver = pyo.SolverFactory("appsi_highs")
    assert solver.available()
    results = solver.solve(m)
    assert results.solver.termination_condition == pyo.TerminationCondition.optimal
    assert pyo.value(m.value) == pytest.approx(9.0)  # b + c + d (weights 3 + 2 + 1)
