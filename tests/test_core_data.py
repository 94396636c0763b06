"""Data files and build-time checks of the core model.

* data/acrobot.dat and data/acrobot.json build identical instances (every Param, Set, Var
  value / bounds / fixed flag and Constraint active flag after the problem statement).
* For the four OptimTraj demos the original Amplify data file (reference/amplify-data) builds
  the same instance as data/<demo>.dat (and .json).
* Bad data raise pyamplify.errors.DataError naming the field.
* pyamplify.dynamics on the acrobot matches the closed-form double pendulum.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from pyomo.environ import Constraint, Param, Set, Var, value

import pyamplify
from pyamplify.api import load_problem
from pyamplify.datafile import instantiate
from pyamplify.errors import DataError

ROOT = Path(__file__).resolve().parents[1]
from paths import require_reference  # noqa: E402
DEMOS = {"acrobot": "acrobot.dat", "cart_pole_force": "cart-pendulum-utot.dat",
         "cart_pole_time": "cart-pendulum-time.dat", "moving_block": "moving-block.dat"}


def snapshot(inst) -> dict:
    """Every Param / Set value, Var (value, lb, ub, fixed) and Constraint active flag."""
    out = {}
    for p in inst.component_objects(Param):
        if p.is_indexed():
            d = {}
            for idx in p.index_set():
                try:
                    d[idx] = value(p[idx])
                except ValueError:  # no value and no default
                    pass
            out["param", p.name] = d
        else:
            try:
                out["param", p.name] = value(p)
            except ValueError:
                out["param", p.name] = None
    for s in inst.component_objects(Set):
        out["set", s.name] = ({i: list(s[i]) for i in s} if s.is_indexed() else list(s))
    for v in inst.component_objects(Var):
        out["var", v.name] = {i: (vd.value, vd.lb, vd.ub, vd.fixed) for i, vd in v.items()}
    for c in inst.component_objects(Constraint):
        out["con", c.name] = {i: cd.active for i, cd in c.items()}
    return out


def differences(a: dict, b: dict) -> list:
    diffs = [("missing", k) for k in set(a) ^ set(b)]
    for k in set(a) & set(b):
        x, y = a[k], b[k]
        if x == y:
            continue
        if isinstance(x, dict) and isinstance(y, dict):
            bad = [(i, x.get(i), y.get(i)) for i in set(x) | set(y) if x.get(i) != y.get(i)]
            diffs.append((k, len(bad), bad[:3]))
        else:
            diffs.append((k, x, y))
    return diffs


def problem_model(demo: str):
    path = ROOT / "problems" / f"{demo}.py"
    if not path.is_file():
        pytest.skip(f"problems/{demo}.py does not exist yet")
    return load_problem(path)


# ------------------------------------------------------------------ data files


def test_acrobot_dat_and_json_build_identical_instances():
    model = problem_model("acrobot")
    a = instantiate(model, ROOT / "data" / "acrobot.dat")
    b = instantiate(model, ROOT / "data" / "acrobot.json")
    sa, sb = snapshot(a), snapshot(b)
    assert differences(sa, sb) == []
    # the snapshot is not vacuous: it holds the data and the presolved problem
    assert sa["param", "GRID_MAX"] == 19 and sa["set", "SUBPHASES"] == [1.1]
    assert sa["param", "robot"][2, "F_TH"] == 0.5
    assert sa["param", "robot"][1, "Q_LB"] == -math.inf
    assert sa["var", "q"][1, 19][0] == pytest.approx(math.pi) and sa["var", "q"][1, 19][3]
    assert sa["var", "t"][19][0] == 2.0 and sa["var", "t"][19][3]  # fixed by TF presolve
    assert sa["con", "X0"][1] is False                               # presolved away
    assert sa["var", "q"][2, 5][0] == pytest.approx(1.570796326794897)
    # and it can tell instances apart
    b.q[2, 5].value = 0.0
    assert differences(sa, snapshot(b))


@pytest.mark.parametrize("demo", list(DEMOS))
def test_original_amplify_data_builds_the_same_instance(demo):
    model = problem_model(demo)
    ours = ROOT / "data" / f"{demo}.dat"
    original = require_reference() / DEMOS[demo]
    if not original.is_file():
        pytest.skip(f"{original} is not available")
    s_ours = snapshot(instantiate(model, ours))
    assert differences(snapshot(instantiate(model, original)), s_ours) == []
    assert differences(snapshot(instantiate(model, ours.with_suffix(".json"))), s_ours) == []
    assert len(s_ours["set", "GRID0"]) >= 10


# ------------------------------------------------------------------ build-time checks

ZERO_COLS = ("S_RX", "S_RY", "S_PX", "S_PY", "S_PZ", "F_RX", "F_RY", "F_RZ", "F_PX", "F_PY",
             "F_PZ", "F_TH", "M_RX", "M_RY", "M_RZ", "M_PX", "M_PZ", "IXX", "IYY", "IZZ",
             "IXY", "IXZ", "IYZ")


def base_data(N: int = 4) -> dict:
    """A valid 2-link planar chain on a TRAP grid."""
    robot = {}
    for i in (1, 2):
        robot.update({(i, c): 0 for c in ZERO_COLS})
        robot.update({(i, "PARENT"): i - 1, (i, "S_RZ"): 1, (i, "MASS"): 1,
                      (i, "M_PY"): -1, (i, "M_TH"): 0.5})
    robot.update({(2, "F_PY"): -1, (2, "F_TH"): 0.5})
    return {"GRID_MAX": N, "SUBPHASES": [1.1],
            "subphases": {(1.1, "PHASE"): 1, (1.1, "BEG"): 0, (1.1, "END"): N},
            "MOD_MODULES": ["ODE"], "nq": 2, "robot": robot, "spat_ag": {5: 9.81},
            "ODE_SOLVERS": ["RK"], "ODE_K": {"RK": 2},
            "ODE_AK": {("RK", 2, 1): 0.5, ("RK", 2, 2): 0.5},
            "ODE_bK": {("RK", 1): 0.5, ("RK", 2): 0.5}, "ODE_cK": {("RK", 1): 0, ("RK", 2): 1},
            "ODE_SUBGRID": {"RK": [(0, N)]}}


def with_robot(**cells) -> dict:
    d = base_data()
    d["robot"] = dict(d["robot"])
    for key, val in cells.items():
        col, i = key.rsplit("_", 1)
        d["robot"][int(i), col] = val
    return d


def two_subphases(a: tuple, b: tuple, labels=(1.1, 1.2)) -> dict:
    d = base_data(10)
    d["SUBPHASES"] = list(labels)
    d["subphases"] = {(labels[0], "PHASE"): 1, (labels[0], "BEG"): a[0],
                      (labels[0], "END"): a[1],
                      (labels[1], "PHASE"): 1, (labels[1], "BEG"): b[0],
                      (labels[1], "END"): b[1]}
    d["ODE_SUBGRID"] = {"RK": [a, b]}
    return d


def test_base_data_is_valid():
    inst = instantiate(pyamplify.amplify_model(), base_data())
    assert list(inst.GRID0) == [0, 1, 2, 3, 4]
    assert list(inst.REVOLUTE) == [1, 2]
    inst = instantiate(pyamplify.amplify_model(), two_subphases((0, 4), (5, 10)))
    assert list(inst.GRID_SUB[1.2]) == [5, 6, 7, 8, 9, 10]


BAD = {
    "parent_equal_child": (with_robot(PARENT_2=2), "robot.PARENT", "PARENT"),
    "parent_after_child": (with_robot(PARENT_1=2, PARENT_2=0), "robot.PARENT", "PARENT"),
    "phase_not_floor": (
        {**base_data(), "subphases": {(1.1, "PHASE"): 2, (1.1, "BEG"): 0, (1.1, "END"): 4}},
        "subphases", "PHASE"),
    "beg_after_end": (
        {**base_data(), "subphases": {(1.1, "PHASE"): 1, (1.1, "BEG"): 4, (1.1, "END"): 0}},
        "subphases", "BEG"),
    "overlapping_subphases": (two_subphases((0, 6), (4, 10)), "subphases", "overlap"),
    "unnormalised_rotation_axis": (with_robot(S_RZ_2=2), "robot", "norm"),
    "unnormalised_translation_axis": (with_robot(S_RZ_2=0, S_PX_2=0.5), "robot", "norm"),
    "rotation_and_translation_axis": (with_robot(S_PX_2=1), "robot.S_*", "neither"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_data_raises_data_error_naming_the_field(case):
    data, field, word = BAD[case]
    with pytest.raises(DataError) as err:
        instantiate(pyamplify.amplify_model(), data)
    assert err.value.field == field
    assert str(err.value).startswith(f"{field}: ") and word in str(err.value)


# ------------------------------------------------------------------ dynamics

G, L1, LC1, LC2 = 9.81, 0.5, 0.5, 0.5  # acrobot: unit point masses, links 0.5 m


def double_pendulum(q, v):
    """Closed-form M, b of two unit point masses (angles from hanging down, about z)."""
    q1, q2 = q
    v1, v2 = v
    c2, s2 = math.cos(q2), math.sin(q2)
    M = np.array([[LC1 ** 2 + L1 ** 2 + LC2 ** 2 + 2 * L1 * LC2 * c2, LC2 ** 2 + L1 * LC2 * c2],
                  [LC2 ** 2 + L1 * LC2 * c2, LC2 ** 2]])
    b = np.array([-L1 * LC2 * s2 * (2 * v1 * v2 + v2 ** 2)
                  + (LC1 + L1) * G * math.sin(q1) + LC2 * G * math.sin(q1 + q2),
                  L1 * LC2 * s2 * v1 ** 2 + LC2 * G * math.sin(q1 + q2)])
    return M, b


@pytest.mark.parametrize("source", ["data/acrobot.dat", "data/acrobot.json", "amplify"])
def test_dynamics_acrobot_at_rest(source):
    path = require_reference() / "acrobot.dat" if source == "amplify" else ROOT / source
    M, b = pyamplify.dynamics(path, [0.0, 0.0], [0.0, 0.0])
    assert M.shape == (2, 2) and b.shape == (2,)
    assert np.abs(b).max() < 1e-15
    assert np.allclose(M, [[1.25, 0.5], [0.5, 0.25]], rtol=0, atol=1e-14)
    assert np.allclose(M, double_pendulum([0, 0], [0, 0])[0], rtol=0, atol=1e-14)


def test_dynamics_acrobot_general_state():
    rng = np.random.default_rng(7)
    for _ in range(3):
        q, v = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2)
        M, b = pyamplify.dynamics(ROOT / "data" / "acrobot.dat", q, v)
        M_ref, b_ref = double_pendulum(q, v)
        assert np.allclose(M, M_ref, rtol=0, atol=1e-12)
        assert np.allclose(b, b_ref, rtol=0, atol=1e-12)
    # data dict route gives the same numbers
    M2, b2 = pyamplify.dynamics(base_data(), q, v)
    assert np.allclose(M2, M, atol=1e-14) and np.allclose(b2, b, atol=1e-14)
