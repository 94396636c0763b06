"""Spatial quantities (paper Sec. IV, Eqs. X, Ep, spatI): transforms, motion subspaces, inertias.

Conventions (Featherstone): spatial vectors are (angular x, y, z, linear x, y, z), indices
1..6 (SPAT_M). Body i's frame = parent frame o exp(xi_F theta_F) o exp(S_i q_i); the
motion transform from parent to child coordinates for a child pose (R, r) in the parent is
X = [E, 0; -E r x, E] with E = R^T (Eq. X). COM and constraint frames use the same twist
encoding (axis-angle data of Eq. Ep).

Reads: robot[i, col] (tree), q (state), DYN_GRID (grid), spat_ag (data).
Provides:
    SPAT_M                  1..6
    REVOLUTE, PRISMATIC     joint kinds, decided from the S_* columns at build time
    spat_s[i, r]            motion subspace s_i, nonzero entries only (S_IDX)
    spat_I[i, r, c]         spatial inertia of body i in its own frame (I_IDX, nonzeros)
    cq[i, k], sq[i, k]      cos q_i, sin q_i (revolute joints)
    X_up[i, r, c, k]        ^iX_{P(i)}(q_i) = sum_f coef_f f(q_i), f in {1, cos, sin, q}
                            (X_UP_IDX: structurally nonzero entries only)
    CRM, CRF                term tables of the motion and force cross products (Sec. IV-B)
    spat_ag[r]              spatial acceleration imposed on the base (gravity upwards)
Structural zeros: entries whose coefficients are all zero never enter an index set.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from pyomo.environ import Expression, Param, Reals, Set, cos, sin

from pyamplify.errors import DataError
from pyamplify.tree import ROBOT_COLS

ZERO_TOL = 1e-14  # coefficients below this (relative to 1) are structural zeros
SPAT = tuple(range(1, 7))


def skew(w: np.ndarray) -> np.ndarray:
    """3x3 matrix of the cross product w x (Eq. cross)."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def twist_pose(xi: np.ndarray, theta: float) -> tuple[np.ndarray, np.ndarray]:
    """Pose (R, p) of a frame displaced by the twist xi*theta from its reference frame.

    xi = (omega, nu) with |omega| = 1 or omega = 0; R = exp(omega x theta) and
    p = (I theta + (1 - cos) omega x + (theta - sin) omega x omega x) nu (metres).
    """
    w, nu = np.asarray(xi[:3], float), np.asarray(xi[3:], float)
    W = skew(w)
    R = np.eye(3) + np.sin(theta) * W + (1 - np.cos(theta)) * W @ W
    G = np.eye(3) * theta + (1 - np.cos(theta)) * W + (theta - np.sin(theta)) * W @ W
    return R, G @ nu


