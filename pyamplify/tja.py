"""Task Jacobian Algorithm (paper Alg. 3, Eqs. rv, spatJ, JB): J, phi = J-dot q-dot and y.

Alg. 3 is evaluated in world-aligned coordinates. With z_j the axis of joint j and x the
origin of constraint frame {k} on body b (world coordinates), the column j in A[b] of the
world-aligned spatial Jacobian ^{k-bar}J (Eq. spatJ) is ^{k-bar}X_b ^bX_j s_j =
(z_j, z_j x (x - p_j)) for a revolute joint and (0, z_j) for a prismatic one; the body-fixed
frame {k} rotates it by ^kE_0. J-dot q-dot (q-ddot = 0, no gravity) is the angular and the
classical linear acceleration of the frame origin in {k-bar}; in {k} the linear part is
^kE_0 (a - w x v), the time derivative of the body-fixed velocity. A row of J is
sum_{entries e of the row} R_e ^{k_e}J (Table IV); B^i of Eq. JB is J on the rows CON_F[i].
Outputs: y = R . (phi_x, phi_y, phi_z, x, y, z) with the Euler angles of ^kE_0
(phi_x = atan2(-E32, E33), phi_y = asin(E31), phi_z = atan2(-E21, E11), smooth atan2).

Reads: P, A (tree); robot (spatial data); q, v (state); cq, sq (spatial); GRID (grid);
       constraint, CON_*, A_con, CON_FRAME(S), CON_LOCAL (constraints).
Provides (world coordinates unless stated; m, rad, s):
    TJA_B               bodies on the paths of constrained bodies (union of A_con, without 0)
    E0[j, (a, c), k]    ^0E_j, orientation of body j (columns: body axes)
    d0[j, a, k]         origin of body j minus origin of its parent
    p0[j, a, k]         origin of body j
    z0[j, a, k]         axis of joint j
    w0[j, a, k]         angular velocity of body j (rad/s)
    dd0, pd0[j, a, k]   relative and absolute velocity of body j's origin (m/s)
    wd0, pdd0[j, a, k]  angular and linear acceleration of body j's origin at q-ddot = 0
    Ek[f, (a, c), k]    ^0E_k of constraint frame f (f in CON_FRAMES)
    r0, x0[f, a, k]     body origin -> frame origin, and the frame origin
    lever[(f, j), a, k] x0_f - p0_j for j in A[b] (FRAME_PATH pairs)
    wr0, vel0, acc0[f, a, k]    w0_b x r0, velocity and acceleration at q-ddot = 0 of the origin
    Rhat[e, c, k]       R_e of a body-fixed entry in world coordinates (c = 1..6)
    eul[f, a, k]        Euler angle a of frame f where some row selects it (EUL_IDX)
    J[(i, r), j, k]     row r of J^i, r in CON_J[i], at k in GRID[i] (JAC_NZ: nonzeros only)
    phi[i, r, k]        J-dot q-dot of the motion rows, (i, r, k) in CON_MGRID
    y[i, r, k], yd[i, r, k]     output and its rate J q-dot of the motion rows
                        (PHI_IDX, Y_IDX, YD_IDX: rows that are not identically zero, e.g.
                        a frame fixed to the world has no yd and phi; use ``row_value``)
Every quantity is constant-folded and sparse (pyamplify._terms): zero entries are absent,
constants are floats, single-factor entries are aliases.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from pyomo.environ import Expression, Set, asin

from pyamplify import _terms as T
from pyamplify.constraints import F_COLS, R_COLS, body_of, entry
from pyamplify.smooth import atan2
from pyamplify.spatial import ZERO_TOL, _clean, _col, _row, joint_kind, skew, twist_pose

AX = (1, 2, 3)
MAT = tuple((a, c) for a in AX for c in AX)
IDENTITY = {(a, a): 1.0 for a in AX}


# ------------------------------------------------------------------ build-time constants

@lru_cache(maxsize=4096)
def _joint(row: tuple[float, ...], j: int) -> dict:
    """R_F, p_F, the unit axis and C(q) = R_F R_J(q) = sum_f C_f f(q), f in {1, cos, sin}."""
    kind = joint_kind(row, j)
    RF, pF = twist_pose(_col(row, "F_RX F_RY F_RZ F_PX F_PY F_PZ"), _col(row, "F_TH")[0])
    axis = _col(row, "S_RX S_RY S_RZ" if kind == "revolute" else "S_PX S_PY S_PZ")
    if kind == "revolute":  # R_J = 1 + sin W + (1 - cos) W^2 (Eq. Ep)
        W = skew(axis)
        C = {"1": RF @ (np.eye(3) + W @ W), "cos": -RF @ W @ W, "sin": RF @ W}
    else:
        C = {"1": RF}
    return {"kind": kind, "pF": _clean(pF), "slide": _clean(RF @ axis), "axis": _clean(axis),
            "C": {f: _clean(c) for f, c in C.items()}}


def joint(m, j: int) -> dict:
    """Constants of joint j (cached on its robot-table row)."""
    return _joint(_row(m, j), j)


@lru_cache(maxsize=4096)
def _frame(values: tuple[float, ...]) -> dict:
    R, p = twist_pose(np.array(values[:6]), values[6])
    return {"R": _clean(R), "p": _clean(p)}


def frame(m, e) -> dict:
    """Pose (R, p) of entry e's constraint frame in its body's frame."""
    return _frame(tuple(float(entry(m, e)[c]) for c in F_COLS))


def selection(m, e) -> dict[int, float]:
    """Nonzero entries c -> R_c of entry e's row vector (c = 1..6)."""
    row = entry(m, e)
    return {c: float(row[col]) for c, col in enumerate(R_COLS, start=1)
            if abs(float(row[col])) > ZERO_TOL}


