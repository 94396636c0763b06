"""Spot 120-degree twist jump (catalog B.10-B.12, paper Sec. IX-C, Table 4): an 18-DOF quadruped.

Data: data/spot_jump_col3.dat, spot_jump_rk1.dat, spot_jump_rk4.dat (imported unchanged
from Amplify's spot-col3/rk1/rk4.dat; they differ only in the tableau). q1..q3 base
translation, q4..q6 base rotations (unactuated), then hip abduction, hip flexion and knee
of the four legs; gravity along -z. Constraint rows 3m-2..3m are the world x, y, z of foot
m (physical, forces f). Stance on the integer intervals [0, n_lo) and [n_td, N), flight in
between; free step sizes dt_min <= h <= dt_max.
Inside each step a, u and f are held at their left-node values; the dynamics are imposed
at the integer nodes 0..N-1, the foot velocities vanish at the stance nodes.
Objective JUMP (obj1): sum over every grid node of 3 |v|^2 + 0.02 |f|^2; the paper reports
obj2 = the same sum over the integer nodes, without the forces of node N (``obj2``).
Run: pyomo solve problems/spot_jump.py data/spot_jump_rk1.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Expression, Objective, Param, Reals, Set

from pyamplify import amplify_model, first_node, last_node, problem
from pyamplify.state import state

PHASE, AXES = 1, 3   # the single phase; rows per foot (x, y, z: normal force last)


def integer_nodes(m) -> list:
    """The left nodes 0..N-1 of the steps (where a, u, f and the dynamics live)."""
    return sorted({i for (_, i) in m.ODE_STEPS})


model = amplify_model("spot_jump", dynamics_nodes=integer_nodes)  # EOM, CONV: nodes 0..N-1
model.X = Set(ordered=True, initialize=lambda m: range(1, 2 * int(m.nq) + 1))
model.ROW_IDS = Set(ordered=True, initialize=lambda m: sorted({r for _, r in m.CON_ROWS}))
model.n_lo = Param(within=Reals)       # first flight interval
model.n_td = Param(within=Reals)       # first stance interval after touch-down
model.mu = Param(within=Reals)         # friction coefficient
model.dt_min = Param(within=Reals)     # step bounds (s)
model.dt_max = Param(within=Reals)
for _name in ("x_0", "x_f", "x_min", "x_max", "a_lim", "u_lim"):
    setattr(model, _name, Param(model.X, within=Reals, default=0))
model.f_min = Param(model.ROW_IDS, within=Reals)   # force bounds (N)
model.f_max = Param(model.ROW_IDS, within=Reals)


def flight(m, k) -> bool:
    """True for the left nodes of the flight steps n_lo <= k < n_td."""
    return float(m.n_lo) <= k < float(m.n_td)


def stage_nodes(m) -> list[tuple]:
    """(step node i, own stage node of step i) pairs."""
    from pyamplify.runge_kutta import own_stages

    return [(i, m.ODE_NODE[s, i, k]) for (s, i) in m.ODE_STEPS for k in own_stages(m, s)]


def normal_rows(m) -> list[int]:
    """The z rows of the feet (rows 3, 6, 9, 12)."""
    return [r for r in m.CON_P[PHASE] if r % AXES == 0]


model.X0 = Constraint(model.X, rule=lambda m, i: state(m, i, first_node(m)) == m.x_0[i])
model.XF = Constraint(model.X, rule=lambda m, i: state(m, i, last_node(m)) == m.x_f[i])
model.XBNDS = Constraint(model.X, model.GRID0, rule=lambda m, i, k: (
    m.x_min[i], state(m, i, k), m.x_max[i]))
model.STEP_NODES = Set(ordered=True, initialize=integer_nodes)
model.ABNDS = Constraint(model.Q, model.STEP_NODES, rule=lambda m, j, k: (
    -m.a_lim[j], m.a[j, k], m.a_lim[j]))
model.UBNDS = Constraint(model.Q, model.STEP_NODES, rule=lambda m, j, k: (
    -m.u_lim[j], m.u[j, k], m.u_lim[j]))
model.FBNDS = Constraint(model.ROW_IDS, model.STEP_NODES, rule=lambda m, r, k: (
    m.f_min[r], m.f[PHASE, r, k], m.f_max[r]))
model.STAGES = Set(dimen=2, ordered=True, initialize=stage_nodes)
model.A_RK_LCL = Constraint(model.Q, model.STAGES, rule=lambda m, j, i, k: m.a[j, k] == m.a[j, i])
model.U_RK_LCL = Constraint(model.Q, model.STAGES, rule=lambda m, j, i, k: m.u[j, k] == m.u[j, i])
model.F_RK_LCL = Constraint(model.ROW_IDS, model.STAGES, rule=lambda m, r, i, k: (
    m.f[PHASE, r, k] == m.f[PHASE, r, i]))
model.SWING_NODES = Set(ordered=True, initialize=lambda m: [
    k for k in m.STEP_NODES if flight(m, k)])
model.STANCE_NODES = Set(ordered=True, initialize=lambda m: [
    k for k in m.STEP_NODES if not flight(m, k)])
model.NO_FORCE_DURING_JUMPING = Constraint(model.ROW_IDS, model.SWING_NODES, rule=lambda m, r, k: (
    m.f[PHASE, r, k] == 0))

# friction pyramid of each stance foot (normal row n, tangent rows n - 1, n - 2)
model.F_N = Set(ordered=True, initialize=normal_rows)
model.F_T = Set(ordered=True, initialize=range(1, AXES))
model.mu_lin = Expression(rule=lambda m: float(m.mu) * 2 ** 0.5 / 2)
model.FC_GROUND_1 = Constraint(model.F_N, model.F_T, model.STANCE_NODES, rule=lambda m, n, t, k: (
    m.f[PHASE, n - t, k] - m.mu_lin * m.f[PHASE, n, k] <= 0))
model.FC_GROUND_2 = Constraint(model.F_N, model.F_T, model.STANCE_NODES, rule=lambda m, n, t, k: (
    -m.f[PHASE, n - t, k] - m.mu_lin * m.f[PHASE, n, k] <= 0))
model.FC_GROUND_3 = Constraint(model.F_N, model.STANCE_NODES, rule=lambda m, n, k: (
    -m.f[PHASE, n, k] <= 0))
model.T0 = Constraint(rule=lambda m: m.t[first_node(m)] == 0)
model.DT = Constraint(model.ODE_STEPS, rule=lambda m, s, i: (m.dt_min, m.h[s, i], m.dt_max))


def _effort(m, nodes, force_nodes):
    return (3 * sum(m.v[j, k] ** 2 for j in m.Q for k in nodes)
            + 0.02 * sum(m.f[PHASE, r, k] ** 2 for r in m.CON_P[PHASE] for k in force_nodes))


model.JUMP = Objective(rule=lambda m: _effort(m, m.GRID0, m.GRID0))
model.obj2 = Expression(rule=lambda m: _effort(
    m, [k for k in m.GRID0 if k == int(k)], m.STEP_NODES))
model.REPORTED = ("obj2",)  # the paper's figure, in `pyamplify run --json`


def _not_last(m, *index) -> bool:
    return index[-1] != last_node(m)


problem(model, objective="JUMP",
        variables=["t", "q", "v", ("a", _not_last), ("u", _not_last), ("f", _not_last), "h"],
        constraints=[("CONV", lambda m, i, r, k: k in m.STANCE_NODES),
                     "EOM",
                     "ODE_DEFQ", "ODE_DEFV", "ODE_COLQ", "ODE_COLV", "ODE_DEFTIME",
                     "ODE_COLTIME", "DT", "X0", "XF", "XBNDS", "ABNDS", "UBNDS", "FBNDS",
                     "A_RK_LCL", "U_RK_LCL", "F_RK_LCL", "NO_FORCE_DURING_JUMPING",
                     "FC_GROUND_1", "FC_GROUND_2", "FC_GROUND_3", "T0"])
