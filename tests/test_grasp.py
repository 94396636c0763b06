"""Four-fingered grasp (catalog B.9): the form-closure MINLP, its statics and its solver routes.

The optimum is 4 fingers (the lower bound nf); a hand-built 4-finger grasp certifies it. The
local MINLP routes do not find it (see README, "Grasp (mixed-integer)"); the solution they do
find is checked for the physics the problem states.
"""
from pathlib import Path

import numpy as np
import pytest
from pyomo.environ import value

import pyamplify
from pyamplify.api import load_problem, max_violation, problem_sizes
from pyamplify.datafile import instantiate
from pyamplify.demos import BONMIN_NONCONVEX as NONCONVEX, PUBLISHED
from pyamplify.errors import DataError
from pyamplify.tja import jac_view
from paths import pyomo_cli_objective  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PROBLEM, DATA = ROOT / "problems" / "grasp.py", ROOT / "data" / "grasp.dat"
# top edge at x = 2 and bottom edge at x = -2 (1 N each), left edge at z = -1 and right edge
# at z = 1 (2 N each): zero net force and moment about y, four independent wrenches
FOUR_FINGERS = {1: 1.0, 109: 1.0, 103: 2.0, 211: 2.0}
CORNERS = {1: 1.0, 49: 1.0, 109: 1.0, 157: 1.0}   # z normals only: no x-force direction


@pytest.fixture()
def grasp():
    return instantiate(load_problem(PROBLEM), DATA)


@pytest.fixture(scope="module")
def bonmin_nonconvex():
    return pyamplify.solve("grasp", options=NONCONVEX)


def jacobian_rows(m) -> dict[int, np.ndarray]:
    """Contact k -> its normal-force row of J at node 0 (all nq joints)."""
    out = {}
    for k in m.CONTACTS:
        row = jac_view(m, 1, k + int(m.pos["n"]) - 1, 0)
        out[k] = np.array([value(row[j]) if j in row else 0.0 for j in m.Q])
    return out


def set_grasp(m, forces: dict[int, float]) -> None:
    """Touch the contacts in ``forces`` with those normal forces (N), nothing else."""
    for k in m.CONTACTS:
        m.c[k].value = 1.0 if k in forces else 0.0
        m.f[1, k + 1, 0].value = forces.get(k, 0.0)
    m.fingers.value = len(forces)


def rank_det(m, active) -> float:
    """det of G over WRENCH for the contacts ``active`` (c = 1 exactly, c = 0 elsewhere)."""
    rows = jacobian_rows(m)
    w = [j - 1 for j in m.WRENCH]
    A = np.array([rows[k][w] for k in active])
    return float(np.linalg.det(A.T @ A))


def test_presolved_problem_is_amplifys(grasp):
    """AMPL's presolve leaves 73 variables and 80 constraints (c, f_n, fingers)."""
    n_vars, n_eq, n_ineq = problem_sizes(grasp)
    assert (n_vars, n_eq + n_ineq) == (73, 80)
    assert n_eq == 6 + 36 + 1                     # EOM, FC_NO_CONTACT, NUM_CONTACTS
    assert all(grasp.q[j, 0].fixed and grasp.q[j, 0].value == 0 for j in grasp.Q)
    assert grasp.f[1, 1, 0].fixed and not grasp.f[1, 2, 0].fixed
    assert grasp.f[1, 2, 0].lb == 0


def test_four_finger_grasp_is_feasible_hence_optimal(grasp):
    set_grasp(grasp, FOUR_FINGERS)
    assert max_violation(grasp) < 1e-12
    assert value(grasp.det_G[0]) == pytest.approx(rank_det(grasp, FOUR_FINGERS), rel=1e-12)
    assert value(grasp.det_G[0]) >= value(grasp.tol_det)
    assert value(grasp.NUM_FINGERS) == grasp.fingers.lb == PUBLISHED["grasp"]


