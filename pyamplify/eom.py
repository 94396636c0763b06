"""Equations of motion, constraint families and impacts (paper Eqs. M, I, JpJvBv; catalog A.4-A.5).

Reads: PHASES, PHASE_GRID, PHASE_OF, PIM, t (grid); Q, q, v, a, u (state); M_entry (crba);
       b, B_IDX (rnea); CON_*, CON_MGRID, CON_FGRID (constraints); J, phi, y, yd (tja).
Provides:
    f[i, r, k]          constraint force of row r in CON_F[i] at k in GRID[i]
                        (N or N m; seed f_seed)
    JT_f[i, j, k]       sum_r J[i, r, j, k] f[i, r, k] (JTF_IDX: structurally nonzero only)
    EOM[i, k, j]        M(q) a + b(q, v) - u = J^T f on the phases' grid points (DYN_GRID); the
                        left side is tau(q, v, a) - u from Alg. 2 with accelerations
                        (EOM_FORM "rnea", the default: the same function, half the
                        expression graph) or sum_l M_jl a_l + b_j - u_j (EOM_FORM "crba")
    g_des, gd_des, gdd_des[i, r, k]   desired outputs of the motion rows (CON_MGRID; fixed
                        at their seed, default 0, unless a problem frees them)
    CONQ, CONV, CONA[i, r, k]   y = g_des, J v = gd_des, J a + phi = gdd_des
    PIM_POST[i]         post-impact labels k+ of phase i
    iota[i, r, k+]      impulse of row r in CON_F[i] (N s; seed iota_seed)
    epsilon[i, r, k+]   restitution coefficients of the motion rows (default 0, plastic)
    TPI[k-, k+]         t(k+) = t(k-)
    IME[k-, k+, j]      M(q(k-)) (v(k+) - v(k-)) = J(q(k+))^T iota
    POSTQ[k-, k+, j]    q(k+) = q(k-)
    POSTV[k-, k+, r]    J(q(k+)) v(k+) + epsilon J(q(k+)) v(k-) = 0, r in CON_M of k+'s phase
"""
from __future__ import annotations

from pyomo.environ import BuildAction, Constraint, Expression, Param, Reals, Set

from pyamplify import _terms as T
from pyamplify.crba import M_entry
from pyamplify.errors import DataError
from pyamplify.state import seeded_var
from pyamplify.tja import jac_view, row_value


def id_terms(m, j, k) -> list:
    """Terms of tau_j(q, v, a) - u_j: inverse dynamics by Alg. 2 with accelerations."""
    return ([(1.0, m.tau[j, k])] if j in m.TAU_IDX else []) + [(-1.0, m.u[j, k])]


def eom_terms(m, j, k) -> list:
    """Terms of sum_l M_jl a_l + b_j - u_j (structural zeros of M skipped)."""
    terms = []
    for l_ in m.Q:
        Mjl = M_entry(m, j, l_, k)
        if Mjl is not None:
            terms.append((1.0, Mjl, m.a[l_, k]))
    if j in m.B_IDX:
        terms.append((1.0, m.b[j, k]))
    terms.append((-1.0, m.u[j, k]))
    return terms


def _transpose_terms(m, i, j, k, rows, multiplier) -> list:
    """Terms of sum_{r in rows} J[i, r, j] * multiplier[i, r, k] (J's zeros skipped)."""
    found = []
    for r in rows:
        Jrj = jac_view(m, i, r, k).get(j)
        if Jrj is not None:
            found += T.terms(T.term(1.0, Jrj, T.PATTERN if k is None else multiplier[i, r, k]))
    return found


def _jtf_terms(m, i, j, k=None) -> list:
    return _transpose_terms(m, i, j, k, m.CON_F[i], m.f)


def _eom(m, i, j, k):
    lhs = T.total(id_terms(m, j, k) if m.EOM_FORM == "rnea" else eom_terms(m, j, k))
    return lhs == (m.JT_f[i, j, k] if (i, j, k) in m.JTF_IDX else 0)


def j_dot(m, i, r, k, x) -> list:
    """Terms of sum_j J[i, r, j](q(k)) x(j) for a function x of the joint."""
    return T.terms(*(T.term(1.0, Jj, x(j)) for j, Jj in jac_view(m, i, r, k).items()))


