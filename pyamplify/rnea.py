"""Recursive Newton-Euler algorithm (paper Alg. 2): bias forces b(q, q-dot).

Reads: L0, L1, Lm1, P, C (tree); X_up, X_UP_NZ, spat_s, spat_I, spat_ag, CRM, CRF (spatial);
       v (state, joint rates) on GRID[0].
Provides (body-frame spatial vectors, rows 1..6 = angular xyz, linear xyz):
    spat_v[i, r, k]     link velocity v_i (rad/s, m/s)            V_NZ[i] nonzero rows
    spat_a[i, r, k]     link bias acceleration a_i with q-ddot = 0, a_0 = spat_ag   A_NZ[i]
    spat_h[i, r, k]     link momentum I_i v_i                      H_NZ[i]
    spat_f[i, r, k]     net force f_i transmitted by joint i (N m, N)   F_NZ[i]
    b[j, k]             generalized bias force s_j^T f_j (gravity, Coriolis, centrifugal)
"""
from __future__ import annotations

from pyomo.environ import Expression, Set

from pyamplify import _terms as T
from pyamplify.spatial import CRF, CRM, SPAT, I_of, bilinear, s_of


def _views(m, k=None):
    """Accessor of the views of m's spatial quantities at grid point k (patterns if k is None)."""
    return lambda name, nz_name, j: T.component_view(m, name, nz_name, j, k)


def _qd(m, i, k):
    return T.PATTERN if k is None else m.v[i, k]


def _parent_a(m, i, comp):
    p = m.P[i]
    if p == 0:
        return {r: float(m.spat_ag[r]) for r in SPAT if m.spat_ag[r]}
    return comp("spat_a", "A_NZ", p)


def v_terms(m, i, r, k=None) -> list:
    """Row r of v_i = X_up v_P(i) + s_i q-dot_i."""
    comp = _views(m, k)
    X, s = comp("X_up", "X_UP_NZ", i), s_of(m, i)
    vp = comp("spat_v", "V_NZ", m.P[i]) if m.P[i] else {}
    terms = [(1.0, X[r, c], vp[c]) for c in SPAT if (r, c) in X and c in vp]
    return terms + ([(s[r], _qd(m, i, k))] if r in s else [])


def a_terms(m, i, r, k=None) -> list:
    """Row r of a_i = X_up a_P(i) + v_i x s_i q-dot_i (bias acceleration)."""
    comp = _views(m, k)
    X, ap, vi = comp("X_up", "X_UP_NZ", i), _parent_a(m, i, comp), comp("spat_v", "V_NZ", i)
    terms = [(ap[c], X[r, c]) if isinstance(ap[c], float) else (1.0, X[r, c], ap[c])
             for c in SPAT if (r, c) in X and c in ap]
    return terms + [(sg * sb, va, _qd(m, i, k)) for sg, va, sb in bilinear(CRM, r, vi, s_of(m, i))]


def h_terms(m, i, r, k=None) -> list:
    """Row r of the momentum h_i = I_i v_i."""
    vi, I = _views(m, k)("spat_v", "V_NZ", i), I_of(m, i)
    return [(I[r, c], vi[c]) for c in SPAT if (r, c) in I and c in vi]


def f_terms(m, i, r, k=None) -> list:
    """Row r of f_i = I_i a_i + v_i x* h_i + sum_c X_up_c^T f_c."""
    comp = _views(m, k)
    I, ai = I_of(m, i), comp("spat_a", "A_NZ", i)
    terms = [(I[r, c], ai[c]) for c in SPAT if (r, c) in I and c in ai]
    terms += bilinear(CRF, r, comp("spat_v", "V_NZ", i), comp("spat_h", "H_NZ", i))
    for c in m.C[i]:
        Xc, fc = comp("X_up", "X_UP_NZ", c), comp("spat_f", "F_NZ", c)
        terms += [(1.0, Xc[r2, r], fc[r2]) for r2 in SPAT if (r2, r) in Xc and r2 in fc]
    return terms


def b_terms(m, j, k=None) -> list:
    """b_j = s_j^T f_j."""
    f = _views(m, k)("spat_f", "F_NZ", j)
    return [(sv, f[r]) for r, sv in s_of(m, j).items() if r in f]


def declare_vector(m, name: str, nz_name: str, links: str, terms_of) -> None:
    """Pattern set <nz_name>[i], flat index <NAME>_IDX and Expression <name>[i, r, k].

    ``links`` names the ordered link set whose order the recursion needs (L0 or Lm1).
    """
    setattr(m, nz_name, Set(getattr(m, links), ordered=True, initialize=lambda m, i: (
        [] if i == 0 else T.nonzero(SPAT, lambda r: terms_of(m, i, r)))))
    idx = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, r) for i in getattr(m, links) if i != 0 for r in getattr(m, nz_name)[i]])
    setattr(m, f"{name.upper()}_IDX", idx)
    setattr(m, name, Expression(idx, m.GRID0,
                                rule=lambda m, i, r, k: T.total(terms_of(m, i, r, k))))


def declare(m) -> None:
    """Declare Algorithm 2 as recursive Expressions over GRID[0]."""
    declare_vector(m, "spat_v", "V_NZ", "L0", v_terms)
    declare_vector(m, "spat_a", "A_NZ", "L0", a_terms)
    declare_vector(m, "spat_h", "H_NZ", "L0", h_terms)
    declare_vector(m, "spat_f", "F_NZ", "Lm1", f_terms)
    m.B_IDX = Set(within=m.Q, ordered=True, initialize=lambda m: [
        j for j in m.Q if b_terms(m, j)])
    m.b = Expression(m.B_IDX, m.GRID0, rule=lambda m, j, k: T.total(b_terms(m, j, k)))