def plucker(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Motion transform from reference-frame to displaced-frame coordinates (Eq. X)."""
    E = R.T
    X = np.zeros((6, 6))
    X[:3, :3] = E
    X[3:, 3:] = E
    X[3:, :3] = -E @ skew(p)
    return X


def _clean(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a[np.abs(a) < ZERO_TOL] = 0.0
    return a


def _row(m, i) -> tuple[float, ...]:
    """Robot-table row of body i as floats (read once per instance)."""
    rows = m.__dict__.setdefault("_robot_rows", {})
    if i not in rows:
        rows[i] = tuple(float(m.robot[i, c]) for c in m.ROBOT_COLS)
    return rows[i]


def _col(row: tuple[float, ...], names: str) -> np.ndarray:
    return np.array([row[ROBOT_COLS.index(n)] for n in names.split()])


def _unit(row, i: int, names: str, what: str) -> np.ndarray:
    v = _col(row, names)
    n = np.linalg.norm(v)
    if n != 0 and abs(n - 1) > 1e-9:
        raise DataError(f"body {i}: the {what} axis ({names}) has norm {n:.6g}, not 1",
                        field="robot", fix="normalise the axis and put the magnitude in *_TH")
    return v


def pose_transform(row, i: int, prefix: str) -> np.ndarray:
    """Constant Plucker transform encoded by the columns <prefix>_R*, <prefix>_P*, <prefix>_TH."""
    w = _unit(row, i, f"{prefix}_RX {prefix}_RY {prefix}_RZ", f"{prefix} rotation")
    nu = _col(row, f"{prefix}_PX {prefix}_PY {prefix}_PZ")
    theta = _col(row, f"{prefix}_TH")[0]
    return plucker(*twist_pose(np.concatenate([w, nu]), theta))


def joint_kind(row, i: int) -> str:
    """'revolute' (S = (w, 0)) or 'prismatic' (S = (0, nu)); anything else is rejected."""
    w = _unit(row, i, "S_RX S_RY S_RZ", "joint rotation")
    nu = _col(row, "S_PX S_PY S_PZ")
    if np.any(w) and not np.any(nu):
        return "revolute"
    if np.any(nu) and not np.any(w):
        _unit(row, i, "S_PX S_PY S_PZ", "joint translation")
        return "prismatic"
    raise DataError(f"body {i}: joint axis S = {np.concatenate([w, nu]).tolist()} is neither "
                    "a rotation through the joint origin nor a translation", field="robot.S_*",
                    fix="move the axis offset into the F_* fixed transform")


def _blockdiag(a: np.ndarray) -> np.ndarray:
    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = a
    return out


def _cross3(out: int, a0: int, b0: int) -> list[tuple[float, int, int]]:
    # (a x b)[out] = a[out+1] b[out+2] - a[out+2] b[out+1], 0-based within a 3-block
    o1, o2 = (out + 1) % 3, (out + 2) % 3
    return [(1.0, a0 + o1 + 1, b0 + o2 + 1), (-1.0, a0 + o2 + 1, b0 + o1 + 1)]


# v x m = [w x m_w; w x m_v + v x m_w]  and  v x* f = [w x f_w + v x f_v; w x f_v]
CRM = {r: (_cross3(r - 1, 0, 0) if r <= 3 else _cross3(r - 4, 0, 3) + _cross3(r - 4, 3, 0))
       for r in SPAT}
CRF = {r: (_cross3(r - 1, 0, 0) + _cross3(r - 1, 3, 3) if r <= 3 else _cross3(r - 4, 0, 3))
       for r in SPAT}


def bilinear(table: dict, r: int, x: dict, y: dict) -> list[tuple[float, object, object]]:
    """Terms (sign, x_a, y_b) of row r of a cross product, skipping structural zeros."""
    return [(sg, x[a], y[b]) for sg, a, b in table[r] if a in x and b in y]


@lru_cache(maxsize=4096)
def link_constants(row: tuple[float, ...], i: int) -> dict:
    """Build-time constants of body i: s, spatial inertia and the X_up coefficient matrices."""
    kind = joint_kind(row, i)
    s = np.concatenate([_col(row, "S_RX S_RY S_RZ"), _col(row, "S_PX S_PY S_PZ")])
    XF = pose_transform(row, i, "F")
    if kind == "revolute":  # E(q) = (1 + W^2) - cos(q) W^2 - sin(q) W, Eq. Ep with nu = 0
        W = skew(s[:3])
        XJ = {"1": _blockdiag(np.eye(3) + W @ W), "cos": _blockdiag(-W @ W),
              "sin": _blockdiag(-W)}
    else:
        low = np.zeros((6, 6))
        low[3:, :3] = -skew(s[3:])
        XJ = {"1": np.eye(6), "q": low}
    coef = {f: _clean(XJ[f] @ XF) for f in XJ}
    s, inertia = _clean(s), _clean(_body_inertia(row, i))
    return {"kind": kind, "s": s, "I": inertia, "X": coef,
            "s_nz": {r: float(v) for r, v in enumerate(s, start=1) if v},
            "I_nz": {rc: float(inertia[rc[0] - 1, rc[1] - 1]) for rc in _nz2(inertia)}}


def _body_inertia(row, i: int) -> np.ndarray:
    """Spatial inertia in the body frame: X_M^T blockdiag(I_c, m 1) X_M (Sec. IV-C)."""
    mass = _col(row, "MASS")[0]
    ixx, iyy, izz, ixy, ixz, iyz = _col(row, "IXX IYY IZZ IXY IXZ IYZ")
    Ic = np.zeros((6, 6))
    Ic[:3, :3] = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
    Ic[3:, 3:] = mass * np.eye(3)
    XM = pose_transform(row, i, "M")
    return XM.T @ Ic @ XM


def link(m, i) -> dict:
    """Constants of body i of instance m (cached on the row values)."""
    return link_constants(_row(m, i), i)


def _nz2(a: np.ndarray) -> list[tuple[int, int]]:
    return [(r + 1, c + 1) for r in range(6) for c in range(6) if a[r, c] != 0]


def _x_pattern(m, i) -> list[tuple[int, int]]:
    coef = link(m, i)["X"]
    return sorted(set().union(*(_nz2(c) for c in coef.values())))


def _x_up(m, i, r, c, k):
    coef = link(m, i)["X"]
    basis = {"1": 1.0, "q": m.q[i, k]}
    if link(m, i)["kind"] == "revolute":
        basis.update({"cos": m.cq[i, k], "sin": m.sq[i, k]})
    return sum(float(coef[f][r - 1, c - 1]) * basis[f] for f in coef if coef[f][r - 1, c - 1])


def declare(m) -> None:
    """Declare the spatial quantities of every link at every grid point."""
    m.SPAT_M = Set(initialize=SPAT, ordered=True)
    m.spat_ag = Param(m.SPAT_M, within=Reals, default=0)
    m.REVOLUTE = Set(within=m.L1, initialize=lambda m: [
        i for i in m.L1 if link(m, i)["kind"] == "revolute"])
    m.PRISMATIC = Set(within=m.L1, initialize=lambda m: [
        i for i in m.L1 if link(m, i)["kind"] == "prismatic"])
    m.S_IDX = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, r) for i in m.L1 for r in SPAT if link(m, i)["s"][r - 1]])
    m.spat_s = Param(m.S_IDX, initialize=lambda m, i, r: float(link(m, i)["s"][r - 1]))
    m.I_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i, r, c) for i in m.L1 for (r, c) in _nz2(link(m, i)["I"])])
    m.spat_I = Param(m.I_IDX, initialize=lambda m, i, r, c: float(link(m, i)["I"][r - 1, c - 1]))
    m.X_UP_NZ = Set(m.L1, dimen=2, ordered=True, initialize=_x_pattern)
    m.X_UP_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i, r, c) for i in m.L1 for (r, c) in m.X_UP_NZ[i]])
    m.cq = Expression(m.REVOLUTE, m.DYN_GRID, rule=lambda m, i, k: cos(m.q[i, k]))
    m.sq = Expression(m.REVOLUTE, m.DYN_GRID, rule=lambda m, i, k: sin(m.q[i, k]))
    m.X_up = Expression(m.X_UP_IDX, m.DYN_GRID, rule=_x_up)


def s_of(m, i) -> dict[int, float]:
    """Nonzero entries r -> s_i[r] of the motion subspace of joint i (do not modify)."""
    return link(m, i)["s_nz"]


def I_of(m, i) -> dict[tuple[int, int], float]:
    """Nonzero entries (r, c) -> I_i[r, c] of body i's spatial inertia, body frame (do not
    modify)."""
    return link(m, i)["I_nz"]
