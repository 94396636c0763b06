"""The AMPL ``problem`` statement made explicit: which objective, variables and constraints
form the NLP. Variables not named are fixed at their current value (the seed, else 0);
constraints not named are dropped. Then a linear presolve, as AMPL's: linear constraints of
the problem (its own and the core's PRESOLVE_CONSTRAINTS) with one free variable become bounds
on it (a fixed value when the bounds meet), those with none are checked and dropped; this
repeats until nothing changes. Every route to a solver then sees the same NLP, including
Pyomo's legacy ``SolverFactory('ipopt')`` / ``pyomo solve``, whose NL writer skips presolve.

A name may come with a filter on its indices, as AMPL's ``CONQ[i, r, k]: r <= 2``:
``("CONQ", lambda m, i, r, k: r <= 2)`` keeps only the entries the filter accepts (for a
variable: frees only those entries and fixes the others); it gets the instance first.

Call ``problem(model, ...)`` last in a problem file: it appends a BuildAction that applies
the statement when the instance is created, so every route (Python, ``pyomo solve``) gets it.
"""
from __future__ import annotations

from collections import defaultdict, deque
from typing import Callable

from pyomo.environ import BuildAction, Constraint, Objective, Var, value
from pyomo.core.expr.visitor import identify_variables
from pyomo.repn import generate_standard_repn

from pyamplify.errors import ModelError


Selection = str | tuple[str, Callable[..., bool]]


def problem(model, objective: str, variables: list[Selection],
            constraints: list[Selection]) -> None:
    """Declare the NLP of ``model``: one objective, the free variables and the constraints.

    Each variable or constraint is a component name, or (name, filter on its index).
    """
    spec = (objective, tuple(variables), tuple(constraints))
    model.PROBLEM = BuildAction(rule=lambda m: apply_problem(m, *spec))


def _filters(selection) -> dict[str, Callable[..., bool] | None]:
    """name -> index filter (None: every index) of a list of selections."""
    out = {}
    for item in selection:
        name, keep = (item, None) if isinstance(item, str) else item
        out[name] = keep
    return out


def _kept(m, keep, index) -> bool:
    if keep is None:
        return True
    return bool(keep(m, *index) if isinstance(index, tuple) else keep(m, index))


def _check_names(m, names, ctype, what: str) -> None:
    known = {c.local_name for c in m.component_objects(ctype, descend_into=False)}
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ModelError(f"problem names unknown {what} {unknown}; the model has {sorted(known)}")


def apply_problem(m, objective: str, variables, constraints) -> None:
    """Fix, deactivate and presolve instance ``m`` according to the problem statement."""
    free, active = _filters(variables), _filters(constraints)
    _check_names(m, [objective], Objective, "objective")
    _check_names(m, free, Var, "variables")
    _check_names(m, active, Constraint, "constraints")
    for obj in m.component_objects(Objective, descend_into=False):
        obj.activate() if obj.local_name == objective else obj.deactivate()
    for var in m.component_objects(Var, descend_into=False):
        keep = free.get(var.local_name, False)
        for index, vd in var.items():
            if keep is False or not _kept(m, keep, index):
                vd.fix(vd.value if vd.value is not None else 0.0)
    presolvable = []
    for con in m.component_objects(Constraint, descend_into=False):
        keep = active.get(con.local_name, False)
        presolve = (con.local_name not in m.CORE_CONSTRAINTS
                    or con.local_name in m.PRESOLVE_CONSTRAINTS)
        for index, cd in con.items():
            if keep is False or not _kept(m, keep, index):
                cd.deactivate()
            elif presolve:
                presolvable.append(cd)
    linear_presolve(presolvable)


def linear_presolve(rows: list) -> None:
    """Presolve the rows until no single-free-variable linear row is left (see module doc).

    Every row is read once; afterwards only the rows of a variable that was just fixed are
    read again (fixing one can make a bilinear row such as q1 = q0 + h v0 linear).
    """
    rows_of: dict[int, list] = defaultdict(list)
    for cd in rows:
        for x in identify_variables(cd.body, include_fixed=False):
            rows_of[id(x)].append(cd)
    queue, queued = deque(rows), {id(cd) for cd in rows}
    while queue:
        cd = queue.popleft()
        queued.discard(id(cd))
        fixed = _presolve_row(cd) if cd.active else None
        for other in rows_of.get(id(fixed), ()) if fixed is not None else ():
            if other.active and id(other) not in queued:
                queue.append(other)
                queued.add(id(other))


def _presolve_row(cd):
    """Presolve one row: drop it when its free variable got bounds or a value (or when it
    has none left). Returns the variable it fixed, else None."""
    repn = generate_standard_repn(cd.body, compute_values=True, quadratic=False)
    if not repn.is_linear():
        return None
    free = [(x, a) for x, a in zip(repn.linear_vars, repn.linear_coefs) if a != 0]
    lo, hi = [None if b is None else value(b) - repn.constant for b in (cd.lower, cd.upper)]
    if not free:
        if (lo is not None and lo > 1e-9) or (hi is not None and hi < -1e-9):
            raise ModelError(f"constraint {cd.name} is infeasible once fixed variables are "
                             f"substituted (0 not in [{lo}, {hi}])")
    elif len(free) == 1:
        _tighten(cd, *free[0], lo, hi)
    else:
        return None
    cd.deactivate()
    return free[0][0] if free and free[0][0].fixed else None


def _tighten(cd, x, a: float, lo, hi) -> None:
    """Intersect x's bounds with lo <= a x <= hi; fix x when they meet."""
    lo, hi = [None if b is None else b / a for b in (lo, hi)]
    if a < 0:
        lo, hi = hi, lo
    new_lb = lo if x.lb is None or (lo is not None and lo > x.lb) else x.lb
    new_ub = hi if x.ub is None or (hi is not None and hi < x.ub) else x.ub
    if new_lb is not None and new_ub is not None and new_lb > new_ub + 1e-9:
        raise ModelError(f"constraint {cd.name} makes {x.name} infeasible "
                         f"(bounds {new_lb} > {new_ub})")
    if new_lb is not None and new_ub is not None and new_lb >= new_ub - 1e-15:
        x.fix(new_lb)
    else:
        x.setlb(new_lb)
        x.setub(new_ub)


def first_node(m):
    """First grid point of GRID[0]."""
    return m.GRID0.first()


def last_node(m):
    """Last grid point of GRID[0]."""
    return m.GRID0.last()


def control_effort(m):
    """Integral of |u|^2 dt by the integrators' own quadrature (units of u^2 s)."""
    from pyamplify.runge_kutta import quadrature

    return quadrature(m, lambda m, k: sum(m.u[j, k] ** 2 for j in m.Q))


REST_TO_REST = ["X0", "V0", "QF", "VF", "T0"]


def declare_rest_to_rest(m, q_final) -> None:
    """Boundary conditions of a rest-to-rest motion from q = 0 at t = 0.

    Declares X0, V0 (q = v = 0 at the first node), QF (q_j = q_final(m, j) at the last node),
    VF (v = 0 at the last node) and T0 (t = 0 at the first node).
    """
    m.X0 = Constraint(m.Q, rule=lambda m, j: m.q[j, first_node(m)] == 0)
    m.V0 = Constraint(m.Q, rule=lambda m, j: m.v[j, first_node(m)] == 0)
    m.QF = Constraint(m.Q, rule=lambda m, j: m.q[j, last_node(m)] == q_final(m, j))
    m.VF = Constraint(m.Q, rule=lambda m, j: m.v[j, last_node(m)] == 0)
    m.T0 = Constraint(rule=lambda m: m.t[first_node(m)] == 0)
