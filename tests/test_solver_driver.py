"""The ``ipopt``/``bonmin`` programs on .nl files written by Pyomo: real solves, no mocks."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import casadi
import pytest
import pyomo.environ as pyo
from pyomo.contrib.solver.solvers.asl_sol_reader import parse_asl_sol_file
from pyomo.contrib.solver.solvers.ipopt import Ipopt
from pyomo.opt.plugins.sol import ResultsReader_sol

from pyamplify.solvers.amplsol import SolFile, sol_text

FIXTURES = Path(__file__).parent / "fixtures"
sys.path.insert(0, str(FIXTURES))
import small_models  # noqa: E402

#: HS071 optimum (Ipopt documentation, 17.014017145179164) and solution.
HS071_OBJ = 17.014017145179164
HS071_X = (1.0, 4.74299963, 3.82114998, 1.37940829)
#: Ipopt's internal multipliers of HS071 (lambda in L = f + g'lambda), Ipopt docs.
HS071_IPOPT_LAMBDA = (-0.55229366, 0.16146856)


def run(program: str, *args: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    """Run ``program`` (a console script on PATH) in ``cwd``; no inherited *_options."""
    full_env = {k: v for k, v in os.environ.items() if not k.endswith("_options")}
    full_env.update(env or {})
    return subprocess.run([program, *args], cwd=cwd, env=full_env, capture_output=True,
                          text=True, timeout=120)


def hs071_instance() -> pyo.ConcreteModel:
    """HS071 from the AbstractModel fixture and its data file."""
    from hs071 import model

    return model.create_instance(str(FIXTURES / "hs071.dat"))


def write_nl(model: pyo.ConcreteModel, path: Path, labels: bool = True) -> Path:
    """Write ``model`` as ``path`` (symbolic labels add '#' comments to the .nl)."""
    model.write(str(path), format="nl", io_options={"symbolic_solver_labels": labels})
    return path


def read_sol(path: Path):
    """Parse a .sol file with Pyomo's (new) ASL sol reader."""
    with open(path) as f:
        return parse_asl_sol_file(f)


def iterations(stdout: str) -> int:
    """Ipopt's reported iteration count."""
    return int(re.search(r"Number of Iterations\.*:\s*(\d+)", stdout).group(1))


@pytest.fixture
def hs_nl(tmp_path: Path) -> Path:
    """HS071 written to tmp_path/hs071.nl."""
    return write_nl(hs071_instance(), tmp_path / "hs071.nl")


def casadi_reference(nl: Path) -> dict:
    """Solve the (comment-free) .nl directly with CasADi for reference multipliers."""
    clean = nl.with_name("reference.nl")
    clean.write_text("\n".join(line.split("#")[0].rstrip() for line in nl.read_text().splitlines()))
    b = casadi.NlpBuilder()
    b.import_nl(str(clean), {})
    nlp = {"x": casadi.vertcat(*b.x), "f": b.f, "g": casadi.vertcat(*b.g)}
    solver = casadi.nlpsol("ref", "ipopt", nlp, {"print_time": False,
                                                  "ipopt": {"print_level": 0, "sb": "yes"}})
    return solver(x0=b.x_init, lbx=b.x_lb, ubx=b.x_ub, lbg=b.g_lb, ubg=b.g_ub)


# ----------------------------------------------------------------------------- versions

def test_ipopt_version_flags(tmp_path: Path) -> None:
    for flag in ("-v", "--version"):
        out = run("ipopt", flag, cwd=tmp_path)
        assert out.returncode == 0
        fields = out.stdout.split(maxsplit=2)
        assert fields[0] == "Ipopt" and fields[1].startswith("3.14."), out.stdout


def test_bonmin_version_and_option_help(tmp_path: Path) -> None:
    assert run("bonmin", "-v", cwd=tmp_path).returncode == 0
    out = run("ipopt", "-=", cwd=tmp_path)
    assert out.returncode == 0 and "ipopt.opt" in out.stdout and "max_iter" in out.stdout


