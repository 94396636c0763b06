"""Composite rigid body algorithm (paper Alg. 1): the joint-space mass matrix M(q).

Reads: L1, Lm1, P, C, A (tree); X_up, X_UP_NZ, spat_s, spat_I (spatial) on DYN_GRID.
Provides:
    IC[i, r, c, k]      composite inertia of the subtree at i, body-i frame, upper triangle
                        r <= c only (IC_NZ[i]); kg, kg m, kg m^2
    CRB_f[i, j, r, k]   ^j f_i: force of unit motion of joint i, in frame j, j in A_i
    M[i, j, k]          mass matrix, lower triangle j in A_i only (M_IDX); M_ij for
                        j in S_i is M_ji, every other entry is a structural zero
Use ``M_entry(m, i, j, k)`` for any (i, j).
"""
from __future__ import annotations

from pyomo.environ import Expression, Set

from pyamplify import _terms as T
from pyamplify.spatial import SPAT, I_of, s_of

_UPPER = [(r, c) for r in SPAT for c in SPAT if r <= c]


def _ic(m, i, k):
    return T.component_view(m, "IC", "IC_NZ", i, k, symmetric=True)


def _x(m, i, k):
    return T.component_view(m, "X_up", "X_UP_NZ", i, k)


def _f(m, i, j, k):
    return T.component_view(m, "CRB_f", "CRBF_NZ", (i, j), k)


def ic_terms(m, i, rc, k=None) -> list:
    """IC_i[r, c] = I_i[r, c] + sum over children of (X_up_c^T IC_c X_up_c)[r, c]."""
    r, c = rc
    I = I_of(m, i)
    terms = [(I[r, c],)] if (r, c) in I else []
    for ch in m.C[i]:
        X, IC = _x(m, ch, k), _ic(m, ch, k)
        terms += [(1.0, X[a, r], IC[a, b], X[b, c]) for a in SPAT if (a, r) in X
                  for b in SPAT if (a, b) in IC and (b, c) in X]
    return terms


def crbf_terms(m, i, j, r, k=None) -> list:
    """^j f_i[r]: IC_i s_i for j = i, else X_up_c^T ^c f_i with c the child of j towards i."""
    if i == j:
        IC = _ic(m, i, k)
        return [(sv, IC[r, c]) for c, sv in s_of(m, i).items() if (r, c) in IC]
    c = m.A[i].prev(j)
    X = _x(m, c, k)
    f = _f(m, i, c, k)
    return [(1.0, X[r2, r], f[r2]) for r2 in SPAT if (r2, r) in X and r2 in f]


def m_terms(m, i, j, k=None) -> list:
    """M_ij = s_j^T ^j f_i for j in A_i."""
    f = _f(m, i, j, k)
    return [(sv, f[r]) for r, sv in s_of(m, j).items() if r in f]


def _pairs(m):
    return [(i, j) for i in m.L1 for j in m.A[i] if j != 0]


def declare(m) -> None:
    """Declare Algorithm 1 as recursive Expressions over DYN_GRID."""
    m.IC_NZ = Set(m.Lm1, dimen=2, ordered=True, initialize=lambda m, i: (
        [] if i == 0 else T.nonzero(_UPPER, lambda rc: ic_terms(m, i, rc))))
    m.IC_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i,) + rc for i in m.Lm1 if i != 0 for rc in m.IC_NZ[i]])
    m.IC = Expression(m.IC_IDX, m.DYN_GRID,
                      rule=lambda m, i, r, c, k: T.total(ic_terms(m, i, (r, c), k)))
    m.CRBF_PAIRS = Set(dimen=2, ordered=True, initialize=_pairs)
    m.CRBF_NZ = Set(m.CRBF_PAIRS, ordered=True, initialize=lambda m, i, j: T.nonzero(
        SPAT, lambda r: crbf_terms(m, i, j, r)))
    m.CRBF_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i, j, r) for (i, j) in m.CRBF_PAIRS for r in m.CRBF_NZ[i, j]])
    m.CRB_f = Expression(m.CRBF_IDX, m.DYN_GRID,
                         rule=lambda m, i, j, r, k: T.total(crbf_terms(m, i, j, r, k)))
    m.M_IDX = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, j) for (i, j) in m.CRBF_PAIRS if m_terms(m, i, j)])
    m.M = Expression(m.M_IDX, m.DYN_GRID, rule=lambda m, i, j, k: T.total(m_terms(m, i, j, k)))


def M_entry(m, i: int, j: int, k):
    """M_ij at grid point k, or None where it is a structural zero."""
    key = (i, j) if i >= j else (j, i)
    return m.M[key + (k,)] if key in m.M_IDX else None
