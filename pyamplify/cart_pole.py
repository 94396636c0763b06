"""Cart-pole swing-up constraints shared by the two cart-pole demos (catalog B.2, B.3).

Body 1 is the cart (prismatic, m), body 2 the pole (revolute, rad; 0 = hanging down).
Reads (data): dist (m), maxForce (N). Declares on the model: X0, V0 (rest at the first node),
CART_FINAL, PENDULUM_FINAL, VEL_FINAL (cart at dist, pole upright, at rest at the last node),
CART (|q1| <= 2 dist), PENDULUM (|q2| <= 2 pi), U_CART (|u1| <= maxForce), U_PENDULUM (u2 = 0),
T0 (t = 0 at the first node).
"""
from __future__ import annotations

from math import pi

from pyomo.environ import Constraint, Param, Reals

from pyamplify.statement import first_node, last_node

SWING_UP = ["X0", "V0", "CART_FINAL", "PENDULUM_FINAL", "VEL_FINAL", "CART", "PENDULUM",
            "U_CART", "U_PENDULUM", "T0"]


def declare_swing_up(m) -> None:
    """Declare the swing-up boundary conditions and path bounds."""
    m.dist = Param(within=Reals)
    m.maxForce = Param(within=Reals)
    m.X0 = Constraint(m.Q, rule=lambda m, j: m.q[j, first_node(m)] == 0)
    m.V0 = Constraint(m.Q, rule=lambda m, j: m.v[j, first_node(m)] == 0)
    m.CART_FINAL = Constraint(rule=lambda m: m.q[1, last_node(m)] == m.dist)
    m.PENDULUM_FINAL = Constraint(rule=lambda m: m.q[2, last_node(m)] == pi)
    m.VEL_FINAL = Constraint(m.Q, rule=lambda m, j: m.v[j, last_node(m)] == 0)
    m.CART = Constraint(m.GRID0, rule=lambda m, k: (-2 * m.dist, m.q[1, k], 2 * m.dist))
    m.PENDULUM = Constraint(m.GRID0, rule=lambda m, k: (-2 * pi, m.q[2, k], 2 * pi))
    m.U_CART = Constraint(m.GRID0, rule=lambda m, k: (-m.maxForce, m.u[1, k], m.maxForce))
    m.U_PENDULUM = Constraint(m.GRID0, rule=lambda m, k: m.u[2, k] == 0)
    m.T0 = Constraint(rule=lambda m: m.t[first_node(m)] == 0)
