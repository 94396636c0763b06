"""Pyomo's own solver interfaces driving the ``ipopt``/``bonmin`` programs: real solves."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import pyomo.environ as pyo
from pyomo.contrib.solver.common.factory import SolverFactory as ContribSolverFactory
from pyomo.contrib.solver.common.results import TerminationCondition as ContribTC

FIXTURES = Path(__file__).parent / "fixtures"
sys.path.insert(0, str(FIXTURES))
import small_models  # noqa: E402

#: HS071 optimum as printed by Ipopt (the often-quoted 17.0140173 is this value rounded
#: at the 7th digit with an error of 1.5e-7, so it cannot be the 1e-7 reference).
HS071_OBJ = 17.014017145179164
#: AMPL-convention duals (= minus Ipopt's internal lambda (-0.55229366, 0.16146856)).
HS071_DUALS = {"prod": 0.55229366, "sumsq": -0.16146856}


@pytest.fixture(autouse=True)
def _no_inherited_solver_options(monkeypatch: pytest.MonkeyPatch) -> None:
    """Keep a developer's ipopt_options/bonmin_options out of the solver runs."""
    for name in ("ipopt_options", "bonmin_options"):
        monkeypatch.delenv(name, raising=False)


def hs071() -> pyo.ConcreteModel:
    """HS071 instance with an imported dual suffix."""
    from hs071 import model

    inst = model.create_instance(str(FIXTURES / "hs071.dat"))
    inst.dual = pyo.Suffix(direction=pyo.Suffix.IMPORT)
    return inst


def assert_hs071_solution(m: pyo.ConcreteModel) -> None:
    """Objective within 1e-7 and duals with AMPL signs."""
    assert pyo.value(m.obj) == pytest.approx(HS071_OBJ, abs=1e-7)
    assert m.dual[m.prod] == pytest.approx(HS071_DUALS["prod"], abs=1e-7)
    assert m.dual[m.sumsq] == pytest.approx(HS071_DUALS["sumsq"], abs=1e-7)


@pytest.mark.parametrize("name", ["ipopt", "ipopt_v2"])
def test_hs071_solver_factory(name: str) -> None:
    m = hs071()
    results = pyo.SolverFactory(name).solve(m)
    assert results.solver.termination_condition == pyo.TerminationCondition.optimal
    assert_hs071_solution(m)


def test_hs071_contrib_interface() -> None:
    m = hs071()
    solver = ContribSolverFactory("ipopt")
    assert solver.available() and solver.version()[:2] == (3, 14)
    results = solver.solve(m)
    assert results.termination_condition == ContribTC.convergenceCriteriaSatisfied
    assert results.incumbent_objective == pytest.approx(HS071_OBJ, abs=1e-7)
    assert results.extra_info.iteration_count == 8
    assert "IPOPT" in results.timing_info
    duals = results.solution_loader.get_duals()
    assert duals[m.prod] == pytest.approx(HS071_DUALS["prod"], abs=1e-7)
    assert duals[m.sumsq] == pytest.approx(HS071_DUALS["sumsq"], abs=1e-7)


def test_contrib_options_file_route() -> None:
    """Options outside Pyomo's command-line list go through option_file_name."""
    m = hs071()
    results = ContribSolverFactory("ipopt").solve(
        m, solver_options={"mu_strategy": "adaptive", "max_iter": 100, "acceptable_iter": 10})
    assert results.termination_condition == ContribTC.convergenceCriteriaSatisfied
    assert results.incumbent_objective == pytest.approx(HS071_OBJ, abs=1e-7)


def test_hs071_pyomo_solve_command(tmp_path: Path) -> None:
    results_file = tmp_path / "results.json"
    env = {k: v for k, v in os.environ.items() if not k.endswith("_options")}
    out = subprocess.run(
        ["pyomo", "solve", str(FIXTURES / "hs071.py"), str(FIXTURES / "hs071.dat"),
         "--solver=ipopt", f"--save-results={results_file}"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    data = json.loads(results_file.read_text())
    assert data["Solver"][0]["Termination condition"] == "optimal"
    solution = data["Solution"][-1]
    assert solution["Objective"]["obj"]["Value"] == pytest.approx(HS071_OBJ, abs=1e-7)


def test_infeasible_both_interfaces() -> None:
    results = pyo.SolverFactory("ipopt").solve(small_models.infeasible())
    assert results.solver.termination_condition == pyo.TerminationCondition.infeasible
    results = ContribSolverFactory("ipopt").solve(
        small_models.infeasible(), raise_exception_on_nonoptimal_result=False,
        load_solutions=False)
    assert results.termination_condition == ContribTC.locallyInfeasible


def test_iteration_limit_both_interfaces() -> None:
    results = pyo.SolverFactory("ipopt").solve(hs071(), options={"max_iter": 2})
    assert results.solver.termination_condition == pyo.TerminationCondition.maxIterations
    results = ContribSolverFactory("ipopt").solve(
        hs071(), solver_options={"max_iter": 2}, raise_exception_on_nonoptimal_result=False,
        load_solutions=False)
    assert results.termination_condition == ContribTC.iterationLimit
    assert results.extra_info.iteration_count == 2


def test_bonmin_minlp() -> None:
    m = small_models.minlp()
    results = pyo.SolverFactory("bonmin").solve(m)
    assert results.solver.termination_condition == pyo.TerminationCondition.optimal
    assert pyo.value(m.obj) == pytest.approx(1.75, abs=1e-7)
    assert m.x.value == pytest.approx(1.5, abs=1e-6)
    assert m.y.value + m.b.value == pytest.approx(2.0, abs=1e-9)
    assert m.y.value == round(m.y.value) and m.b.value in (0.0, 1.0)
