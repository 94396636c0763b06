"""UR5 point-to-point reach from a URDF (issue #5): minimum effort, rest to rest, fixed horizon.

Data: data/arm_reach.dat (or .json), generated from example-robot-data's ur5_robot.urdf by
`python scripts/arm_reach_data.py`: robot table by pyamplify.robot_from_urdf, Hermite-Simpson
steps (HERM_SIMP), the task (duration, q_final) and u_max = the URDF effort limits.
Joint limits: the URDF's, as bounds on q (Q_LB/Q_UB of the robot table, state.py).
Torque limits: |u_j| <= u_max[j] (N m), which the presolve turns into bounds on u.
Objective UTOT: integral of |u|^2 dt by the integrator's quadrature (N^2 m^2 s).
Run: pyomo solve problems/arm_reach.py data/arm_reach.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Objective, Param, Reals

from pyamplify import (REST_TO_REST, amplify_model, control_effort, declare_rest_to_rest,
                       last_node, problem)

model = amplify_model("arm_reach")
model.duration = Param(within=Reals)               # horizon (s)
model.q_final = Param(model.Q, within=Reals)       # final configuration (rad)
model.u_max = Param(model.Q, within=Reals)         # torque limits (N m)

model.UTOT = Objective(rule=control_effort)
declare_rest_to_rest(model, lambda m, j: m.q_final[j])
model.U_LIM = Constraint(model.Q, model.GRID0,
                         rule=lambda m, j, k: (-m.u_max[j], m.u[j, k], m.u_max[j]))
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] == m.duration)

problem(model, objective="UTOT",
        variables=["t", "q", "v", "a", "u", "h"],
        constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", *REST_TO_REST, "U_LIM", "TF"])
