"""The four OptimTraj demos reproduce Amplify's published objectives (catalog B.1-B.4)
from the published seeds with Ipopt's default options, through every route."""
import json
import subprocess
import sys
from pathlib import Path

import pytest
from pyomo.environ import SolverFactory, value

import pyamplify
from pyamplify.api import load_problem
from pyamplify.datafile import instantiate
from pyamplify.demos import PUBLISHED

ROOT = Path(__file__).resolve().parents[1]
from paths import pyomo_cli_objective, require_reference  # noqa: E402
# Amplify's post-presolve NLP sizes (benchmark.csv): variables, equalities, inequalities
PAPER_SIZES = {"acrobot": (132, 116, 18), "cart_pole_force": (202, 176, 0),
               "cart_pole_time": (80, 74, 0), "moving_block": (116, 88, 0)}
DEMOS = sorted(PAPER_SIZES)


@pytest.mark.parametrize("demo", DEMOS)
def test_python_api_reproduces_objective_and_sizes(demo):
    r = pyamplify.solve(demo)
    assert r.status == "optimal"
    assert r.objective == pytest.approx(PUBLISHED[demo], rel=1e-5)
    assert (r.n_vars, r.n_eq, r.n_ineq) == PAPER_SIZES[demo]
    assert r.max_violation < 1e-8
    assert r.trajectory["q"].shape == (len(r.instance.Q), int(r.instance.GRID0.last()) + 1)


@pytest.mark.parametrize("demo", DEMOS)
def test_json_data_gives_the_same_optimum(demo):
    r = pyamplify.solve(demo, data=ROOT / "data" / f"{demo}.json")
    assert r.objective == pytest.approx(PUBLISHED[demo], rel=1e-5)


def test_legacy_solver_factory_route():
    inst = instantiate(load_problem(ROOT / "problems" / "acrobot.py"), ROOT / "data" / "acrobot.dat")
    res = SolverFactory("ipopt").solve(inst)
    assert str(res.solver.termination_condition) == "optimal"
    assert value(inst.UTOT) == pytest.approx(PUBLISHED["acrobot"], rel=1e-5)


def test_original_amplify_file_is_accepted():
    src = require_reference() / "moving-block.dat"
    r = pyamplify.solve("moving_block", data=src)
    assert r.objective == pytest.approx(PUBLISHED["moving_block"], rel=1e-5)


def test_pyomo_cli_route(tmp_path):
    objective = pyomo_cli_objective(tmp_path, "cart_pole_force", "UTOT", "--solver=ipopt")
    assert objective == pytest.approx(PUBLISHED["cart_pole_force"], rel=1e-5)


def test_cli_run_json_schema():
    proc = subprocess.run([sys.executable, "-m", "pyamplify.cli", "run", "moving_block", "--json"],
                          check=True, capture_output=True, text=True)
    record = json.loads(proc.stdout.strip().splitlines()[-1])
    assert list(record)[:12] == list(pyamplify.api.JSON_KEYS)
    assert record["objective"] == pytest.approx(PUBLISHED["moving_block"], rel=1e-5)
    assert record["status"] == "optimal" and record["versions"]["ipopt"].startswith("3.14")


def test_cli_unknown_demo_is_one_line_error():
    proc = subprocess.run([sys.executable, "-m", "pyamplify.cli", "run", "no_such_demo"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "no such problem file" in proc.stderr and "Traceback" not in proc.stderr


def test_cli_bad_solver_option_is_one_line_error():
    proc = subprocess.run([sys.executable, "-m", "pyamplify.cli", "run", "moving_block",
                           "-o", "max_iter"], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "max_iter" in proc.stderr and "KEY=VALUE" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_iteration_limit_is_a_status_not_an_error():
    r = pyamplify.solve("acrobot", options={"max_iter": 3})
    assert r.status == "iterationLimit" and r.iterations == 3
    assert r.objective is not None and r.max_violation > 1e-6


def test_cli_iteration_limit_with_string_option():
    proc = subprocess.run([sys.executable, "-m", "pyamplify.cli", "run", "moving_block",
                           "-o", "max_iter=3", "--json"], capture_output=True, text=True)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    record = json.loads(proc.stdout.strip().splitlines()[-1])
    assert record["status"] == "iterationLimit" and record["iterations"] == 3


def test_solver_error_is_a_status_not_an_exception():
    r = pyamplify.solve("moving_block", options={"no_such_option": 1})
    assert r.status == "error" and r.iterations in (None, 0)
