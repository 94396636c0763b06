"""The Amplify core model (paper Fig. 1): every module declared on one AbstractModel.

Declaration order is the data flow of the design card: grid data, tableaux and Bezier
sub-grids -> grid -> state -> tree -> spatial -> constraints -> crba / rnea -> tja -> eom ->
runge_kutta -> Bezier curves. Problems extend the returned
model with their objective and constraints, then call ``pyamplify.problem``.
"""
from __future__ import annotations

from typing import Callable

from pyomo.environ import AbstractModel, Constraint

from pyamplify import (bezier, constraints, crba, eom, grid, rnea, runge_kutta, spatial, state,
                       tja, tree)
from pyamplify.errors import ModelError

EOM_FORMS = ("rnea", "crba")


def amplify_model(name: str = "amplify", eom_form: str = "rnea",
                  dynamics_nodes: Callable | None = None) -> AbstractModel:
    """Return the abstract core model; instantiate it with a data file or data dict.

    ``eom_form`` chooses the left side of EOM: "rnea" (inverse dynamics tau(q, v, a) by
    Alg. 2 with accelerations, the default) or "crba" (M(q) a + b(q, v) from Alg. 1 and 2).
    Both are M a + b; M and b are declared either way.
    ``dynamics_nodes(m)`` (default: every grid point) lists the grid points where the
    dynamics, kinematics and output constraints are built (grid.DYN_GRID); AMPL builds
    only what a problem uses, Pyomo builds every declared entry, so a problem that imposes
    the dynamics on a subset of its nodes says so here.
    """
    if eom_form not in EOM_FORMS:
        raise ModelError(f"eom_form {eom_form!r} is not one of {EOM_FORMS}")
    m = AbstractModel(name=name)
    m.EOM_FORM = eom_form
    m.DYNAMICS_NODES = dynamics_nodes
    grid.declare_labels(m)
    runge_kutta.declare_tableaux(m)
    bezier.declare_grid(m)
    grid.declare(m)
    state.declare_dimension(m)
    tree.declare(m)
    state.declare(m)
    spatial.declare(m)
    constraints.declare(m)
    crba.declare(m)
    rnea.declare(m)
    tja.declare(m)
    eom.declare(m)
    runge_kutta.declare(m)
    bezier.declare(m)
    m.CORE_CONSTRAINTS = frozenset(c.local_name for c in m.component_objects(Constraint))
    m.PRESOLVE_CONSTRAINTS = frozenset(runge_kutta.PRESOLVE_CONSTRAINTS) | {"TPI", "POSTQ"}
    return m
