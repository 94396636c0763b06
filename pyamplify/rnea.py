"""Recursive Newton-Euler algorithm (paper Alg. 2): bias forces b(q, q-dot).

Reads: L0, L1, Lm1, P, C (tree); X_up, X_UP_NZ, spat_s, spat_I, spat_ag, CRM, CRF (spatial);
       v (state, joint rates) on DYN_GRID.
Provides (body-frame spatial vectors, rows 1..6 = angular xyz, linear xyz):
    spat_v[i, r, k]     link velocity v_i (rad/s, m/s)            V_NZ[i] nonzero rows
    spat_a[i, r, k]     link bias acceleration a_i with q-ddot = 0, a_0 = spat_ag   A_NZ[i]
    spat_h[i, r, k]     link momentum I_i v_i                      H_NZ[i]
    spat_f[i, r, k]     net force f_i transmitted by joint i (N m, N)   F_NZ[i]
    b[j, k]             generalized bias force s_j^T f_j (gravity, Coriolis, centrifugal)
    spat_aq, spat_fq    a_i and f_i with the accelerations a (q-ddot) included  AQ_NZ, FQ_NZ
    tau[j, k]           inverse dynamics s_j^T f_j = M(q) a + b(q, v) (TAU_IDX nonzeros)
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


# (acceleration, force) components and their patterns of the two runs of Alg. 2
BIAS = (("spat_a", "A_NZ"), ("spat_f", "F_NZ"))          # q-ddot = 0: b
INVERSE = (("spat_aq", "AQ_NZ"), ("spat_fq", "FQ_NZ"))   # q-ddot = a: tau = M a + b


def _parent_a(m, i, comp, acc):
    p = m.P[i]
    if p == 0:
        return {r: float(m.spat_ag[r]) for r in SPAT if m.spat_ag[r]}
    return comp(*acc, p)


def v_terms(m, i, r, k=None) -> list:
    """Row r of v_i = X_up v_P(i) + s_i q-dot_i."""
    comp = _views(m, k)
    X, s = comp("X_up", "X_UP_NZ", i), s_of(m, i)
    vp = comp("spat_v", "V_NZ", m.P[i]) if m.P[i] else {}
    terms = [(1.0, X[r, c], vp[c]) for c in SPAT if (r, c) in X and c in vp]
    return terms + ([(s[r], _qd(m, i, k))] if r in s else [])


def a_terms(m, i, r, k=None, acc=BIAS[0]) -> list:
    """Row r of a_i = X_up a_P(i) + v_i x s_i q-dot_i (bias acceleration)."""
    comp = _views(m, k)
    X, ap, vi = comp("X_up", "X_UP_NZ", i), _parent_a(m, i, comp, acc), comp("spat_v", "V_NZ", i)
    terms = [(ap[c], X[r, c]) if isinstance(ap[c], float) else (1.0, X[r, c], ap[c])
             for c in SPAT if (r, c) in X and c in ap]
    return terms + [(sg * sb, va, _qd(m, i, k)) for sg, va, sb in bilinear(CRM, r, vi, s_of(m, i))]


def aq_terms(m, i, r, k=None) -> list:
    """Row r of a_i = X_up a_P(i) + s_i q-ddot_i + v_i x s_i q-dot_i (with accelerations)."""
    s = s_of(m, i)
    own = [(s[r], T.PATTERN if k is None else m.a[i, k])] if r in s else []
    return a_terms(m, i, r, k, INVERSE[0]) + own


def h_terms(m, i, r, k=None) -> list:
    """Row r of the momentum h_i = I_i v_i."""
    vi, I = _views(m, k)("spat_v", "V_NZ", i), I_of(m, i)
    return [(I[r, c], vi[c]) for c in SPAT if (r, c) in I and c in vi]


def _force_terms(m, i, r, k, names) -> list:
    """Row r of f_i = I_i a_i + v_i x* h_i + sum_c X_up_c^T f_c."""
    (acc, acc_nz), (force, force_nz) = names
    comp = _views(m, k)
    I, ai = I_of(m, i), comp(acc, acc_nz, i)
    terms = [(I[r, c], ai[c]) for c in SPAT if (r, c) in I and c in ai]
    terms += bilinear(CRF, r, comp("spat_v", "V_NZ", i), comp("spat_h", "H_NZ", i))
    for c in m.C[i]:
        Xc, fc = comp("X_up", "X_UP_NZ", c), comp(force, force_nz, c)
        terms += [(1.0, Xc[r2, r], fc[r2]) for r2 in SPAT if (r2, r) in Xc and r2 in fc]
    return terms


def _joint_terms(m, j, k, names) -> list:
    """s_j^T f_j."""
    f = _views(m, k)(*names[1], j)
    return [(sv, f[r]) for r, sv in s_of(m, j).items() if r in f]


def f_terms(m, i, r, k=None) -> list:
    """Row r of the bias force f_i (q-ddot = 0)."""
    return _force_terms(m, i, r, k, BIAS)


def fq_terms(m, i, r, k=None) -> list:
    """Row r of f_i with the accelerations a included."""
    return _force_terms(m, i, r, k, INVERSE)


def b_terms(m, j, k=None) -> list:
    """b_j = s_j^T f_j (bias)."""
    return _joint_terms(m, j, k, BIAS)


def tau_terms(m, j, k=None) -> list:
    """tau_j = s_j^T f_j of the inverse dynamics (= M a + b)."""
    return _joint_terms(m, j, k, INVERSE)


def declare_vector(m, name: str, nz_name: str, links: str, terms_of) -> None:
    """Pattern set <nz_name>[i], flat index <NAME>_IDX and Expression <name>[i, r, k].

    ``links`` names the ordered link set whose order the recursion needs (L0 or Lm1).
    """
    setattr(m, nz_name, Set(getattr(m, links), ordered=True, initialize=lambda m, i: (
        [] if i == 0 else T.nonzero(SPAT, lambda r: terms_of(m, i, r)))))
    idx = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, r) for i in getattr(m, links) if i != 0 for r in getattr(m, nz_name)[i]])
    setattr(m, f"{name.upper()}_IDX", idx)
    setattr(m, name, Expression(idx, m.DYN_GRID,
                                rule=lambda m, i, r, k: T.total(terms_of(m, i, r, k))))


def declare(m) -> None:
    """Declare Algorithm 2 as recursive Expressions over DYN_GRID."""
    declare_vector(m, "spat_v", "V_NZ", "L0", v_terms)
    declare_vector(m, "spat_a", "A_NZ", "L0", a_terms)
    declare_vector(m, "spat_h", "H_NZ", "L0", h_terms)
    declare_vector(m, "spat_f", "F_NZ", "Lm1", f_terms)
    m.B_IDX = Set(within=m.Q, ordered=True, initialize=lambda m: [
        j for j in m.Q if b_terms(m, j)])
    m.b = Expression(m.B_IDX, m.DYN_GRID, rule=lambda m, j, k: T.total(b_terms(m, j, k)))
    declare_vector(m, "spat_aq", "AQ_NZ", "L0", aq_terms)
    declare_vector(m, "spat_fq", "FQ_NZ", "Lm1", fq_terms)
    m.TAU_IDX = Set(within=m.Q, ordered=True, initialize=lambda m: [
        j for j in m.Q if tau_terms(m, j)])
    m.tau = Expression(m.TAU_IDX, m.DYN_GRID, rule=lambda m, j, k: T.total(tau_terms(m, j, k)))
