"""Bezier curves in matrix form (paper Sec. VIII, Eqs. bern, bezmat, bezd).

An n-th order curve b(tau) = sum_i C(n, i) tau^i (1 - tau)^(n - i) P_i (Eq. bern) is written
b(tau) = tau^T B P with tau = [1, tau, ..., tau^n] and
[B]_rc = C(n, c) C(n - c, r - c) (-1)^(r - c) for c <= r, else 0 (Eq. bezmat); the product of
binomials equals n^(r falling) / (c! (r - c)!). Its d-th derivative is (Eq. bezd)
    d^d b / dtau^d = sum_{r=d}^{n} sum_{c=0}^{r} r^(d falling) tau^(r - d) B_rc P_c,
built only from the nonzero terms (``bezier_terms``).

Reads (data): BEZ_LBLS; bez[l, col], col in BEZ_COLS = DER, CP_ROW, CP_COL;
    BEZ_SUBGRID[l] (sub-grid labels); bez_subgrid[l, s, col], col in BEG, END (integer grid
    labels); bez_ctls_seed[l, s, r, c], bez_tau_seed[l, s, k] (default 0).
Provides:
    BEZ_SUB                 pairs (l, s), s in BEZ_SUBGRID[l]
    BEZ_GRID                integer grid labels BEG..END of every sub-grid (contributes to GRID[0])
Provides (``declare``, after the grid):
    BEZ_CTL_IDX             (l, s, r, c): row r in 0..CP_ROW-1, control point c in 0..CP_COL-1
    bez_ctls[l, s, r, c]    control points (free)
    BEZ_TAU_IDX             (l, s, k): every grid point k in [BEG, END] of sub-grid s
    bez_tau[l, s, k]        curve parameter in [0, 1]
    BEZ_Y_IDX               (l, s, r, d, k), d in 0..min(DER, degree)
    bez_y[l, s, r, d, k]    d-th derivative w.r.t. tau of row r of curve (l, s) at bez_tau[l, s, k]
Structural zeros: terms with B_rc = 0 or r < d never enter bez_y; derivatives above the
degree are zero and have no entry (``bez_value`` returns 0 for them).
Index convention follows the AMPL data (five-link-tropic.dat: ``var bez_ctls := [1,1,*,:]``):
rows and control points count from 0, each sub-grid has its own control points and tau.
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import Sequence

from pyomo.environ import Any, Expression, NonNegativeIntegers, Param, Reals, Set

from pyamplify.errors import DataError
from pyamplify.state import seeded_var

BEZ_COLS = ("DER", "CP_ROW", "CP_COL")
BEZ_SUBGRID_COLS = ("BEG", "END")


def falling(r: int, d: int) -> int:
    """Falling factorial r^(d falling) = r (r - 1) ... (r - d + 1); 1 for d = 0."""
    out = 1
    for j in range(d):
        out *= r - j
    return out


@lru_cache(maxsize=None)
def _matrix(n: int) -> tuple[tuple[int, ...], ...]:
    return tuple(tuple(math.comb(n, c) * math.comb(n - c, r - c) * (-1) ** (r - c) if c <= r
                       else 0 for c in range(n + 1)) for r in range(n + 1))


def bezier_matrix(n: int) -> list[list[float]]:
    """Dense (n + 1) x (n + 1) Bezier matrix B of Eq. bezmat (exact integers as floats)."""
    if n < 0:
        raise ValueError(f"Bezier order must be >= 0, got {n}")
    return [[float(x) for x in row] for row in _matrix(n)]


@lru_cache(maxsize=None)
def _terms(n: int, d: int) -> tuple[tuple[int, int, float], ...]:
    B = _matrix(n)
    return tuple((r, c, float(falling(r, d) * B[r][c]))
                 for r in range(d, n + 1) for c in range(r + 1) if B[r][c] != 0)


def bezier_terms(n: int, d: int) -> list[tuple[int, int, float]]:
    """Nonzero terms (r, c, r^(d falling) B_rc) of Eq. bezd; empty when d > n."""
    if n < 0 or d < 0:
        raise ValueError(f"need n >= 0 and d >= 0, got n={n}, d={d}")
    return list(_terms(n, d))


def bezier_expr(P: Sequence, tau, d: int = 0):
    """d-th derivative w.r.t. tau of the curve with control points P (len n + 1) at tau.

    Works for floats and Pyomo expressions: sum of coef * tau**(r - d) * P[c] over
    ``bezier_terms``; tau**0 is omitted and tau**1 written as tau. Returns 0.0 when d > n.
    """
    n = len(P) - 1
    out = 0.0
    first = True
    for r, c, coef in bezier_terms(n, d):
        p = r - d
        term = P[c] if p == 0 else (P[c] * tau if p == 1 else P[c] * tau ** p)
        term = term if coef == 1.0 else coef * term
        out = term if first else out + term
        first = False
    return out


# ------------------------------------------------------------------ Pyomo components

def _sub_range(m, l, s) -> range:
    beg, end = m.bez_subgrid[l, s, "BEG"], m.bez_subgrid[l, s, "END"]
    if beg != int(beg) or end != int(end) or end < beg:
        raise DataError(f"bez_subgrid[{l}, {s}] = ({beg}, {end})", field="bez_subgrid",
                        fix="BEG and END must be integer grid labels with BEG <= END")
    return range(int(beg), int(end) + 1)


def _ncp(m, l) -> int:
    n = int(m.bez[l, "CP_COL"])
    if n < 1:
        raise DataError(f"bez[{l}, CP_COL] = {n}", field="bez",
                        fix="CP_COL is the number of control points (degree + 1), at least 1")
    return n


def _sub_points(m, l, s) -> list:
    span = _sub_range(m, l, s)
    return [k for k in m.GRID0 if span.start <= k <= span.stop - 1]


def declare_grid(m) -> None:
    """Declare the Bezier data and the integer grid points the curves need."""
    m.BEZ_LBLS = Set(within=Any, ordered=True)
    m.BEZ_COLS = Set(initialize=BEZ_COLS, ordered=True)
    m.bez = Param(m.BEZ_LBLS, m.BEZ_COLS, within=NonNegativeIntegers)
    m.BEZ_SUBGRID = Set(m.BEZ_LBLS, within=Any, ordered=True)
    m.BEZ_SUB = Set(dimen=2, ordered=True, initialize=lambda m: [
        (l, s) for l in m.BEZ_LBLS for s in m.BEZ_SUBGRID[l]])
    m.BEZ_SUBGRID_COLS = Set(initialize=BEZ_SUBGRID_COLS, ordered=True)
    m.bez_subgrid = Param(m.BEZ_SUB, m.BEZ_SUBGRID_COLS, within=Reals)
    m.BEZ_GRID = Set(within=Reals, ordered=True, initialize=lambda m: sorted(
        {k for (l, s) in m.BEZ_SUB for k in _sub_range(m, l, s)}))


def declare(m) -> None:
    """Declare the control points, curve parameters and curve expressions on GRID[0]."""
    m.BEZ_CTL_IDX = Set(dimen=4, ordered=True, initialize=lambda m: [
        (l, s, r, c) for (l, s) in m.BEZ_SUB for r in range(int(m.bez[l, "CP_ROW"]))
        for c in range(_ncp(m, l))])
    seeded_var(m, "bez_ctls", m.BEZ_CTL_IDX)

    m.BEZ_TAU_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (l, s, k) for (l, s) in m.BEZ_SUB for k in _sub_points(m, l, s)])
    seeded_var(m, "bez_tau", m.BEZ_TAU_IDX, bounds=(0, 1))

    m.BEZ_Y_IDX = Set(dimen=5, ordered=True, initialize=lambda m: [
        (l, s, r, d, k) for (l, s) in m.BEZ_SUB for r in range(int(m.bez[l, "CP_ROW"]))
        for d in range(min(int(m.bez[l, "DER"]), _ncp(m, l) - 1) + 1)
        for k in _sub_points(m, l, s)])
    m.bez_y = Expression(m.BEZ_Y_IDX, rule=_bez_y)


def _bez_y(m, l, s, r, d, k):
    P = [m.bez_ctls[l, s, r, c] for c in range(_ncp(m, l))]
    return bezier_expr(P, m.bez_tau[l, s, k], d)


def bez_value(m, l, s, r: int, d: int, k):
    """bez_y[l, s, r, d, k], or 0.0 when d exceeds the curve's degree (structural zero)."""
    if d > int(m.bez[l, "DER"]):
        raise DataError(f"curve {l} provides derivatives up to {int(m.bez[l, 'DER'])}, not {d}",
                        field="bez.DER", fix=f"set bez[{l}, DER] to at least {d}")
    return m.bez_y[l, s, r, d, k] if d < _ncp(m, l) else 0.0