def _vec(a: np.ndarray) -> dict[int, float]:
    return {i + 1: float(x) for i, x in enumerate(a) if x}


# ------------------------------------------------------------------ views

def _v(m, name: str, owner, k) -> dict:
    return T.quantity_view(m, name, owner, TERMS[name], k)


def _body(m, name: str, j, k) -> dict:
    """View of a body quantity; the world (j = 0) is at rest at the origin, E0 = 1."""
    if j == 0:
        return dict(IDENTITY) if name == "E0" else {}
    return _v(m, name, j, k)


def _var(m, var: str, j, k):
    return T.PATTERN if k is None else getattr(m, var)[j, k]


def _basis(m, j, k) -> dict:
    if k is None:
        return {"1": 1.0, "cos": T.PATTERN, "sin": T.PATTERN}
    return {"1": 1.0, "cos": m.cq[j, k], "sin": m.sq[j, k]} if j in m.REVOLUTE else {"1": 1.0}


def _rotate(E: dict, vec: dict, a: int) -> list[tuple]:
    """Terms of (E vec)[a] for a matrix view E and a vector view (or dict of floats)."""
    return T.terms(*(T.term(1.0, E[a, b], vec[b]) for b in AX if (a, b) in E and b in vec))


def _plus(*parts: list) -> list[tuple]:
    return [t for part in parts for t in part]


def _entry(view: dict, a) -> list[tuple]:
    return T.terms(T.term(1.0, view[a])) if a in view else []


# ------------------------------------------------------------------ body kinematics (world)

def e0_terms(m, j, ac, k=None) -> list:
    """^0E_j = ^0E_P(j) R_F R_J(q_j)."""
    a, c = ac
    Ep, jt = _body(m, "E0", m.P[j], k), joint(m, j)
    basis = _basis(m, j, k)
    return T.terms(*(T.term(float(C[b - 1, c - 1]), Ep[a, b], basis[f])
                     for f, C in jt["C"].items() for b in AX
                     if (a, b) in Ep and C[b - 1, c - 1]))


def d0_terms(m, j, a, k=None) -> list:
    """^0E_P(j) (p_F + R_F s q_j) for prismatic joints, ^0E_P(j) p_F for revolute ones."""
    Ep, jt = _body(m, "E0", m.P[j], k), joint(m, j)
    found = _rotate(Ep, _vec(jt["pF"]), a)
    if jt["kind"] == "prismatic":
        found += T.times(_rotate(Ep, _vec(jt["slide"]), a), _var(m, "q", j, k))
    return found


