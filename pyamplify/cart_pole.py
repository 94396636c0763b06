"""Cart-pole swing-up constraints shared by the two cart-pole demos (catalog B.2, B.3).

Body 1 is the cart (prismatic, m), body 2 the pole (revolute, rad; 0 = hanging down).
Reads (data): dist (m), maxForce (N). Declares on the model the rest-to-rest conditions
(statement.REST_TO_REST: from rest at q = 0 to rest with the cart at dist and the pole upright),
CART (|q1| <= 2 dist), PENDULUM (|q2| <= 2 pi), U_CART (|u1| <= maxForce), U_PENDULUM (u2 = 0).
"""
from __future__ import annotations

from math import pi

from pyomo.environ import Constraint, Param, Reals

from pyamplify.statement import REST_TO_REST, declare_rest_to_rest

SWING_UP = [*REST_TO_REST, "CART", "PENDULUM", "U_CART", "U_PENDULUM"]


def declare_swing_up(m) -> None:
    """Declare the swing-up boundary conditions and path bounds."""
    m.dist = Param(within=Reals)
    m.maxForce = Param(within=Reals)
    declare_rest_to_rest(m, lambda m, j: m.dist if j == 1 else pi)
    m.CART = Constraint(m.GRID0, rule=lambda m, k: (-2 * m.dist, m.q[1, k], 2 * m.dist))
    m.PENDULUM = Constraint(m.GRID0, rule=lambda m, k: (-2 * pi, m.q[2, k], 2 * pi))
    m.U_CART = Constraint(m.GRID0, rule=lambda m, k: (-m.maxForce, m.u[1, k], m.maxForce))
    m.U_PENDULUM = Constraint(m.GRID0, rule=lambda m, k: m.u[2, k] == 0)
