"""Runge-Kutta transcription (paper Sec. VII, Eq. RK; catalog A.6): convergence orders, stage
nodes, stage times, quadrature, and two integrators on adjacent sub-grids.

The test ODE is a 1-DOF revolute point-mass pendulum (mass 1 kg at 1 m along -y of the joint,
gravity 9.81 m/s^2 along -y, input u fixed at 0), so the core's EOM row reads
q'' = -(g/l) sin q. Initial state q(0) = 1 rad, v(0) = 0, horizon t(0) = 0, t(N) = T = 2 s with
uniform steps (ODE_DEFSTEP). The problem is a square feasibility system (constant objective),
solved by Ipopt with tol = 1e-14 (documented: the finest-grid errors below are >= 1e-9, far
above the ~1e-14 residual Ipopt leaves on a square Newton system). The reference solution is
scipy's DOP853 with rtol = atol = 1e-13.

Grid ranges per method were chosen in the asymptotic regime (successive error ratios within
~10 % of 2^p) with the finest error well above 1e-9.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from pyomo.contrib.solver.common.factory import SolverFactory
from pyomo.environ import Constraint, Objective, value
from scipy.integrate import solve_ivp

import pyamplify
from pyamplify.datafile import instantiate
from pyamplify.grid import label
from pyamplify.runge_kutta import own_stages

G, LEN, T, Q0, V0 = 9.81, 1.0, 2.0, 1.0, 0.0
IPOPT_OPTIONS = {"tol": 1e-14, "print_level": 0}

# Tableaux (A, b, c) as stored in the data files (catalog A.6).
TABLEAUX = {
    "RK1": ([[0.0]], [1.0], [0.0]),
    "TRAP": ([[0, 0], [0.5, 0.5]], [0.5, 0.5], [0, 1]),
    "HS": ([[0, 0, 0],
            [0.2083333333333333, 0.3333333333333333, -0.04166666666666666],
            [0.1666666666666667, 0.6666666666666666, 0.1666666666666667]],
           [0.1666666666666667, 0.6666666666666666, 0.1666666666666667], [0, 0.5, 1]),
    "RK4": ([[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1, 0]],
            [1 / 6, 1 / 3, 1 / 3, 1 / 6], [0, 0.5, 0.5, 1]),
    "COL3": ([[0.1388888888888889, -0.03597666752493894, 0.00978944401530831],
              [0.3002631949808646, 0.2222222222222222, -0.02248541720308683],
              [0.2679883337624695, 0.4804211119693834, 0.1388888888888889]],
             [0.2777777777777778, 0.4444444444444445, 0.2777777777777778],
             [0.1127016653792583, 0.5, 0.887298334620742]),
}
ORDER = {"RK1": 1, "TRAP": 2, "HS": 4, "RK4": 4, "COL3": 6}
GRIDS = {"RK1": (50, 100, 200, 400), "TRAP": (16, 32, 64), "HS": (16, 32, 64),
         "RK4": (32, 64, 128), "COL3": (8, 16, 32)}
# Fractional stage-node offsets per step (catalog A.6).
OWN_NODES = {"RK1": [], "TRAP": [], "HS": [0.2], "RK4": [0.2, 0.3, 0.4], "COL3": [0.1, 0.2, 0.3]}
A0_AK = {"RK1": (1, 0), "TRAP": (1, 1), "HS": (1, 1), "RK4": (1, 0), "COL3": (0, 0)}

ROBOT_ZERO_COLS = ("S_RX", "S_RY", "S_PX", "S_PY", "S_PZ", "F_RX", "F_RY", "F_RZ", "F_PX",
                   "F_PY", "F_PZ", "F_TH", "M_RX", "M_RY", "M_RZ", "M_PX", "M_PZ",
                   "IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ")


def pendulum_robot() -> dict:
    r = {(1, c): 0 for c in ROBOT_ZERO_COLS}
    r.update({(1, "PARENT"): 0, (1, "S_RZ"): 1, (1, "MASS"): 1, (1, "M_PY"): -1,
              (1, "M_TH"): LEN})
    return r


def tableau_data(name: str, solver: str = "RK") -> dict:
    A, b, c = TABLEAUX[name]
    K = len(b)
    return {"ODE_K": {solver: K},
            "ODE_AK": {(solver, k + 1, l + 1): A[k][l] for k in range(K) for l in range(K)},
            "ODE_bK": {(solver, k + 1): b[k] for k in range(K)},
            "ODE_cK": {(solver, k + 1): c[k] for k in range(K)}}


def merge(*dicts) -> dict:
    out: dict = {}
    for d in dicts:
        for key, val in d.items():
            if isinstance(val, dict) and isinstance(out.get(key), dict):
                out[key] = {**out[key], **val}
            else:
                out[key] = val
    return out


def pendulum_data(N: int, integrators: list[tuple[str, str, list]]) -> dict:
    """integrators: (solver name, tableau name, sub-grid pairs)."""
    base = {"GRID_MAX": N, "SUBPHASES": [1.1],
            "subphases": {(1.1, "PHASE"): 1, (1.1, "BEG"): 0, (1.1, "END"): N},
            "MOD_MODULES": ["ODE"], "nq": 1, "robot": pendulum_robot(), "spat_ag": {5: G},
            "ODE_SOLVERS": [s for s, _, _ in integrators],
            "ODE_SUBGRID": {s: pairs for s, _, pairs in integrators}}
    return merge(base, *(tableau_data(tab, s) for s, tab, _ in integrators))


def pendulum_model():
    m = pyamplify.amplify_model("pendulum")
    m.ZERO = Objective(expr=0.0)
    m.X0 = Constraint(rule=lambda m: m.q[1, m.GRID0.first()] == Q0)
    m.V0 = Constraint(rule=lambda m: m.v[1, m.GRID0.first()] == V0)
    m.T0 = Constraint(rule=lambda m: m.t[m.GRID0.first()] == 0)
    m.TF = Constraint(rule=lambda m: m.t[m.GRID0.last()] == T)
    pyamplify.problem(m, objective="ZERO", variables=["t", "q", "v", "a", "h"],
                      constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV",
                                   "ODE_COLV", "ODE_DEFTIME", "ODE_COLTIME",
                                   "X0", "V0", "T0", "TF"])
    return m


def rhs(t, y):
    return [y[1], -G / LEN * math.sin(y[0])]


@pytest.fixture(scope="module")
def reference():
    return solve_ivp(rhs, (0, T), [Q0, V0], method="DOP853", rtol=1e-13, atol=1e-13,
                     dense_output=True)


@pytest.fixture(scope="module")
def model():
    return pendulum_model()


def solve_pendulum(model, reference, N, integrators):
    inst = instantiate(model, pendulum_data(N, integrators))
    # the presolve has fixed every t (T0, TF, DEFSTEP, DEFTIME, COLTIME); seed q, v, a on the
    # reference so Newton starts in the right basin
    # (variables the presolve fixed keep their values)
    for k in inst.GRID0:
        q, v = reference.sol(value(inst.t[k]))
        for var, x in ((inst.q[1, k], q), (inst.v[1, k], v), (inst.a[1, k], -G / LEN * math.sin(q))):
            if not var.fixed:
                var.value = x
    res = SolverFactory("ipopt").solve(inst, solver_options=IPOPT_OPTIONS,
                                       raise_exception_on_nonoptimal_result=False)
    assert res.termination_condition.name == "convergenceCriteriaSatisfied"
    return inst


def final_errors(inst, reference, N):
    q_ref, v_ref = reference.sol(T)
    return abs(value(inst.q[1, N]) - q_ref), abs(value(inst.v[1, N]) - v_ref)


def slope(hs, errs) -> float:
    return float(np.polyfit(np.log(hs), np.log(errs), 1)[0])


def explicit_rk(name: str, N: int) -> tuple[float, float]:
    """Independent explicit RK integration of the pendulum with the same tableau."""
    A, b, _ = TABLEAUX[name]
    K, h, y = len(b), T / N, np.array([Q0, V0])
    for _ in range(N):
        ks = []
        for k in range(K):
            yk = y + h * sum((A[k][l] * ks[l] for l in range(k)), np.zeros(2))
            ks.append(np.array(rhs(0, yk)))
        y = y + h * sum(b[k] * ks[k] for k in range(K))
    return float(y[0]), float(y[1])


@pytest.mark.parametrize("name", list(ORDER))
def test_convergence_order(model, reference, name):
    Ns = GRIDS[name]
    eq, ev = [], []
    for N in Ns:
        inst = solve_pendulum(model, reference, N, [("RK", name, [(0, N)])])
        e_q, e_v = final_errors(inst, reference, N)
        eq.append(e_q)
        ev.append(e_v)
        # stage times t(stage k) = t(i) + c_k h on the solved instance, h = T / N
        h = T / N
        for (s, i, k) in inst.ODE_STAGE_IDX:
            assert value(inst.h[s, i]) == pytest.approx(h, abs=1e-13)
            assert value(inst.t[inst.ODE_NODE[s, i, k]]) == pytest.approx(
                (i + TABLEAUX[name][2][k - 1]) * h, abs=1e-12)
    hs = [T / N for N in Ns]
    p = ORDER[name]
    assert min(eq + ev) > 1e-10, "errors must stay well above roundoff / solver tolerance"
    assert slope(hs, eq) == pytest.approx(p, abs=0.3), (name, eq)
    assert slope(hs, ev) == pytest.approx(p, abs=0.3), (name, ev)
    # consistency: the finest grid is accurate to within C h^p with a sane constant
    assert eq[-1] < 10 * hs[-1] ** p * max(1.0, eq[0] / hs[0] ** p)


@pytest.mark.parametrize("name", ["RK1", "RK4"])
def test_explicit_methods_match_independent_integration(model, reference, name):
    N = 16
    inst = solve_pendulum(model, reference, N, [("RK", name, [(0, N)])])
    q_ex, v_ex = explicit_rk(name, N)
    assert value(inst.q[1, N]) == pytest.approx(q_ex, abs=1e-10)
    assert value(inst.v[1, N]) == pytest.approx(v_ex, abs=1e-10)


@pytest.mark.parametrize("name", list(ORDER))
def test_stage_nodes(model, name):
    N = 4
    inst = instantiate(model, pendulum_data(N, [("RK", name, [(0, N)])]))
    assert (inst.ODE_a0["RK"], inst.ODE_aKs["RK"]) == A0_AK[name]
    expected = sorted([i for i in range(N + 1)]
                      + [label(i + d) for i in range(N) for d in OWN_NODES[name]])
    assert list(inst.GRID0) == expected
    assert len(inst.GRID0) == 1 + N * (1 + len(OWN_NODES[name]))
    # stage k of step i sits on i (k = 1, a0), i + 1 (k = K, aK) or its own node i.k
    K = len(TABLEAUX[name][1])
    for i in range(N):
        nodes = [inst.ODE_NODE["RK", i, k] for k in range(1, K + 1)]
        own = [label(i + d) for d in OWN_NODES[name]]
        assert [n for n in nodes if n not in (i, i + 1)] == own
        assert list(own_stages(inst, "RK")) == [k for k in range(1, K + 1)
                                                if inst.ODE_NODE["RK", i, k] in own]
    # presolve fixes the times: t(stage k) = t(i) + c_k h with h = T / N
    h = T / N
    for i in range(N):
        for k in range(1, K + 1):
            assert value(inst.t[inst.ODE_NODE["RK", i, k]]) == pytest.approx(
                (i + TABLEAUX[name][2][k - 1]) * h, abs=1e-13)
    # one collocation row per own stage and coordinate, one defect row per step
    assert len(inst.ODE_COLQ) == len(inst.ODE_COLV) == N * len(OWN_NODES[name])
    assert len(inst.ODE_DEFQ) == len(inst.ODE_DEFV) == N


@pytest.mark.parametrize("name", list(ORDER))
def test_quadrature_order(model, name):
    from pyomo.environ import exp

    p = ORDER[name]
    # exact for t^(p-1): int_0^T t^(p-1) dt = T^p / p
    inst = instantiate(model, pendulum_data(6, [("RK", name, [(0, 6)])]))
    poly = value(pyamplify.quadrature(inst, lambda m, k: m.t[k] ** (p - 1)))
    assert poly == pytest.approx(T ** p / p, rel=1e-12)
    # int_0^T t^2 dt = T^3 / 3: exact for p >= 3, else an O(h^p) error that is not zero
    sq = value(pyamplify.quadrature(inst, lambda m, k: m.t[k] ** 2))
    if p >= 3:
        assert sq == pytest.approx(T ** 3 / 3, rel=1e-12)
    else:
        assert abs(sq - T ** 3 / 3) > 1e-3
    # order p on a smooth integrand: int_0^T exp(t) dt = e^T - 1
    Ns = {1: (8, 16, 32, 64), 2: (8, 16, 32), 4: (4, 8, 16), 6: (2, 4, 8)}[p]
    errs = []
    for N in Ns:
        inst = instantiate(model, pendulum_data(N, [("RK", name, [(0, N)])]))
        errs.append(abs(value(pyamplify.quadrature(inst, lambda m, k: exp(m.t[k])))
                        - (math.exp(T) - 1)))
    assert slope([T / N for N in Ns], errs) == pytest.approx(p, abs=0.3), errs


def test_two_integrators_on_adjacent_subgrids(model, reference):
    N = 10
    integ = [("RK4", "RK4", [(0, 5)]), ("TRAP", "TRAP", [(5, 10)])]
    inst = solve_pendulum(model, reference, N, integ)
    assert list(inst.ODE_STEPS) == [("RK4", i) for i in range(5)] + [("TRAP", i)
                                                                     for i in range(5, 10)]
    expected = sorted(list(range(N + 1)) + [label(i + d) for i in range(5)
                                            for d in (0.2, 0.3, 0.4)])
    assert list(inst.GRID0) == expected
    # uniform steps across both sub-grids (one subphase)
    for key in inst.ODE_STEPS:
        assert value(inst.h[key]) == pytest.approx(T / N, abs=1e-13)
    # the result equals explicit RK4 for 5 steps followed by 5 trapezoid steps (solved by
    # Newton on the implicit trapezoid rule), computed independently
    h, y = T / N, np.array([Q0, V0])
    A, b, _ = TABLEAUX["RK4"]
    for _ in range(5):
        ks = []
        for k in range(4):
            ks.append(np.array(rhs(0, y + h * sum((A[k][l] * ks[l] for l in range(k)),
                                                  np.zeros(2)))))
        y = y + h * sum(b[k] * ks[k] for k in range(4))
    assert value(inst.q[1, 5]) == pytest.approx(y[0], abs=1e-10)
    assert value(inst.v[1, 5]) == pytest.approx(y[1], abs=1e-10)
    from scipy.optimize import fsolve

    for _ in range(5):
        f0 = np.array(rhs(0, y))
        y = fsolve(lambda z: z - y - h / 2 * (f0 + np.array(rhs(0, z))), y, xtol=1e-12)
    assert value(inst.q[1, 10]) == pytest.approx(y[0], abs=1e-9)
    assert value(inst.v[1, 10]) == pytest.approx(y[1], abs=1e-9)
    # and is close to the true solution (RK4 + TRAP with h = 0.2)
    e_q, _ = final_errors(inst, reference, N)
    assert e_q < 0.1