def p0_terms(m, j, a, k=None) -> list:
    return _plus(_entry(_body(m, "p0", m.P[j], k), a), _entry(_v(m, "d0", j, k), a))


def z0_terms(m, j, a, k=None) -> list:
    return _rotate(_v(m, "E0", j, k), _vec(joint(m, j)["axis"]), a)


def _rate_terms(m, j, a, k) -> list:
    """z_j q-dot_j."""
    return T.times(_entry(_v(m, "z0", j, k), a), _var(m, "v", j, k))


def w0_terms(m, j, a, k=None) -> list:
    """w_j = w_P(j) + z_j q-dot_j (revolute)."""
    own = _rate_terms(m, j, a, k) if joint(m, j)["kind"] == "revolute" else []
    return _plus(_entry(_body(m, "w0", m.P[j], k), a), own)


def dd0_terms(m, j, a, k=None) -> list:
    """d/dt d0_j = w_P(j) x d0_j (+ z_j q-dot_j, prismatic)."""
    own = _rate_terms(m, j, a, k) if joint(m, j)["kind"] == "prismatic" else []
    return _plus(T.cross(_body(m, "w0", m.P[j], k), _v(m, "d0", j, k), a), own)


def pd0_terms(m, j, a, k=None) -> list:
    return _plus(_entry(_body(m, "pd0", m.P[j], k), a), _entry(_v(m, "dd0", j, k), a))


def _parent_cross_axis(m, j, a, k) -> list:
    """(w_P(j) x z_j) q-dot_j."""
    found = T.cross(_body(m, "w0", m.P[j], k), _v(m, "z0", j, k), a)
    return T.times(found, _var(m, "v", j, k))


def wd0_terms(m, j, a, k=None) -> list:
    """w-dot_j = w-dot_P(j) + (w_P(j) x z_j) q-dot_j (revolute)."""
    own = _parent_cross_axis(m, j, a, k) if joint(m, j)["kind"] == "revolute" else []
    return _plus(_entry(_body(m, "wd0", m.P[j], k), a), own)


def pdd0_terms(m, j, a, k=None) -> list:
    """p-ddot_j = p-ddot_P + w-dot_P x d0 + w_P x d0-dot (+ (w_P x z_j) q-dot_j, prismatic)."""
    p = m.P[j]
    found = _plus(_entry(_body(m, "pdd0", p, k), a),
                  T.cross(_body(m, "wd0", p, k), _v(m, "d0", j, k), a),
                  T.cross(_body(m, "w0", p, k), _v(m, "dd0", j, k), a))
    if joint(m, j)["kind"] == "prismatic":
        found += _parent_cross_axis(m, j, a, k)
    return found


# ------------------------------------------------------------------ constraint frames

def ek_terms(m, f, ac, k=None) -> list:
    """^0E_k = ^0E_b ^bE_k."""
    a, c = ac
    Eb, R = _body(m, "E0", body_of(m, f), k), frame(m, f)["R"]
    return T.terms(*(T.term(float(R[b - 1, c - 1]), Eb[a, b]) for b in AX
                     if (a, b) in Eb and R[b - 1, c - 1]))


def r0_terms(m, f, a, k=None) -> list:
    return _rotate(_body(m, "E0", body_of(m, f), k), _vec(frame(m, f)["p"]), a)


def x0_terms(m, f, a, k=None) -> list:
    return _plus(_entry(_body(m, "p0", body_of(m, f), k), a), _entry(_v(m, "r0", f, k), a))


def lever_terms(m, fj, a, k=None) -> list:
    """x0_f - p0_j = lever of the child c of j towards b, plus d0_c; r0_f for j = b."""
    f, j = fj
    path = list(m.A[body_of(m, f)])
    if j == path[0]:
        return _entry(_v(m, "r0", f, k), a)
    c = path[path.index(j) - 1]
    return _plus(_entry(_v(m, "lever", (f, c), k), a), _entry(_v(m, "d0", c, k), a))


def wr0_terms(m, f, a, k=None) -> list:
    return T.cross(_body(m, "w0", body_of(m, f), k), _v(m, "r0", f, k), a)


def vel0_terms(m, f, a, k=None) -> list:
    return _plus(_entry(_body(m, "pd0", body_of(m, f), k), a), _entry(_v(m, "wr0", f, k), a))