# ----------------------------------------------------------------------------- solving

def test_hs071_sol_file(hs_nl: Path) -> None:
    out = run("ipopt", "hs071", "-AMPL", cwd=hs_nl.parent)  # stub without .nl
    assert out.returncode == 0, out.stderr
    assert "EXIT: Optimal Solution Found." in out.stdout
    sol = read_sol(hs_nl.with_suffix(".sol"))
    assert sol.solve_code == 0
    assert sol.message.startswith("Ipopt 3.14.")
    assert sol.primals == pytest.approx(HS071_X, abs=1e-6)
    x1, x2, x3, x4 = sol.primals
    assert x1 * x4 * (x1 + x2 + x3) + x3 == pytest.approx(HS071_OBJ, abs=1e-7)
    # AMPL convention for minimisation: dual = -(Ipopt lambda)
    assert sol.duals == pytest.approx([-v for v in HS071_IPOPT_LAMBDA], abs=1e-7)
    lam_g = casadi_reference(hs_nl)["lam_g"].full().ravel()
    assert sol.duals == pytest.approx(-lam_g, abs=1e-9)
    # x1 sits at its lower bound: positive lower-bound multiplier
    assert sol.var_suffixes["ipopt_zL_out"][0] == pytest.approx(1.08787, abs=1e-4)


def test_log_still_parses_for_pyomo(hs_nl: Path) -> None:
    out = run("ipopt", "hs071.nl", "-AMPL", cwd=hs_nl.parent)
    parsed = Ipopt()._parse_ipopt_output(out.stdout)
    assert parsed["iters"] == 8
    assert len(parsed["iteration_log"]) == parsed["iters"] + 1
    assert "IPOPT" in parsed["cpu_seconds"]
    assert parsed["incumbent_objective"] == pytest.approx(HS071_OBJ, abs=1e-7)


def test_iteration_limit(hs_nl: Path) -> None:
    out = run("ipopt", "hs071.nl", "-AMPL", "max_iter=2", cwd=hs_nl.parent)
    assert out.returncode == 0 and iterations(out.stdout) == 2
    assert read_sol(hs_nl.with_suffix(".sol")).solve_code == 400


def test_cpu_time_limit(hs_nl: Path) -> None:
    out = run("ipopt", "hs071.nl", "-AMPL", "max_cpu_time=1e-9", cwd=hs_nl.parent)
    assert out.returncode == 0
    assert read_sol(hs_nl.with_suffix(".sol")).solve_code == 401


def test_infeasible(tmp_path: Path) -> None:
    nl = write_nl(small_models.infeasible(), tmp_path / "inf.nl")
    out = run("ipopt", str(nl), "-AMPL", cwd=tmp_path)
    assert out.returncode == 0
    assert read_sol(tmp_path / "inf.sol").solve_code == 200


def test_maximize_dual_sign(tmp_path: Path) -> None:
    nl = write_nl(small_models.maximize_on_disk(), tmp_path / "max.nl")
    assert run("ipopt", str(nl), "-AMPL", cwd=tmp_path).returncode == 0
    sol = read_sol(tmp_path / "max.sol")
    assert sol.solve_code == 0
    assert sol.primals == pytest.approx([1.0, 1.0], abs=1e-7)
    assert sol.duals == pytest.approx([0.5], abs=1e-7)  # AMPL: >= 0 for <= in a max


def test_export_suffix_is_skipped(tmp_path: Path) -> None:
    nl = write_nl(small_models.with_export_suffix(), tmp_path / "suf.nl", labels=False)
    out = run("ipopt", str(nl), "-AMPL", cwd=tmp_path)
    assert out.returncode == 0 and "scaling_factor" in out.stdout
    assert read_sol(tmp_path / "suf.sol").primals == pytest.approx([3.0], abs=1e-6)


