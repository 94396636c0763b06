"""Acrobot swing-up (catalog B.1, OptimTraj demo): minimum effort, fixed horizon, TRAP.

Data: data/acrobot.dat (imported from Amplify's acrobot.dat). Shoulder unactuated.
Objective UTOT: integral of |u|^2 dt by the integrator's quadrature (N^2 m^2 s).
Run: pyomo solve problems/acrobot.py data/acrobot.dat --solver=ipopt
"""
from math import pi

from pyomo.environ import Constraint, Objective, Param, Reals

from pyamplify import (REST_TO_REST, amplify_model, control_effort, declare_rest_to_rest,
                       last_node, problem)

model = amplify_model("acrobot")
model.duration = Param(within=Reals, default=2.0)   # horizon (s)
model.u_max = Param(within=Reals, default=20.0)     # elbow torque limit (N m)
model.q_final = Param(model.Q, initialize={1: pi, 2: 0.0})  # upright (rad)

model.UTOT = Objective(rule=control_effort)
declare_rest_to_rest(model, lambda m, j: m.q_final[j])
model.Q1 = Constraint(model.GRID0, rule=lambda m, k: (-2 * pi, m.q[1, k], 2 * pi))
model.Q2 = Constraint(model.GRID0, rule=lambda m, k: (-2 * pi, m.q[1, k] + m.q[2, k], 2 * pi))
model.U_SHLDR = Constraint(model.GRID0, rule=lambda m, k: m.u[1, k] == 0)
model.U_ELBW = Constraint(model.GRID0, rule=lambda m, k: (-m.u_max, m.u[2, k], m.u_max))
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] == m.duration)

problem(model, objective="UTOT",
        variables=["t", "q", "v", "a", "u", "h"],
        constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME",
                     *REST_TO_REST, "Q1", "Q2", "U_SHLDR", "U_ELBW", "TF"])
