"""Five-link biped on a planar floating base with a holonomic stance constraint (catalog B.6).

Data: data/five_link_phc.dat (imported from Amplify's five-link-phc-kelly.dat). q1, q2 are
the base x, y (massless carriers), q3..q7 the links of B.5. Rows 1-2 of each phase hold the
stance ankle (body 3's origin) at rest: its position at the first two nodes (CONQ), its
velocity and acceleration on the step (CONV, CONA) with forces f; rows 3-4 are the swing
foot. Impact at (5, 6): impulses on rows 1-2 of phase 2, configuration continuity,
zero post-impact velocity of rows 1-2; periodicity through the relabelling GAIT_A on the
link angles and rates. As in the published data the impulse acts on the already resting
stance ankle (see the catalog), which is reproduced as written.
Objective UTOT: integral of |u|^2 dt by Simpson's rule (N^2 m^2 s). Published 443.14.
Run: pyomo solve problems/five_link_phc.py data/five_link_phc.dat --solver=ipopt
"""
from pyomo.environ import Constraint, Objective

from pyamplify import amplify_model, control_effort, first_node, last_node, problem
from pyamplify.biped import (STEP_CONSTRAINTS, declare_gait_data, declare_step_limits,
                             declare_swing)
from pyamplify.state import state


def _links(m) -> list[int]:
    """State coordinates of the link angles and rates (not the base x, y)."""
    n = int(m.nq)
    return [*range(3, n + 1), *range(n + 3, 2 * n + 1)]


model = amplify_model("five_link_phc")
declare_gait_data(model, coords=_links)
model.UTOT = Objective(rule=control_effort)
declare_step_limits(model, limited=_links, actuated=lambda m: range(4, int(m.nq) + 1),
                    stance_knee=4, swing_knee=7)
declare_swing(model, x_row=3, y_row=4)
model.TF = Constraint(rule=lambda m: m.t[last_node(m)] == m.step_time_des)
model.GAITX = Constraint(model.GAIT_COORDS, rule=lambda m, i: state(m, i, last_node(m)) == sum(
    m.GAIT_A[i, c] * state(m, i=c, k=first_node(m)) for c in m.GAIT_COORDS if m.GAIT_A[i, c]))


problem(model, objective="UTOT",
        variables=["t", "q", "v", "a", "u", "h",
                   ("f", lambda m, i, r, k: r <= 2), ("iota", lambda m, i, r, k: r <= 2)],
        constraints=["EOM", ("POSTV", lambda m, pre, post, r: r <= 2),
                     ("CONQ", lambda m, i, r, k: r <= 2 and k < 1),
                     ("CONV", lambda m, i, r, k: r <= 2 and i == 1),
                     ("CONA", lambda m, i, r, k: r <= 2 and i == 1),
                     "TPI", "IME", "POSTQ", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", "ODE_DEFSTEP", *STEP_CONSTRAINTS, "GAITX"])
