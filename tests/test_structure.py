"""Structural sparsity (our presolve, paper Sec. VI): no identically-zero term reaches the NL file.

* The Jacobian of each EOM row, parsed from the NL file's J segments (with the .row/.col name
  files), contains only variables the kinematic tree allows: q, v, a of bodies in
  ancestors(j) u subtree(j), and u[j] (acrobot: exactly that set; branching tree: a subset,
  with the a-pattern equal to the structurally nonzero M entries).
* The pattern sets (X_UP_NZ, IC_IDX, M_IDX, CRBF_PAIRS, SPAT_V_IDX) hold no pair outside the
  tree relation, X_UP_NZ of a z-revolute joint with a y offset is the hand-computed pattern,
  and no named Expression or core constraint carries a 0 * x factor or a literal 0 term.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from pyomo.core.expr.numvalue import native_numeric_types
from pyomo.core.expr.numeric_expr import (DivisionExpression, LinearExpression,
                                          MonomialTermExpression, ProductExpression,
                                          SumExpression)
from pyomo.environ import Constraint, Expression, Objective, value

import pyamplify
from pyamplify.api import load_problem
from pyamplify.crba import M_entry
from pyamplify.datafile import instantiate
from pyamplify.grid import label

ROOT = Path(__file__).resolve().parents[1]

# ------------------------------------------------------------------ NL file parsing


def nl_jacobian(nl: Path) -> dict[str, set[str]]:
    """Row name -> names of the variables in its J segment (``J<row> <count>`` + pairs)."""
    rows = nl.with_suffix(".row").read_text().splitlines()
    cols = nl.with_suffix(".col").read_text().splitlines()
    lines = nl.read_text().splitlines()
    out, i = {}, 0
    while i < len(lines):
        if lines[i].startswith("J"):
            r, n = (int(x) for x in lines[i][1:].split("#")[0].split())
            out[rows[r]] = {cols[int(lines[i + 1 + t].split()[0])] for t in range(n)}
            i += n + 1
        else:
            i += 1
    return out


def parse_name(name: str) -> tuple[str, tuple]:
    """'q[2,3.2]' -> ('q', (2, 3.2)) with grid labels canonical."""
    match = re.fullmatch(r"(\w+)\[(.*)\]", name)
    if match is None:
        return name, ()
    base, idx = match.groups()
    return base, tuple(x if re.fullmatch(r"[A-Za-z_]\w*", x) else label(float(x))
                       for x in idx.split(","))


def write_nl(inst, tmp_path: Path) -> Path:
    path = tmp_path / "model.nl"
    inst.write(str(path), format="nl", io_options={"symbolic_solver_labels": True})
    return path


def eom_rows(jac) -> dict[tuple[int, object], set[tuple[str, int, object]]]:
    """(j, k) -> {(var, body, k)} for every EOM[i,k,j] row of the NL file."""
    out = {}
    for row, names in jac.items():
        base, idx = parse_name(row)
        if base != "EOM":
            continue
        _, k, j = idx
        out[int(j), k] = {(b,) + tuple(ix) for b, ix in map(parse_name, names)}
    return out


def related(inst, j) -> set[int]:
    return ({i for i in inst.A[j] if i != 0} | set(inst.S[j]))


def allowed(inst, j, k) -> set:
    rel = related(inst, j)
    return {(x, l_, k) for x in ("q", "v", "a") for l_ in rel} | {("u", j, k)}


def free(inst, keys) -> set:
    return {key for key in keys if not getattr(inst, key[0])[key[1], key[2]].fixed}


# ------------------------------------------------------------------ robots

COLS = ("S_RX S_RY S_RZ S_PX S_PY S_PZ F_RX F_RY F_RZ F_PX F_PY F_PZ F_TH MASS "
        "M_RX M_RY M_RZ M_PX M_PY M_PZ M_TH IXX IYY IZZ IXY IXZ IYZ").split()
COM = (0, 0, 0, 0.48, 0.6, 0.64, 0.3)  # a generic COM offset (unit direction, 0.3 m)


def body(parent, S, F=(0,) * 7, M=COM) -> dict:
    d = dict.fromkeys(COLS, 0.0)
    d.update(PARENT=parent, MASS=1.0, IXX=0.1, IYY=0.2, IZZ=0.3)
    d.update(zip(COLS[0:6], S))
    d.update(zip(COLS[6:13], F))
    d.update(zip(COLS[14:21], M))
    return d


# parent array [0, 1, 1, 0, 4]: bodies 2 and 3 are siblings under 1; 4-5 a separate branch.
# Generic (tilted) axes so every tree-related M entry is structurally nonzero; body 4 is
# prismatic; body 5 is a z-revolute with a pure y offset (the X_UP_NZ hand-check case).
BRANCH = {
    1: body(0, (0, 0, 1, 0, 0, 0)),
    2: body(1, (0.6, 0.8, 0, 0, 0, 0), (0, 0, 0, 1, 0, 0, 0.5)),
    3: body(1, (0, 0.6, 0.8, 0, 0, 0), (0, 0, 0, 0, 0, 1, 0.4)),
    4: body(0, (0, 0, 0, 0.6, 0, 0.8)),
    5: body(4, (0, 0, 1, 0, 0, 0), (0, 0, 0, 0, -1, 0, 0.3)),
}
PARENTS = {1: 0, 2: 1, 3: 1, 4: 0, 5: 4}
TREE_REL = {1: {1, 2, 3}, 2: {1, 2}, 3: {1, 3}, 4: {4, 5}, 5: {4, 5}}  # A_j u S_j by hand


def branch_data(N=2, robot=BRANCH) -> dict:
    return {"GRID_MAX": N, "SUBPHASES": [1.1],
            "subphases": {(1.1, "PHASE"): 1, (1.1, "BEG"): 0, (1.1, "END"): N},
            "MOD_MODULES": ["ODE"], "nq": len(robot),
            "robot": {(i, c): v for i, d in robot.items() for c, v in d.items()},
            "spat_ag": {5: 9.81}, "ODE_SOLVERS": ["RK"], "ODE_K": {"RK": 4},
            # RK4: zero tableau entries must not produce 0 * v terms
            "ODE_AK": {("RK", 2, 1): 0.5, ("RK", 3, 2): 0.5, ("RK", 4, 3): 1.0},
            "ODE_bK": {("RK", 1): 1 / 6, ("RK", 2): 1 / 3, ("RK", 3): 1 / 3, ("RK", 4): 1 / 6},
            "ODE_cK": {("RK", 1): 0, ("RK", 2): 0.5, ("RK", 3): 0.5, ("RK", 4): 1},
            "ODE_SUBGRID": {"RK": [(0, N)]}}


@pytest.fixture(scope="module")
def branch():
    m = pyamplify.amplify_model("branch")
    m.OBJ = Objective(rule=lambda m: sum(m.u[j, k] ** 2 for j in m.Q for k in m.GRID0))
    pyamplify.problem(m, objective="OBJ", variables=["q", "v", "a", "u", "t", "h"],
                      constraints=["EOM", "ODE_DEFQ", "ODE_DEFV", "ODE_COLQ", "ODE_COLV",
                                   "ODE_DEFTIME", "ODE_COLTIME"])
    return instantiate(m, branch_data())


@pytest.fixture(scope="module")
def acrobot():
    model = load_problem(ROOT / "problems" / "acrobot.py")
    return instantiate(model, ROOT / "data" / "acrobot.dat")


def _demo_instance(demo: str):
    return instantiate(load_problem(ROOT / "problems" / f"{demo}.py"), ROOT / "data" / f"{demo}.dat")


@pytest.fixture(scope="module")
def five_link():
    return _demo_instance("five_link")


@pytest.fixture(scope="module")
def biped_hzd():
    return _demo_instance("biped_hzd")


# ------------------------------------------------------------------ tests: NL Jacobian


def test_acrobot_eom_jacobian_is_exactly_the_tree_pattern(acrobot, tmp_path):
    rows = eom_rows(nl_jacobian(write_nl(acrobot, tmp_path)))
    # one row per joint and grid point
    assert set(rows) == {(j, k) for j in acrobot.Q for k in acrobot.GRID0}
    for (j, k), got in rows.items():
        # acrobot: both joints are related, M is full, b depends on q1, q2, v1, v2
        assert got == free(acrobot, allowed(acrobot, j, k)), (j, k)
    # spot checks: u[1] is fixed at 0 (U_SHLDR), q, v at both ends fixed (X0, V0, QF, VF)
    assert rows[1, 5] == {("a", 1, 5), ("a", 2, 5), ("q", 1, 5), ("q", 2, 5),
                          ("v", 1, 5), ("v", 2, 5)}
    assert rows[2, 0] == {("a", 1, 0), ("a", 2, 0), ("u", 2, 0)}


def test_branching_tree_eom_jacobian(branch, tmp_path):
    assert {i: branch.P[i] for i in branch.L1} == PARENTS
    assert {j: related(branch, j) for j in branch.Q} == TREE_REL
    jac = nl_jacobian(write_nl(branch, tmp_path))
    rows = eom_rows(jac)
    assert set(rows) == {(j, k) for j in branch.Q for k in branch.GRID0}
    assert len(branch.GRID0) == 1 + 2 * 4  # RK4 stage nodes i.2, i.3, i.4
    for (j, k), got in rows.items():
        extra = got - allowed(branch, j, k)
        assert not extra, f"EOM row j={j} k={k} has unrelated variables {sorted(extra)}"
        # accelerations: exactly the structurally nonzero M_jl, here every related body
        assert {l_ for (x, l_, _) in got if x == "a"} == TREE_REL[j]
        assert ("u", j, k) in got and ("v", j, k) in got
        # every variable of the row is at node k
        assert {kk for (_, _, kk) in got} == {k}
    # sibling 3 and the other branch never reach row 2; branch 1-2-3 never reaches row 5
    k = 1
    assert not {l_ for (_, l_, _) in rows[2, k]} & {3, 4, 5}
    assert not {l_ for (_, l_, _) in rows[5, k]} & {1, 2, 3}
    # revolute roots and their subtree q appear (gravity along y is not parallel to z)
    assert {l_ for (x, l_, _) in rows[1, k] if x == "q"} == {1, 2, 3}
    # the prismatic joint 4 is invariant under translation: q4 appears in no EOM row
    assert not any(("q", 4, kk) in got for (_, kk), got in rows.items())
    # RK rows: only the nodes of their step, and never a zero-weight stage
    checked = 0
    for name, names in jac.items():
        base, idx = parse_name(name)
        if base == "ODE_COLQ":
            _, i, kst, j = idx
            got = {parse_name(n) for n in names}
            # RK4: stage k's q uses v at stage k-1 only (A has one nonzero per row)
            prev = branch.ODE_NODE["RK", int(i), int(kst) - 1]
            expected = {("q", (j, branch.ODE_NODE["RK", int(i), int(kst)])), ("q", (j, i)),
                        ("v", (j, label(prev))), ("h", ("RK", i))}
            expected = {(b, ix) for b, ix in expected if not getattr(branch, b)[ix].fixed}
            assert got == expected, name
            checked += 1
    assert checked == 2 * 3 * 5  # steps x own stages (i.2, i.3, i.4) x joints


# ------------------------------------------------------------------ tests: pattern sets


def xup_numpy(q: float, py: float) -> np.ndarray:
    """[E 0; -E [p]x E], E = Rz(q)^T, p = (0, py, 0)."""
    c, s = math.cos(q), math.sin(q)
    E = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    px = np.array([[0, 0, py], [0, 0, 0], [-py, 0, 0]])
    X = np.zeros((6, 6))
    X[:3, :3] = X[3:, 3:] = E
    X[3:, :3] = -E @ px
    return X


def test_x_up_pattern_revolute_z_with_y_offset(acrobot, branch):
    rot = [(1, 1), (1, 2), (2, 1), (2, 2), (3, 3)]
    block = rot + [(r + 3, c + 3) for r, c in rot]
    # body 1 of the acrobot: z-revolute, no offset -> block-diagonal rotation only
    assert sorted(acrobot.X_UP_NZ[1]) == sorted(block)
    # -E [p]x with p = (0, py, 0) is nonzero at (4,3) = -c py, (5,3) = s py, (6,1) = py
    expected = sorted(block + [(4, 3), (5, 3), (6, 1)])
    assert len(expected) == 13
    assert sorted(acrobot.X_UP_NZ[2]) == expected      # F_PY = -1, F_TH = 0.5
    assert sorted(branch.X_UP_NZ[5]) == expected       # F_PY = -1, F_TH = 0.3
    for inst, i, py in ((acrobot, 2, -0.5), (branch, 5, -0.3)):
        k = inst.GRID0.at(2)
        inst.q[i, k].value = 0.7
        X = xup_numpy(0.7, py)
        for r in range(1, 7):
            for c in range(1, 7):
                if (r, c) in expected:
                    assert value(inst.X_up[i, r, c, k]) == pytest.approx(X[r - 1, c - 1],
                                                                        abs=1e-14)
                else:
                    assert X[r - 1, c - 1] == 0
    # prismatic joint 4 (no offset): identity plus the q-dependent lower-left block of
    # -[s q]x with s = (0.6, 0, 0.8): entries (4,2), (5,1), (5,3), (6,2)
    ident = [(r, r) for r in range(1, 7)]
    assert sorted(branch.X_UP_NZ[4]) == sorted(ident + [(4, 2), (5, 1), (5, 3), (6, 2)])


def test_index_sets_respect_the_tree(branch, acrobot):
    tree_pairs = {(i, j) for i in branch.L1 for j in branch.A[i] if j != 0}
    assert set(branch.M_IDX) <= tree_pairs
    assert set(branch.M_IDX) == tree_pairs  # generic axes: every related pair is nonzero
    assert set(branch.CRBF_PAIRS) == tree_pairs
    assert {(i, j) for (i, j, _) in branch.CRBF_IDX} <= tree_pairs
    for (i, r, c) in branch.IC_IDX:
        assert i in branch.L1 and r <= c
    assert {i for (i, _) in branch.SPAT_V_IDX} == set(branch.L1)
    # planar acrobot: v_1 = (0, 0, q1', 0, 0, 0); v_2 has wz, vx, vy only
    assert list(acrobot.V_NZ[1]) == [3]
    assert list(acrobot.V_NZ[2]) == [3, 4, 5]
    assert set(acrobot.SPAT_V_IDX) == {(1, 3), (2, 3), (2, 4), (2, 5)}
    # planar inertia (z-rotation, xy motion): only wz, vx, vy couple
    planar = {(3, 3), (3, 4), (3, 5), (4, 4), (4, 5), (5, 5), (1, 1), (1, 2), (2, 2),
              (1, 6), (2, 6), (6, 6)}
    assert {(r, c) for (_, r, c) in acrobot.IC_IDX} <= planar


def test_siblings_have_no_mass_matrix_entry(branch):
    k = branch.GRID0.first()
    unrelated = [(2, 3), (1, 4), (1, 5), (2, 4), (2, 5), (3, 4), (3, 5)]
    for i, j in unrelated:
        assert (i, j) not in branch.M_IDX and (j, i) not in branch.M_IDX
        assert M_entry(branch, i, j, k) is None
        assert M_entry(branch, j, i, k) is None
    for i, j in [(2, 1), (3, 1), (5, 4)]:
        assert M_entry(branch, i, j, k) is M_entry(branch, j, i, k) is branch.M[i, j, k]
    # numerically: dynamics() agrees, the unrelated entries are exact zeros and the related
    # entries are nonzero at a random configuration
    rng = np.random.default_rng(3)
    M, _ = pyamplify.dynamics(branch_data(), rng.uniform(-1, 1, 5), rng.uniform(-1, 1, 5))
    assert np.allclose(M, M.T, atol=1e-14)
    for i, j in unrelated:
        assert M[i - 1, j - 1] == 0.0
    for i, j in [(2, 1), (3, 1), (5, 4)]:
        assert abs(M[i - 1, j - 1]) > 1e-6
    assert np.all(np.linalg.eigvalsh(M) > 0)


# ------------------------------------------------------------------ tests: expression trees


def _is_zero_constant(x) -> bool:
    if type(x) in native_numeric_types:
        return x == 0
    # constants and (mutable or not) Params: anything that can never be a variable
    return not x.is_potentially_variable() and value(x) == 0


def zero_terms(expr) -> list[str]:
    """Literal zero factors of products and zero terms of sums, not descending into named
    Expressions (each is checked on its own)."""
    bad, stack = [], [expr]
    while stack:
        e = stack.pop()
        if type(e) in native_numeric_types or not hasattr(e, "args"):
            continue
        if getattr(e, "is_named_expression_type", lambda: False)():
            continue
        args = list(e.args)
        if isinstance(e, (ProductExpression, MonomialTermExpression)):
            bad += [str(e) for a in args if _is_zero_constant(a)]
        elif isinstance(e, DivisionExpression):
            bad += [str(e) for a in args[:1] if _is_zero_constant(a)]
        elif isinstance(e, (SumExpression, LinearExpression)):
            bad += [str(e) for a in args if _is_zero_constant(a)]
        stack += args
    return bad


def test_zero_term_detector_detects():
    from pyomo.environ import ConcreteModel, Param, Var

    m = ConcreteModel()
    m.x = Var()
    m.p = Param(initialize=0, mutable=True)
    assert zero_terms(ProductExpression((0.0, m.x)) + m.x)
    assert zero_terms(m.p * m.x + m.x)
    assert zero_terms(SumExpression([m.x * m.x, 0]))
    assert zero_terms(m.x * m.x + m.x) == []


@pytest.mark.parametrize("which", ["acrobot", "branch", "five_link", "biped_hzd"])
def test_no_zero_products_in_named_expressions(which, request):
    inst = request.getfixturevalue(which)
    n = 0
    for comp in inst.component_objects(Expression):
        for ed in comp.values():
            n += 1
            body = ed.expr
            assert not _is_zero_constant(body), f"{ed.name} is identically 0"
            assert not zero_terms(body), (ed.name, zero_terms(body))
    assert n > 100
    for con in inst.component_objects(Constraint):
        if con.local_name not in inst.CORE_CONSTRAINTS:
            continue
        for cd in con.values():
            assert not zero_terms(cd.body), (cd.name, zero_terms(cd.body))