def test_wantsol_controls_sol_without_ampl_flag(hs_nl: Path) -> None:
    sol = hs_nl.with_suffix(".sol")
    assert run("ipopt", "hs071.nl", cwd=hs_nl.parent).returncode == 0
    assert not sol.exists()
    assert run("ipopt", "hs071.nl", "wantsol=1", cwd=hs_nl.parent).returncode == 0
    assert read_sol(sol).solve_code == 0


def test_bonmin_minlp(tmp_path: Path) -> None:
    nl = write_nl(small_models.minlp(), tmp_path / "minlp.nl")
    out = run("bonmin", str(nl), "-AMPL", "bonmin.algorithm=B-BB", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    sol = read_sol(tmp_path / "minlp.sol")
    assert sol.solve_code == 3 and sol.duals == []
    x, y, b = sol.primals
    assert x == pytest.approx(1.5, abs=1e-6)
    assert y + b == pytest.approx(2.0, abs=1e-9)
    assert -(x - 2) ** 2 + y + b == pytest.approx(1.75, abs=1e-7)


# ----------------------------------------------------------------------------- options

@pytest.mark.parametrize("file_iter, env_iter, cmd_iter, expected", [
    (1, 2, 3, 1),        # the options file wins (Ipopt reads it last, no clobber protection)
    (None, 2, 3, 3),     # command line beats the environment variable
    (None, 2, None, 2),  # environment variable beats Ipopt's default
    (None, None, None, 8),
])
def test_option_precedence(hs_nl: Path, file_iter, env_iter, cmd_iter, expected) -> None:
    if file_iter is not None:
        (hs_nl.parent / "ipopt.opt").write_text(f"# test file\nmax_iter {file_iter}\n")
    env = {"ipopt_options": f"max_iter={env_iter}"} if env_iter is not None else {}
    words = [f"max_iter={cmd_iter}"] if cmd_iter is not None else []
    out = run("ipopt", "hs071.nl", "-AMPL", *words, cwd=hs_nl.parent, env=env)
    assert out.returncode == 0, out.stderr
    assert iterations(out.stdout) == expected


def test_option_file_name_replaces_ipopt_opt(hs_nl: Path) -> None:
    (hs_nl.parent / "ipopt.opt").write_text("max_iter 1\n")
    (hs_nl.parent / "other.opt").write_text("max_iter 4\n")
    out = run("ipopt", "hs071.nl", "-AMPL", "option_file_name=other.opt", "maxit=3",
              cwd=hs_nl.parent)
    assert iterations(out.stdout) == 4 and "other.opt" in out.stdout
    out = run("ipopt", "hs071.nl", "-AMPL", 'option_file_name=""', "maxit=3", cwd=hs_nl.parent)
    assert iterations(out.stdout) == 3  # empty name: no options file at all


def test_quoted_values_and_ampl_keywords(hs_nl: Path) -> None:
    """Pyomo's new interface quotes string values; outlev/maxit are AMPL aliases."""
    out = run("ipopt", "hs071.nl", "-AMPL", 'mu_strategy="adaptive"', "outlev=5", "maxit=50",
              'linear_solver="mumps"', cwd=hs_nl.parent)
    assert out.returncode == 0, out.stderr
    assert read_sol(hs_nl.with_suffix(".sol")).solve_code == 0


# ----------------------------------------------------------------------------- errors

def assert_one_line_error(out: subprocess.CompletedProcess, code: int, *words: str) -> None:
    """Non-zero exit ``code``, exactly one stderr line containing ``words``, no traceback."""
    assert out.returncode == code, (out.returncode, out.stderr)
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, out.stderr
    assert "Traceback" not in out.stderr
    for word in words:
        assert word in lines[0], lines[0]


def test_missing_file(tmp_path: Path) -> None:
    out = run("ipopt", "nothere", "-AMPL", cwd=tmp_path)
    assert_one_line_error(out, 1, "nothere.nl")


def test_garbage_file(tmp_path: Path) -> None:
    (tmp_path / "junk.nl").write_text("this is not an nl file\n")
    assert_one_line_error(run("ipopt", "junk.nl", "-AMPL", cwd=tmp_path), 1, "junk.nl")
    assert not (tmp_path / "junk.sol").exists()


def test_truncated_nl(hs_nl: Path) -> None:
    hs_nl.write_text("\n".join(hs_nl.read_text().splitlines()[:14]))
    assert_one_line_error(run("ipopt", "hs071.nl", "-AMPL", cwd=hs_nl.parent), 1, "hs071.nl")


def test_expr_if_is_named(tmp_path: Path) -> None:
    nl = write_nl(small_models.with_expr_if(), tmp_path / "ei.nl")
    out = run("ipopt", str(nl), "-AMPL", cwd=tmp_path)
    assert_one_line_error(out, 1, "Expr_if", "rewrite")


@pytest.mark.parametrize("word, name", [
    ("no_such_option=1", "no_such_option"),
    ("mu_strategy=bogus", "mu_strategy"),
    ("max_iter=abc", "max_iter"),
    ("tol=-1", "tol"),
    ("justaword=", "justaword"),
])
def test_bad_option(hs_nl: Path, word: str, name: str) -> None:
    out = run("ipopt", "hs071.nl", "-AMPL", word, cwd=hs_nl.parent)
    assert_one_line_error(out, 2, name)
    assert not hs_nl.with_suffix(".sol").exists()


def test_bad_bonmin_option(tmp_path: Path) -> None:
    nl = write_nl(small_models.minlp(), tmp_path / "minlp.nl")
    out = run("bonmin", str(nl), "-AMPL", "bonmin.algorithm=B-Bogus", cwd=tmp_path)
    assert_one_line_error(out, 2, "bonmin.algorithm")


def test_missing_option_file(hs_nl: Path) -> None:
    out = run("ipopt", "hs071.nl", "-AMPL", "option_file_name=absent.opt", cwd=hs_nl.parent)
    assert_one_line_error(out, 2, "absent.opt")


def test_usage_errors(tmp_path: Path) -> None:
    assert_one_line_error(run("ipopt", cwd=tmp_path), 2, "no .nl file")
    assert_one_line_error(run("ipopt", "x.nl", "-Q", cwd=tmp_path), 2, "-Q")


# ----------------------------------------------------------------------------- .sol format

def test_sol_text_reads_back_with_both_pyomo_readers(tmp_path: Path) -> None:
    sol = SolFile(message="Ipopt 3.14.0: Optimal Solution Found", n_con=2, n_var=3,
                  solve_result_num=0, duals=[0.5, -1.25], primals=[1.0, 2.0, 3.5],
                  var_suffixes={"ipopt_zL_out": [0.0, 2.0, 0.0]})
    path = tmp_path / "t.sol"
    path.write_text(sol_text(sol))
    new = read_sol(path)
    assert (new.duals, new.primals, new.solve_code) == ([0.5, -1.25], [1.0, 2.0, 3.5], 0)
    assert new.var_suffixes == {"ipopt_zL_out": {1: 2.0}}
    old = ResultsReader_sol()(str(path), suffixes=["dual"])
    assert old.solver.termination_condition == pyo.TerminationCondition.optimal
    assert old.solution(0).constraint["c1"]["Dual"] == -1.25
    assert old.solution(0).variable["v2"]["Value"] == 3.5


def test_inconsistent_bounds_are_infeasible(tmp_path: Path) -> None:
    m = pyo.ConcreteModel()
    m.x = pyo.Var(bounds=(2, 1), initialize=0)
    m.y = pyo.Var(initialize=0)
    m.obj = pyo.Objective(expr=(m.x - 1) ** 2 + m.y ** 2)
    m.c = pyo.Constraint(expr=m.x + m.y >= 0)
    nl = write_nl(m, tmp_path / "bad.nl")
    out = run("ipopt", str(nl), "-AMPL", cwd=tmp_path)
    assert out.returncode == 0 and "inconsistent" in out.stdout
    assert read_sol(tmp_path / "bad.sol").solve_code == 200
