"""Fixed-step Runge-Kutta transcription (paper Sec. VII, Eq. RK): any Butcher tableau as data.

Reads (data): ODE_SOLVERS; ODE_K[s]; ODE_AK[s, k, l], ODE_bK[s, k], ODE_cK[s, k] (tableau);
    ODE_SUBGRID[s] pairs (BEG, END) of integer grid labels the integrator covers; h_seed.
Reads (components): GRID[0], GRID_SUB, SUBPHASES, t (grid); q, v, a (state).
Provides:
    ODE_a0[s], ODE_aKs[s]   1 if stage 1 is the step's left node (first row of A zero) /
                            stage K is its right node (last row of A equals b) (Sec. VII-A)
    ODE_STEPS               pairs (s, i): step from integer node i to i + 1
    ODE_NODE[s, i, k]       grid label of stage k of step i (i + k/10^d for own stages)
    ODE_GRID                all labels the integrators need (contributes to GRID[0])
    h[s, i]                 step size (s), free and >= 0
    ODE_DEFQ/V[s, i, j]     q, v at i + 1 from the weighted stage slopes (Eq. RK, left)
    ODE_COLQ/V[s, i, k, j]  q, v at own stage k (Eq. RK, right)
    ODE_DEFTIME, ODE_COLTIME    t(i + 1) = t(i) + h, t(stage k) = t(i) + c_k h
    ODE_DEFSTEP[s, i]       optional uniform step inside a subphase (Sec. VII-B)
Helper: ``quadrature(m, L)`` = sum_s,i h_i sum_k b_k L(m, stage k) for integral objectives.
"""
from __future__ import annotations

import math

from pyomo.environ import (Any, Constraint, NonNegativeIntegers, NonNegativeReals, Param,
                           Reals, Set)

from pyamplify.errors import DataError
from pyamplify.grid import label, subphase_of
from pyamplify.state import seeded_var

# rows the presolve reads: linear, or bilinear in h and the state (linear once one is fixed)
PRESOLVE_CONSTRAINTS = ("ODE_DEFTIME", "ODE_COLTIME", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_DEFV",
                        "ODE_COLQ", "ODE_COLV")


def declare_tableaux(m) -> None:
    """Declare the tableau data, stage nodes and ODE_GRID (before the grid is built)."""
    m.ODE_SOLVERS = Set(within=Any, ordered=True)
    m.ODE_K = Param(m.ODE_SOLVERS, within=NonNegativeIntegers)
    m.ODE_TAB = Set(dimen=2, ordered=True, initialize=lambda m: [
        (s, k) for s in m.ODE_SOLVERS for k in range(1, m.ODE_K[s] + 1)])
    m.ODE_TAB2 = Set(dimen=3, ordered=True, initialize=lambda m: [
        (s, k, l_) for (s, k) in m.ODE_TAB for l_ in range(1, m.ODE_K[s] + 1)])
    m.ODE_AK = Param(m.ODE_TAB2, within=Reals, default=0)
    m.ODE_bK = Param(m.ODE_TAB, within=Reals)
    m.ODE_cK = Param(m.ODE_TAB, within=Reals)
    m.ODE_SUBGRID = Set(m.ODE_SOLVERS, dimen=2, ordered=True)
    m.ODE_a0 = Param(m.ODE_SOLVERS, initialize=lambda m, s: int(
        all(m.ODE_AK[s, 1, l_] == 0 for l_ in range(1, m.ODE_K[s] + 1))))
    m.ODE_aKs = Param(m.ODE_SOLVERS, initialize=lambda m, s: int(all(
        m.ODE_AK[s, m.ODE_K[s], l_] == m.ODE_bK[s, l_] for l_ in range(1, m.ODE_K[s] + 1))))
    m.ODE_STEPS = Set(dimen=2, ordered=True, initialize=_steps)
    m.ODE_STAGE_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (s, i, k) for (s, i) in m.ODE_STEPS for k in range(1, m.ODE_K[s] + 1)])
    m.ODE_NODE = Param(m.ODE_STAGE_IDX, within=Reals, initialize=_node)
    m.ODE_GRID = Set(within=Reals, initialize=lambda m: sorted(
        {v for v in m.ODE_NODE.values()} | {i + 1 for (_, i) in m.ODE_STEPS}
        | {i for (_, i) in m.ODE_STEPS}))