def _cona(m, i, r, k):
    found = j_dot(m, i, r, k, lambda j: m.a[j, k])
    if (i, r, k) in m.phi:
        found.append((1.0, m.phi[i, r, k]))
    return T.total(found + [(-1.0, m.gdd_des[i, r, k])]) == 0


# ------------------------------------------------------------------ impacts (catalog A.5)

def _check_pim(m) -> None:
    """Each label is the pre-impact (resp. post-impact) point of one pair at most."""
    for side, name in ((0, "pre"), (1, "post")):
        labels = [pair[side] for pair in m.PIM]
        dup = sorted({x for x in labels if labels.count(x) > 1})
        if dup:
            raise DataError(f"grid point(s) {dup} are the {name}-impact point of several "
                            "impacts", field="PIM", fix="give each impact its own grid points")
    for pre, post in m.PIM:
        for x in (pre, post):
            if x not in m.GRID0:
                raise DataError(f"impact ({pre}, {post}): {x} is not a grid point", field="PIM",
                                fix="list PIM in MOD_MODULES or put the points in a subphase")


def _ime(m, pre, post, j):
    i = m.PHASE_OF[post]
    found = []
    for l_ in m.Q:
        Mjl = M_entry(m, j, l_, pre)
        if Mjl is not None:
            found += [(1.0, Mjl, m.v[l_, post]), (-1.0, Mjl, m.v[l_, pre])]
    found += T.times(_transpose_terms(m, i, j, post, m.CON_F[i], m.iota), -1.0)
    return T.total(found) == 0 if found else Constraint.Skip


def _postv_index(m):
    return [(pre, post, r) for pre, post in m.PIM for r in m.CON_M[m.PHASE_OF[post]]]


def _postv(m, pre, post, r):
    i = m.PHASE_OF[post]
    found = j_dot(m, i, r, post, lambda j: m.v[j, post])
    eps = float(m.epsilon[i, r, post])
    if eps:
        found += T.times(j_dot(m, i, r, post, lambda j: m.v[j, pre]), eps)
    return T.total(found) == 0 if found else Constraint.Skip


def declare_impacts(m) -> None:
    """Declare the impulse variables and the impact constraints of every pair in PIM."""
    m.CHECK_PIM = BuildAction(rule=_check_pim)
    m.PIM_POST = Set(m.PHASES, ordered=True, initialize=lambda m, i: [
        post for _, post in m.PIM if m.PHASE_OF[post] == i])
    m.IMPULSE_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i, r, k) for (i, r) in m.CON_FROWS for k in m.PIM_POST[i]])
    seeded_var(m, "iota", m.IMPULSE_IDX)
    m.epsilon = Param(m.CON_MGRID, default=0, within=Reals)
    m.TPI = Constraint(m.PIM, rule=lambda m, pre, post: m.t[post] == m.t[pre])
    m.IME = Constraint(m.PIM, m.Q, rule=_ime)
    m.POSTQ = Constraint(m.PIM, m.Q, rule=lambda m, pre, post, j: m.q[j, post] == m.q[j, pre])
    m.POSTV_IDX = Set(dimen=3, ordered=True, initialize=_postv_index)
    m.POSTV = Constraint(m.POSTV_IDX, rule=_postv)


def declare(m) -> None:
    """Declare the dynamics of every phase, the output constraints and the impact maps."""
    seeded_var(m, "f", m.CON_FGRID)
    m.JTF_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i, j, k) for i in m.PHASES for j in m.Q if _jtf_terms(m, i, j)
        for k in m.GRID[i] if k in m.DYN_GRID])
    m.JT_f = Expression(m.JTF_IDX, rule=lambda m, i, j, k: T.total(_jtf_terms(m, i, j, k)))
    m.EOM = Constraint(m.DYN_PHASE_GRID, m.Q, rule=lambda m, i, k, j: _eom(m, i, j, k))
    for name in ("g_des", "gd_des", "gdd_des"):
        seeded_var(m, name, m.CON_MGRID)
    m.CONQ = Constraint(m.CON_MGRID, rule=lambda m, i, r, k: (
        row_value(m, "y", i, r, k) == m.g_des[i, r, k]))
    m.CONV = Constraint(m.CON_MGRID, rule=lambda m, i, r, k: (
        row_value(m, "yd", i, r, k) == m.gd_des[i, r, k]))
    m.CONA = Constraint(m.CON_MGRID, rule=_cona)
    declare_impacts(m)
