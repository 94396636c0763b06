"""Cart-pole swing-up in minimum time (catalog B.2, OptimTraj demo), TRAP, uniform steps.

Data: data/cart_pole_time.dat (Amplify's cart-pendulum-time.dat): dist, maxForce.
Objective TIME: the final time t(N) (s).
Run: pyomo solve problems/cart_pole_time.py data/cart_pole_time.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Objective, Param, Reals

from pyamplify import amplify_model, last_node, problem
from pyamplify.cart_pole import SWING_UP, declare_swing_up

model = amplify_model("cart_pole_time")
declare_swing_up(model)
model.t_min = Param(within=Reals, default=0.01)  # smallest admissible horizon (s)
model.TIME = Objective(rule=lambda m: m.t[last_node(m)])
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] >= m.t_min)

problem(model, objective="TIME",
        variables=["t", "q", "v", "a", "u", "h"],
        constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", *SWING_UP, "TF"])
