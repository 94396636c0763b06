"""The Amplify core model (paper Fig. 1): every module declared on one AbstractModel.

Declaration order is the data flow of the design card: grid data, tableaux and Bezier
sub-grids -> grid -> state -> tree -> spatial -> constraints -> crba / rnea -> tja -> eom ->
runge_kutta -> Bezier curves. Problems extend the returned
model with their objective and constraints, then call ``pyamplify.problem``.
"""
from __future__ import annotations

from pyomo.environ import AbstractModel, Constraint

from pyamplify import (bezier, constraints, crba, eom, grid, rnea, runge_kutta, spatial, state,
                       tja, tree)


def amplify_model(name: str = "amplify") -> AbstractModel:
    """Return the abstract core model; instantiate it with a data file or data dict."""
    m = AbstractModel(name=name)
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
    m.LINEAR_CONSTRAINTS = frozenset(runge_kutta.LINEAR_CONSTRAINTS) | {"TPI", "POSTQ"}
    return m