def _steps(m):
    steps = []
    for s in m.ODE_SOLVERS:
        for beg, end in m.ODE_SUBGRID[s]:
            if beg != int(beg) or end != int(end) or beg > end:
                raise DataError(f"ODE_SUBGRID[{s}] has pair ({beg}, {end})", field="ODE_SUBGRID",
                                fix="use integer grid labels with BEG <= END")
            steps += [(s, i) for i in range(int(beg), int(end))]
    seen = {}
    for s, i in steps:
        if i in seen:
            raise DataError(f"step {i}..{i + 1} is covered by integrators {seen[i]} and {s}",
                            field="ODE_SUBGRID", fix="give each step one integrator")
        seen[i] = s
    return steps


def _node(m, s, i, k):
    K = m.ODE_K[s]
    if k == 1 and m.ODE_a0[s]:
        return i
    if k == K and m.ODE_aKs[s]:
        return i + 1
    return label(i + k / 10 ** math.ceil(math.log10(K + 1)))


def own_stages(m, s) -> range:
    """Stages with their own grid node (not eliminated by a0 / aK)."""
    return range(1 + m.ODE_a0[s], m.ODE_K[s] - m.ODE_aKs[s] + 1)


def _weighted(m, x, s, i, weights) -> object:
    """h_i * sum_k w_k x(stage k), skipping zero weights."""
    terms = [w * x(m.ODE_NODE[s, i, k]) for k, w in weights if w != 0]
    return m.h[s, i] * sum(terms[1:], terms[0]) if terms else 0


def _b(m, s):
    return [(k, m.ODE_bK[s, k]) for k in range(1, m.ODE_K[s] + 1)]


def _A(m, s, k):
    return [(l_, m.ODE_AK[s, k, l_]) for l_ in range(1, m.ODE_K[s] + 1)]


def _defect(x, dx):
    def rule(m, s, i, j):
        return x(m)[j, i + 1] == x(m)[j, i] + _weighted(m, lambda n: dx(m)[j, n], s, i, _b(m, s))
    return rule


def _colloc(x, dx):
    def rule(m, s, i, k, j):
        n = m.ODE_NODE[s, i, k]
        return x(m)[j, n] == x(m)[j, i] + _weighted(m, lambda n2: dx(m)[j, n2], s, i, _A(m, s, k))
    return rule


def _step_subphase(m, i):
    sp = subphase_of(m, i)
    if sp is not None and sp == subphase_of(m, i + 1):
        return sp
    raise DataError(f"step {i}..{i + 1} crosses a subphase boundary", field="ODE_SUBGRID",
                    fix="end integrator sub-grids at subphase boundaries")


def _defstep(m, s, i):
    sp = _step_subphase(m, i)
    beg, end = m.subphases[sp, "BEG"], m.subphases[sp, "END"]
    return m.h[s, i] == (m.t[end] - m.t[beg]) / (end - beg)


def declare(m) -> None:
    """Declare step sizes and the defect/collocation constraints of Eq. RK."""
    seeded_var(m, "h", m.ODE_STEPS, within=NonNegativeReals)
    m.ODE_COL_IDX = Set(dimen=3, ordered=True, initialize=lambda m: [
        (s, i, k) for (s, i) in m.ODE_STEPS for k in own_stages(m, s)])
    m.ODE_DEFQ = Constraint(m.ODE_STEPS, m.Q, rule=_defect(lambda m: m.q, lambda m: m.v))
    m.ODE_DEFV = Constraint(m.ODE_STEPS, m.Q, rule=_defect(lambda m: m.v, lambda m: m.a))
    m.ODE_COLQ = Constraint(m.ODE_COL_IDX, m.Q, rule=_colloc(lambda m: m.q, lambda m: m.v))
    m.ODE_COLV = Constraint(m.ODE_COL_IDX, m.Q, rule=_colloc(lambda m: m.v, lambda m: m.a))
    m.ODE_DEFTIME = Constraint(m.ODE_STEPS, rule=lambda m, s, i: m.t[i + 1] == m.t[i] + m.h[s, i])
    m.ODE_COLTIME = Constraint(m.ODE_COL_IDX, rule=lambda m, s, i, k: (
        m.t[m.ODE_NODE[s, i, k]] == m.t[i] + m.ODE_cK[s, k] * m.h[s, i]))
    m.ODE_DEFSTEP = Constraint(m.ODE_STEPS, rule=_defstep)


def quadrature(m, L) -> object:
    """Integral of L over every integrator's steps: sum h_i sum_k b_k L(m, node of stage k)."""
    terms = [_weighted(m, lambda n: L(m, n), s, i, _b(m, s)) for (s, i) in m.ODE_STEPS]
    return sum(terms[1:], terms[0]) if terms else 0
