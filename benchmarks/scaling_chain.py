"""Planar chain of revolute links (benchmarks/scaling.py): minimum effort, rest to rest.

Data: generated per (links, steps) by benchmarks/scaling.py as a data dict: robot table of
the chain (nq, robot, spat_ag), the trapezoidal grid, duration (s), q_final (rad) and seeds.
Every joint is actuated; no joint or torque limits.
Objective UTOT: integral of |u|^2 dt by the integrator's quadrature (N^2 m^2 s).
"""
from pyomo.environ import Constraint, Objective, Param, Reals

from pyamplify import (REST_TO_REST, amplify_model, control_effort, declare_rest_to_rest,
                       last_node, problem)

model = amplify_model("scaling_chain")
model.duration = Param(within=Reals)               # horizon (s)
model.q_final = Param(model.Q, within=Reals)       # final configuration (rad)

model.UTOT = Objective(rule=control_effort)
declare_rest_to_rest(model, lambda m, j: m.q_final[j])
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] == m.duration)

problem(model, objective="UTOT",
        variables=["t", "q", "v", "a", "u", "h"],
        constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", *REST_TO_REST, "TF"])
