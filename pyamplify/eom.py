"""Equations of motion (paper Eq. M): M(q) a + b(q, v) = u + J^T f, per phase.

Reads: PHASE_GRID (grid); Q, a, u (state); M (crba); b, B_IDX (rnea);
       optional JT_f[i, j, k] (generalized constraint forces J^T f of phase i, from tja).
Provides:
    EOM[i, j, k]    for (i, k) in PHASE_GRID, j in Q: the joint-space dynamics of phase i
"""
from __future__ import annotations

from pyomo.environ import Constraint

from pyamplify import _terms as T
from pyamplify.crba import M_entry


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


def _eom(m, i, j, k):
    lhs = T.total(eom_terms(m, j, k))
    jtf = getattr(m, "JT_f", None)
    return lhs == (jtf[i, j, k] if jtf is not None and (i, j, k) in jtf else 0)


def declare(m) -> None:
    """Declare EOM on every phase's grid points."""
    m.EOM = Constraint(m.PHASE_GRID, m.Q, rule=lambda m, i, k, j: _eom(m, i, j, k))