def test_corner_contacts_do_not_close_the_grasp(grasp):
    """The point Ipopt's relaxation reaches (c ~ 1e-8 on the sides) fails once c is 0/1."""
    set_grasp(grasp, CORNERS)
    assert value(grasp.det_G[0]) == pytest.approx(0.0, abs=1e-12)
    assert value(grasp.MATRIX_RANK[0].body) < value(grasp.tol_det)
    assert max_violation(grasp) == pytest.approx(value(grasp.tol_det))


def test_eom_is_zero_net_wrench(grasp):
    """With q = v = a = u = 0 and no gravity, EOM row j reads sum_k J_kj f_k = 0."""
    set_grasp(grasp, {1: 1.0, 49: 2.0})
    wrench = sum(f * jacobian_rows(grasp)[k] for k, f in {1: 1.0, 49: 2.0}.items())
    for j in grasp.Q:
        body = grasp.EOM[1, 0, j]
        assert value(body.upper) - value(body.body) == pytest.approx(wrench[j - 1], abs=1e-12)
    assert np.abs(wrench).max() > 0.5


def test_bonmin_grasp_satisfies_the_statics(bonmin_nonconvex):
    r = bonmin_nonconvex
    m = r.instance
    assert r.status == "optimal" and r.solver == "bonmin"
    c = {k: value(m.c[k]) for k in m.CONTACTS}
    assert all(min(x, 1 - x) < 1e-6 for x in c.values())
    active = [k for k, x in c.items() if x > 0.5]
    forces = {k: value(m.f[1, k + 1, 0]) for k in m.CONTACTS}
    rows = jacobian_rows(m)
    wrench = sum(forces[k] * rows[k] for k in m.CONTACTS)
    assert np.abs(wrench).max() < 1e-6
    assert all(forces[k] >= 1 - 1e-6 for k in active)
    assert all(abs(forces[k]) < 1e-6 for k in m.CONTACTS if k not in active)
    assert rank_det(m, active) >= value(m.tol_det)
    assert r.objective == pytest.approx(len(active), abs=1e-6)
    assert len(active) >= PUBLISHED["grasp"]


@pytest.mark.xfail(strict=True, reason="local MINLP (bonmin, MindtPy OA) does not reach the "
                   "4-finger optimum: see README 'Grasp (mixed-integer)'")
def test_local_route_reaches_four_fingers(bonmin_nonconvex):
    assert bonmin_nonconvex.objective == pytest.approx(PUBLISHED["grasp"], abs=1e-6)


def test_bonmin_defaults_is_the_demo_solver():
    r = pyamplify.solve("grasp")
    assert r.solver == "bonmin" and (r.n_vars, r.n_eq, r.n_ineq) == (73, 43, 37)
    assert r.status in ("optimal", "infeasible")


def test_pyomo_cli_route(tmp_path, bonmin_nonconvex):
    options = " ".join(f"{k}={v}" for k, v in NONCONVEX.items())
    fingers = pyomo_cli_objective(tmp_path, "grasp", "NUM_FINGERS", "--solver=bonmin",
                                  f"--solver-options={options}")
    assert fingers == pytest.approx(bonmin_nonconvex.objective, abs=1e-6)


@pytest.mark.parametrize("old, new, field", [
    ("param nc := 36;", "param nc := 37;", "nc"),
    ("    3  0\n    4  0", "    3  -9.81\n    4  0", "spat_ag"),
    ("set WRENCH := 1 3 5;", "set WRENCH := 1 3;", "WRENCH"),
])
def test_bad_data_names_the_field(tmp_path, old, new, field):
    text = DATA.read_text()
    assert old in text
    bad = tmp_path / "grasp.dat"
    bad.write_text(text.replace(old, new))
    with pytest.raises(DataError, match=field) as err:
        instantiate(load_problem(PROBLEM), bad)
    assert str(bad) in str(err.value) and "fix:" in str(err.value)
