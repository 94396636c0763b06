"""Kinematic car (differential drive) in minimum time (catalog B.8), TRAP, uniform steps.

Data: data/kinematic_car.dat (Amplify's kinematic-car-filter.dat): wheel radius r (m),
axle length L (m), wheel-speed limits ulim['L'|'R'] (rad/s), start pose q0 and goal pose
qf (x, y in m, heading in rad).  Decision variables beyond the core: the wheel speeds
u_L[k], u_R[k] at every node.  The velocities follow the unicycle kinematics (VX, VY, WZ);
the dynamics (EOM with free u and a) are part of the problem but constrain nothing (nr = 0).
Objective TIME: the final time t(N) (s).
Run: pyomo solve problems/kinematic_car.py data/kinematic_car.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Objective, Param, Reals, Set, Var, cos, sin

from pyamplify import amplify_model, first_node, last_node, problem

model = amplify_model("kinematic_car")
model.WHEELS = Set(initialize=["L", "R"])
model.r = Param(within=Reals)                  # wheel radius (m)
model.L = Param(within=Reals)                  # axle length (m)
model.ulim = Param(model.WHEELS, within=Reals)  # wheel-speed limit (rad/s)
model.q0 = Param(model.Q, within=Reals)        # start pose
model.qf = Param(model.Q, within=Reals)        # goal pose
model.u_L = Var(model.GRID0, initialize=0.0)   # left wheel speed (rad/s)
model.u_R = Var(model.GRID0, initialize=0.0)   # right wheel speed (rad/s)


def _forward_speed(m, k):
    """Speed of the axle midpoint along the heading (m/s)."""
    return m.r / 2 * (m.u_R[k] + m.u_L[k])


model.TIME = Objective(rule=lambda m: m.t[last_node(m)])
model.T0 = Constraint(rule=lambda m: m.t[first_node(m)] == 0)
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] >= m.t[first_node(m)])
model.Q0 = Constraint(model.Q, rule=lambda m, j: m.q[j, first_node(m)] == m.q0[j])
model.QF = Constraint(model.Q, rule=lambda m, j: m.q[j, last_node(m)] == m.qf[j])
model.UL_LIM = Constraint(model.GRID0, rule=lambda m, k: (-m.ulim["L"], m.u_L[k], m.ulim["L"]))
model.UR_LIM = Constraint(model.GRID0, rule=lambda m, k: (-m.ulim["R"], m.u_R[k], m.ulim["R"]))
model.VX = Constraint(model.GRID0, rule=lambda m, k: m.v[1, k] == _forward_speed(m, k) * cos(m.q[3, k]))
model.VY = Constraint(model.GRID0, rule=lambda m, k: m.v[2, k] == _forward_speed(m, k) * sin(m.q[3, k]))
model.WZ = Constraint(model.GRID0, rule=lambda m, k: m.v[3, k] == m.r / m.L * (m.u_R[k] - m.u_L[k]))

problem(model, objective="TIME",
        variables=["t", "q", "v", "a", "u", "h", "u_L", "u_R"],
        constraints=["EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", "T0", "Q0", "QF", "TF",
                     "UL_LIM", "UR_LIM", "VX", "VY", "WZ"])