def acc0_terms(m, f, a, k=None) -> list:
    """p-ddot_b + w-dot_b x r0 + w_b x (w_b x r0)."""
    b = body_of(m, f)
    return _plus(_entry(_body(m, "pdd0", b, k), a),
                 T.cross(_body(m, "wd0", b, k), _v(m, "r0", f, k), a),
                 T.cross(_body(m, "w0", b, k), _v(m, "wr0", f, k), a))


def rhat_terms(m, e, c, k=None) -> list:
    """(^0E_k R_R, ^0E_k R_P) of a body-fixed entry: its row vector in world coordinates."""
    sel = selection(m, e)
    part = {a: sel[a + (3 if c > 3 else 0)] for a in AX if a + (3 if c > 3 else 0) in sel}
    return _rotate(_v(m, "Ek", m.CON_FRAME[e], k), part, c - 3 if c > 3 else c)


def _sel(m, e, k) -> tuple[dict, dict]:
    """(angular, linear) parts of entry e's row vector in world-aligned coordinates."""
    if e in m.CON_LOCAL:
        R = _v(m, "Rhat", e, k)
    else:
        R = selection(m, e)
    return ({a: R[a] for a in AX if a in R}, {a: R[a + 3] for a in AX if a + 3 in R})


# ------------------------------------------------------------------ rows of J, phi, y

def j_terms(m, ir, j, k=None) -> list:
    """[J^i]_rj = sum_e R_e ^{k}X_b ^bX_j s_j (Alg. 3), zero unless j in A[b]."""
    found = []
    for e in m.CON_R[ir]:
        b, f = body_of(m, e), m.CON_FRAME[e]
        if j == 0 or j not in m.A[b]:
            continue
        ang, lin = _sel(m, e, k)
        z = _v(m, "z0", j, k)
        if joint(m, j)["kind"] == "prismatic":
            found += T.dot(lin, z)
            continue
        found += T.dot(ang, z)
        lever = _v(m, "lever", (f, j), k)
        for a, ca in lin.items():
            found += T.terms(*(T.term(1.0, ca, *t) for t in T.cross(z, lever, a)))
    return found


def phi_terms(m, i, r, k=None) -> list:
    """[phi^i]_r = sum_e R_e (w-dot_b, a_k) with a_k the origin acceleration in {k} or {k-bar}."""
    found = []
    for e in m.CON_R[i, r]:
        b, f = body_of(m, e), m.CON_FRAME[e]
        if b == 0:
            continue
        ang, lin = _sel(m, e, k)
        found += T.dot(ang, _body(m, "wd0", b, k)) + T.dot(lin, _v(m, "acc0", f, k))
        if e in m.CON_LOCAL:
            w, vel = _body(m, "w0", b, k), _v(m, "vel0", f, k)
            for a, ca in lin.items():
                found += T.terms(*(T.term(-1.0, ca, *t) for t in T.cross(w, vel, a)))
    return found


def euler(m, f, a, k=None):
    """Euler angle a of frame f (float if constant at build time, PATTERN in the pattern pass)."""
    E = _v(m, "Ek", f, k)
    g = {key: E.get(key, 0.0) for key in ((2, 3), (3, 3), (1, 3), (1, 2), (1, 1))}
    args = {1: (g[2, 3], g[3, 3]), 2: (g[1, 3],), 3: (g[1, 2], g[1, 1])}[a]
    if all(isinstance(x, float) for x in args):  # a constant frame: exact, also at +-pi
        return math.atan2(-args[0], args[1]) if a != 2 else math.asin(args[0])
    if k is None:
        return T.PATTERN
    return asin(args[0]) if a == 2 else atan2(-args[0], args[1])


def _eul_needed(m) -> list:
    return sorted({(m.CON_FRAME[e], a) for (i, r) in m.CON_MROWS for e in m.CON_R[i, r]
                   for a in selection(m, e) if a <= 3
                   and not isinstance(euler(m, m.CON_FRAME[e], a), float)})


