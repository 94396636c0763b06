"""Five-link biped, minimal coordinates (catalog B.5, OptimTraj's fiveLinkBiped): one step.

Data: data/five_link.dat (imported from Amplify's five-link-mc-kelly.dat). Stance ankle
pinned at the world origin, gravity along -y, Hermite-Simpson on [0, 6]; node 7 is the
post-impact state, the impact pair is (6, 7). The constraint table (both phases alike)
only supplies kinematic quantities: rows 1-12 the joint points P_1..P_6 (swing foot, swing
knee, hip, hip, stance knee, stance foot; x then y), rows 13-27 the COM x, y and absolute
angle of bodies 5, 4, 3, 2, 1. No constraint force enters the problem (f stays 0).
Heel strike: relabelling q(7) = GAIT_A q(6) and conservation of angular momentum about
the joints (the chain beyond each joint, before and after).
Objective UTOT: integral of |u|^2 dt by Simpson's rule (N^2 m^2 s). Published 260.43.
Run: pyomo solve problems/five_link.py data/five_link.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Objective

from pyamplify import amplify_model, control_effort, first_node, last_node, problem
from pyamplify.biped import (PRE, STEP_CONSTRAINTS, declare_gait_data, declare_step_limits,
                             declare_swing, pre_node)
from pyamplify.state import state
from pyamplify.tja import row_value

POST = 2  # the phase of the post-impact node

model = amplify_model("five_link")
declare_gait_data(model)
model.UTOT = Objective(rule=control_effort)
declare_step_limits(model, limited=lambda m: range(1, 2 * int(m.nq) + 1),
                    actuated=lambda m: range(2, int(m.nq) + 1), stance_knee=2, swing_knee=5)
declare_swing(model, x_row=1, y_row=2)
model.TF = Constraint(rule=lambda m: m.t[pre_node(m)] == m.step_time_des)
model.GAITX = Constraint(model.XT_COORDS, rule=lambda m, i: (
    state(m, i, last_node(m)) == state(m, i, first_node(m))))
model.QPLUS = Constraint(model.Q, rule=lambda m, j: m.q[j, last_node(m)] == sum(
    m.GAIT_A[j, l_] * m.q[l_, pre_node(m)] for l_ in m.Q if m.GAIT_A[j, l_]))


def _point(m, side: int, p: int, c: int):
    """Coordinate c (1 = x, 2 = y) of joint point P_p before (phase 1) or after the impact."""
    k = pre_node(m) if side == PRE else last_node(m)
    return row_value(m, "y", side, 2 * (p - 1) + c, k)  # P_6 is the world origin


def _com(m, side: int, body: int, c: int, rate: bool = False):
    """COM coordinate c (1, 2) or angle (c = 3) of a body, or its rate, at the impact."""
    k = pre_node(m) if side == PRE else last_node(m)
    row = 12 + 3 * (int(m.nq) - body) + c
    return (m.yd if rate else m.y)[side, row, k]


def angular_momentum(m, side: int, bodies, about: int):
    """z angular momentum of ``bodies`` about joint point P_about (kg m^2/s)."""
    return sum(
        m.robot[b, "MASS"] * ((_com(m, side, b, 1) - _point(m, side, about, 1))
                              * _com(m, side, b, 2, rate=True)
                              - (_com(m, side, b, 2) - _point(m, side, about, 2))
                              * _com(m, side, b, 1, rate=True))
        + m.robot[b, "IZZ"] * _com(m, side, b, 3, rate=True) for b in bodies)


def _momentum_balance(m, j):
    """Chain of bodies 1..n-j+1 about P_j before = chain j..n about P_(n+2-j) after."""
    n = int(m.nq)
    before = angular_momentum(m, PRE, range(1, n - j + 2), j)
    after = angular_momentum(m, POST, range(j, n + 1), n + 2 - j)
    return before == after


model.CONSV_ANG_MOM = Constraint(model.Q, rule=_momentum_balance)

problem(model, objective="UTOT",
        variables=["t", "q", "v", "a", "u", "h"],
        constraints=["EOM", "TPI", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV", "ODE_DEFTIME",
                     "ODE_COLTIME", "ODE_DEFSTEP", *STEP_CONSTRAINTS, "GAITX", "QPLUS",
                     "CONSV_ANG_MOM"])
