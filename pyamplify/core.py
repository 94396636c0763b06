"""The Amplify core model (paper Fig. 1): every module declared on one AbstractModel.

Declaration order is the data flow of the design card: grid data and tableaux -> grid ->
state -> tree -> spatial -> crba / rnea -> eom -> runge_kutta. Problems extend the returned
model with their objective and constraints, then call ``pyamplify.problem``.
"""
from __future__ import annotations

from pyomo.environ import AbstractModel, Constraint

from pyamplify import constraints, crba, eom, grid, rnea, runge_kutta, spatial, state, tree


def amplify_model(name: str = "amplify") -> AbstractModel:
    """Return the abstract core model; instantiate it with a data file or data dict."""
    m = AbstractModel(name=name)
    grid.declare_labels(m)
    runge_kutta.declare_tableaux(m)
    grid.declare(m)
    state.declare_dimension(m)
    tree.declare(m)
    state.declare(m)
    spatial.declare(m)
    constraints.declare(m)
    crba.declare(m)
    rnea.declare(m)
    eom.declare(m)
    runge_kutta.declare(m)
    m.CORE_CONSTRAINTS = frozenset(c.local_name for c in m.component_objects(Constraint))
    m.LINEAR_CONSTRAINTS = frozenset(runge_kutta.LINEAR_CONSTRAINTS)
    return m