def y_terms(m, i, r, k=None) -> list:
    """[y^i]_r = sum_e R_e (Euler angles, origin) of the entry's frame (Alg. 3)."""
    found = []
    for e in m.CON_R[i, r]:
        f, sel = m.CON_FRAME[e], selection(m, e)
        x = _v(m, "x0", f, k)
        for c, rc in sel.items():
            if c > 3:
                found += T.times(_entry(x, c - 3), rc)
            else:
                ang = euler(m, f, c)
                found += T.terms(T.term(rc, ang if isinstance(ang, float) or k is None
                                        else m.eul[f, c, k]))
    return found


def jac_view(m, i, r, k=None) -> dict:
    """Row r of J^i as a view j -> float | component."""
    return _v(m, "J", (i, r), k)


def yd_terms(m, i, r, k=None) -> list:
    """[J^i q-dot]_r."""
    return T.terms(*(T.term(1.0, Jj, _var(m, "v", j, k))
                     for j, Jj in jac_view(m, i, r, k).items()))


TERMS = {
    "E0": e0_terms, "d0": d0_terms, "p0": p0_terms, "z0": z0_terms, "w0": w0_terms,
    "dd0": dd0_terms, "pd0": pd0_terms, "wd0": wd0_terms, "pdd0": pdd0_terms,
    "Ek": ek_terms, "r0": r0_terms, "x0": x0_terms, "lever": lever_terms, "wr0": wr0_terms,
    "vel0": vel0_terms, "acc0": acc0_terms, "Rhat": rhat_terms, "J": j_terms,
}


def _phase_grid(m, owner):
    return [k for k in m.GRID[owner[0]] if k in m.DYN_GRID]


def _row_expression(m, name: str, terms_of) -> None:
    """Expression <name>[i, r, k] on the rows of CON_MGRID that are not identically zero."""
    def rows(m):
        nonzero = {(i, r) for (i, r) in m.CON_MROWS if T.not_zero(terms_of(m, i, r, None))}
        return [(i, r, k) for (i, r, k) in m.CON_MGRID if (i, r) in nonzero]

    idx = Set(dimen=3, ordered=True, initialize=rows)
    setattr(m, f"{name.upper()}_IDX", idx)
    setattr(m, name, Expression(idx, rule=lambda m, i, r, k: T.total(terms_of(m, i, r, k))))


def row_value(m, name: str, i, r, k):
    """Entry (i, r, k) of the row quantity ``name`` (y, yd or phi); 0.0 where it is zero."""
    comp = getattr(m, name)
    return comp[i, r, k] if (i, r, k) in comp else 0.0


def declare(m) -> None:
    """Declare Alg. 3 on every grid point (after constraints, spatial and state)."""
    m.TJA_B = Set(ordered=True, initialize=lambda m: sorted(
        {j for i in m.PHASES for j in m.A_con[i] if j != 0}))
    for name in ("E0", "d0", "p0", "z0", "w0", "dd0", "pd0", "wd0", "pdd0"):
        T.declare_quantity(m, name, "TJA_B", MAT if name == "E0" else AX, TERMS[name])
    m.FRAME_PATH = Set(dimen=2, ordered=True, initialize=lambda m: [
        (f, j) for f in m.CON_FRAMES for j in m.A[body_of(m, f)] if j != 0])
    for name in ("Ek", "r0", "x0", "wr0", "vel0", "acc0"):
        T.declare_quantity(m, name, "CON_FRAMES", MAT if name == "Ek" else AX, TERMS[name])
    T.declare_quantity(m, "lever", "FRAME_PATH", AX, TERMS["lever"], owner_dim=2)
    T.declare_quantity(m, "Rhat", "CON_LOCAL", tuple(range(1, 7)), TERMS["Rhat"])
    m.EUL_IDX = Set(dimen=2, ordered=True, initialize=_eul_needed)
    m.eul = Expression(m.EUL_IDX, m.DYN_GRID, rule=lambda m, f, a, k: euler(m, f, a, k))
    m.CON_JROWS = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, r) for i in m.PHASES for r in m.CON_J[i]])
    T.declare_quantity(m, "J", "CON_JROWS", lambda m: tuple(m.Q), TERMS["J"],
                       grid_of=_phase_grid, owner_dim=2)
    _row_expression(m, "phi", phi_terms)
    _row_expression(m, "y", y_terms)
    _row_expression(m, "yd", yd_terms)
