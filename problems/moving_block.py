"""Moving block, rest to rest with minimum force squared (catalog B.4, OptimTraj demo), TRAP.

Data: data/moving_block.dat (Amplify's moving-block.dat): one prismatic body, no gravity.
Objective UTOT: integral of u^2 dt (N^2 s; the continuous optimum is 12).
Run: pyomo solve problems/moving_block.py data/moving_block.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Objective, Param, Reals

from pyamplify import (REST_TO_REST, amplify_model, control_effort, declare_rest_to_rest,
                       last_node, problem)

model = amplify_model("moving_block")
model.distance = Param(within=Reals, default=1.0)   # travel (m)
model.duration = Param(within=Reals, default=1.0)   # horizon (s)
model.u_max = Param(within=Reals, default=50.0)     # force limit (N)

model.UTOT = Objective(rule=control_effort)
declare_rest_to_rest(model, lambda m, j: m.distance)
model.QT = Constraint(model.GRID0, rule=lambda m, k: (0, m.q[1, k], m.distance))
model.U = Constraint(model.GRID0, rule=lambda m, k: (-m.u_max, m.u[1, k], m.u_max))
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] == m.duration)

problem(model, objective="UTOT",
        variables=["t", "q", "v", "a", "u", "h"],
        constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", *REST_TO_REST, "QT", "U", "TF"])
