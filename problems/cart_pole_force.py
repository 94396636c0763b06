"""Cart-pole swing-up, minimum force squared in fixed time (catalog B.3, OptimTraj demo), TRAP.

Data: data/cart_pole_force.dat (Amplify's cart-pendulum-utot.dat): dist, duration, maxForce.
Objective UTOT: integral of |u|^2 dt (N^2 s; the pole is unactuated).
Run: pyomo solve problems/cart_pole_force.py data/cart_pole_force.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Objective, Param, Reals

from pyamplify import amplify_model, control_effort, last_node, problem
from pyamplify.cart_pole import SWING_UP, declare_swing_up

model = amplify_model("cart_pole_force")
declare_swing_up(model)
model.duration = Param(within=Reals)  # horizon (s)
model.UTOT = Objective(rule=control_effort)
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] == m.duration)

problem(model, objective="UTOT",
        variables=["t", "q", "v", "a", "u", "h"],
        constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", *SWING_UP, "TF"])
