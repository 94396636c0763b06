"""Impact maps (catalog A.5): IME, POSTV and POSTQ solved by Ipopt give the plastic impulse map.

The robot is the floating-base five-link walker; phase 2 constrains its swing foot (body 7
at (0, -0.4)) in x and y, and the impact pair (0, 1) maps a pre-impact state at node 0 to
node 1. With q fixed, the unknowns v(1) and the impulses iota form a square linear system;
its solution must equal the closed form v+ = v- + M^-1 J^T iota,
iota = -(J M^-1 J^T)^-1 J v- (M and J from pyamplify.dynamics / constraint_kinematics),
stop the foot (J v+ = 0) and balance the momentum M (v+ - v-) = J^T iota.
"""
import json
from pathlib import Path

import numpy as np
import pytest
from pyomo.environ import Objective, value

import pyamplify
from pyamplify.datafile import instantiate

ROOT = Path(__file__).resolve().parents[1]
FOOT = {"TYPE": "p", "BODY": 7, "F_PY": -1.0, "F_TH": 0.4, "F_O": 0}


def impact_data(epsilon: float = 0.0) -> dict:
    robot = json.loads((ROOT / "data" / "five_link_phc.json").read_text())
    table = {}
    for e, (phase, axis) in enumerate([(1, "R_PX"), (2, "R_PX"), (2, "R_PY")], start=1):
        row = FOOT | {"PHASE": phase, "ROW": 1 if axis == "R_PX" else 2, axis: 1.0}
        table.update({(e, c): v for c, v in row.items()})
    data = {"nq": robot["nq"], "robot": {(r["index"][0], r["index"][1]): r["value"]
                                         for r in robot["robot"]},
            "spat_ag": {r["index"]: r["value"] for r in robot["spat_ag"]},
            "nr": 3, "constraint": table, "GRID_MAX": 1, "SUBPHASES": [1.1, 2.1],
            "subphases": {(1.1, "PHASE"): 1, (1.1, "BEG"): 0, (1.1, "END"): 0,
                          (2.1, "PHASE"): 2, (2.1, "BEG"): 1, (2.1, "END"): 1},
            "PIM": [(0, 1)], "MOD_MODULES": ["PIM"]}
    if epsilon:
        data["epsilon"] = {(2, r, 1): epsilon for r in (1, 2)}
    return data


def solve_impact(data: dict, q: np.ndarray, v_minus: np.ndarray):
    m = pyamplify.amplify_model("impact")
    m.ZERO = Objective(rule=lambda m: sum(m.iota[i] ** 2 for i in m.iota))
    pyamplify.problem(m, objective="ZERO", variables=[("v", lambda m, j, k: k == 1), "iota"],
                      constraints=["IME", "POSTV"])
    inst = instantiate(m, data)
    for j in inst.Q:
        for k in (0, 1):
            inst.q[j, k].fix(q[j - 1])
        inst.v[j, 0].fix(v_minus[j - 1])
    from pyomo.contrib.solver.common.factory import SolverFactory

    from pyamplify.solvers.path import ensure_solvers_on_path

    ensure_solvers_on_path()
    res = SolverFactory("ipopt").solve(inst, writer_config={"linear_presolve": False})
    assert res.termination_condition.name == "convergenceCriteriaSatisfied"
    v_plus = np.array([value(inst.v[j, 1]) for j in inst.Q])
    return v_plus, np.array([value(inst.iota[2, r, 1]) for r in (1, 2)]), inst


@pytest.mark.parametrize("epsilon", [0.0, 0.5])
def test_impulse_map(epsilon):
    rng = np.random.default_rng(7)
    q = np.concatenate([[0.1, 0.8], rng.uniform(-0.8, 0.8, 5)])
    v_minus = rng.normal(size=7)
    data = impact_data(epsilon)
    v_plus, iota, inst = solve_impact(data, q, v_minus)
    M, _ = pyamplify.dynamics(data, q, v_minus)
    J = pyamplify.constraint_kinematics(data, q, v_minus)[2].J
    Minv_JT = np.linalg.solve(M, J.T)
    iota_ref = -np.linalg.solve(J @ Minv_JT, (1 + epsilon) * (J @ v_minus))
    np.testing.assert_allclose(iota, iota_ref, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(v_plus, v_minus + Minv_JT @ iota_ref, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(J @ v_plus, -epsilon * (J @ v_minus), atol=1e-9)
    np.testing.assert_allclose(M @ (v_plus - v_minus), J.T @ iota, atol=1e-8)
