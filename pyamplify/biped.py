"""Pieces shared by the five-link walking problems (catalog B.5, B.6): one step of a planar biped.

Reads: Q, q, v, u, t, y, yd, GRID (core). Declares on the problem's model:
    step_length_des, step_time_des, u_max (N m), v_max (rad/s), GAIT_COORDS, GAIT_A
    T0                      t = 0 at the first node
    XT_COORDS, XT[i, k]     |q_j| <= pi/2 and |v_j| <= v_max for the state coordinates i in
                            XT_COORDS (i <= nq: q_i, else v_(i-nq)), at every node
    U[j, k]                 -u_max <= u_j <= u_max for actuated j, u_j = 0 otherwise
    STANCE_KNEE_EXTENSION, SWING_KNEE_EXTENSION   q_stance_knee >= 0, q_swing_knee <= 0
    SWING_PRE_POSX, SWING_PRE_POSY   swing foot at (step_length_des, 0) before the impact
    SWING_POST_VELY, SWING_PRE_VELY  swing foot rises at the start, descends at the end
"""
from __future__ import annotations

from math import pi

from pyomo.environ import Constraint, Param, Reals, Set

from pyamplify.state import state
from pyamplify.statement import first_node

PRE = 1  # the phase of the step, before the heel strike


def pre_node(m):
    """The last node of the step (the pre-impact state)."""
    return m.GRID[PRE].last()


def declare_gait_data(m, coords=None) -> None:
    """Parameters of a step; GAIT_A is indexed by GAIT_COORDS (default: the q coordinates)."""
    m.step_length_des = Param(within=Reals)   # swing-foot x at the end of the step (m)
    m.step_time_des = Param(within=Reals)     # step duration (s)
    m.u_max = Param(within=Reals, default=100.0)   # joint torque limit (N m)
    m.v_max = Param(within=Reals, default=10.0)    # joint rate limit (rad/s)
    m.GAIT_COORDS = Set(ordered=True, initialize=coords or (lambda m: list(m.Q)))
    m.GAIT_A = Param(m.GAIT_COORDS, m.GAIT_COORDS, within=Reals, default=0)


def _xt(m, i, k):
    lim = pi / 2 if i <= int(m.nq) else m.v_max
    return (-lim, state(m, i, k), lim)


def declare_step_limits(m, limited, actuated, stance_knee: int, swing_knee: int) -> None:
    """T0, XT on the state coordinates ``limited(m)``, U on ``actuated(m)``, knee limits."""
    m.T0 = Constraint(rule=lambda m: m.t[first_node(m)] == 0)
    m.XT_COORDS = Set(ordered=True, initialize=limited)
    m.XT = Constraint(m.XT_COORDS, m.GRID0, rule=_xt)
    m.U = Constraint(m.Q, m.GRID0, rule=lambda m, j, k: (
        (-m.u_max, m.u[j, k], m.u_max) if j in actuated(m) else m.u[j, k] == 0))
    m.STANCE_KNEE_EXTENSION = Constraint(m.GRID0, rule=lambda m, k: m.q[stance_knee, k] >= 0)
    m.SWING_KNEE_EXTENSION = Constraint(m.GRID0, rule=lambda m, k: m.q[swing_knee, k] <= 0)


def declare_swing(m, x_row: int, y_row: int) -> None:
    """Swing-foot conditions on constraint rows x_row, y_row of the step's phase."""
    m.SWING_PRE_POSX = Constraint(rule=lambda m: m.y[PRE, x_row, pre_node(m)]
                                  == m.step_length_des)
    m.SWING_PRE_POSY = Constraint(rule=lambda m: m.y[PRE, y_row, pre_node(m)] == 0)
    m.SWING_POST_VELY = Constraint(rule=lambda m: m.yd[PRE, y_row, first_node(m)] >= 0)
    m.SWING_PRE_VELY = Constraint(rule=lambda m: m.yd[PRE, y_row, pre_node(m)] <= 0)


STEP_CONSTRAINTS = ["T0", "TF", "XT", "U", "STANCE_KNEE_EXTENSION", "SWING_KNEE_EXTENSION",
                    "SWING_PRE_POSX", "SWING_PRE_POSY", "SWING_POST_VELY", "SWING_PRE_VELY"]
