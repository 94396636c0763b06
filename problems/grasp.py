"""Four-fingered grasp of a block (paper Sec. IX-E, catalog B.9): minimum-finger form closure.

Data: data/grasp.dat (imported from Amplify's grasp-gurobi.dat). The object is a free rigid
body (q1..q3 translations x, y, z in m, q4..q6 rotations about x, y, z in rad; mass 1 kg,
IZZ 1.667 kg m^2, no gravity) held at rest at one grid point (node 0 of phase 1). The
constraint table holds nc = 36 candidate contacts on the boundary of the 4 m x 2 m block
(x in [-2, 2], z in [-1, 1]), each a group of six rows of a body-fixed frame (linear x, y, z,
angular x, y, z); row pos['n'] of a group (the frame's y axis) is the inward surface normal.

Variables: q, v, a (held at 0), the constraint forces f (N, N m), binary c_k (candidate k
touched, k = first row of its group) and the integer `fingers`.
Constraints: the object is static (Q_OBJECT, V_OBJECT, A_OBJECT) and the model's own EOM
with u = 0 then reads J^T f = 0, zero net wrench; frictionless point contacts push along the
normal only (FC_NO_WRENCH, FPC: f_n >= 0), only where touched ((1 - c_k) f_n = 0,
FC_NO_CONTACT) and with at least 1 N when touched (FORM_CLOSURE: f_n >= c_k); the normals
of the touched contacts span the planar wrenches WRENCH = {x force, z force, moment about y}:
det G >= tol_det with G_ij = sum_k c_k J_(k,n),i J_(k,n),j (MATRIX_RANK); and
sum_k c_k = fingers, nf <= fingers <= nc (NUM_CONTACTS). Objective NUM_FINGERS: fingers.
Published: 4 fingers (Gurobi, SCIP, RAPOSa). Mixed-integer: solve with bonmin.
Run: pyomo solve problems/grasp.py data/grasp.dat --solver=bonmin
"""
from pyomo.environ import (Binary, BuildAction, Constraint, Expression, Integers,
                           NonNegativeIntegers, NonNegativeReals, Objective, Param,
                           PositiveIntegers, PositiveReals, Set, Var)

from pyamplify import amplify_model, problem
from pyamplify.errors import DataError
from pyamplify.tja import jac_view

PHASE = 1       # the grasp's phase
GROUP = 6       # table rows per candidate contact (linear x, y, z, angular x, y, z)

model = amplify_model("grasp")
model.SURFACE = Set(initialize=("t", "u", "n"), ordered=True)
model.pos = Param(model.SURFACE, within=NonNegativeIntegers)  # row of each direction
model.rot = Param(model.SURFACE, within=NonNegativeIntegers)  # (data only, unused)
model.nc = Param(within=PositiveIntegers)       # candidate contacts
model.nf = Param(within=PositiveIntegers)       # least number of fingers
model.mu = Param(within=NonNegativeReals)       # linear friction (data only, unused)
model.gamma = Param(within=NonNegativeReals)    # angular friction (data only, unused)
model.tol_det = Param(within=PositiveReals)     # least det G (N^2 m^2)
model.WRENCH = Set(ordered=True)                # coordinates spanned by the normals


def _check_grasp(m) -> None:
    """The data must describe a grasp this file can state (see the module doc)."""
    if any(float(m.spat_ag[c]) for c in m.spat_ag):
        raise DataError("the grasp needs zero gravity", field="spat_ag", fix="set spat_ag to 0")
    if PHASE not in m.PHASES:
        raise DataError(f"the grasp is phase {PHASE}, the grid has {list(m.PHASES)}",
                        field="subphases", fix=f"put node 0 in a subphase of phase {PHASE}")
    missing = [r for r in range(1, GROUP * int(m.nc) + 1) if r not in m.CON_F[PHASE]]
    if missing:
        raise DataError(f"nc = {m.nc} contacts need force rows 1..{GROUP * int(m.nc)} in phase "
                        f"{PHASE}; missing {missing[:6]}", field="nc",
                        fix="lower nc or add the contacts' rows to the constraint table")
    if not 1 <= int(m.pos["n"]) <= GROUP:
        raise DataError(f"pos['n'] = {m.pos['n']} is not a row of a contact group", field="pos",
                        fix=f"use 1..{GROUP}")
    if len(m.WRENCH) != 3 or not set(m.WRENCH) <= set(m.Q):
        raise DataError(f"WRENCH = {list(m.WRENCH)} must be 3 of the coordinates {list(m.Q)}",
                        field="WRENCH", fix="list three coordinates, e.g. 1 3 5")
    if not int(m.nf) <= int(m.nc):
        raise DataError(f"nf = {m.nf} exceeds nc = {m.nc}", field="nf", fix="use nf <= nc")


model.CHECK_GRASP = BuildAction(rule=_check_grasp)
model.CONTACTS = Set(ordered=True, initialize=lambda m: range(1, GROUP * int(m.nc) + 1, GROUP))
model.NODES = Set(ordered=True, initialize=lambda m: m.GRID[PHASE])


def normal_row(m, k) -> int:
    """Table row of contact k's normal force."""
    return k + int(m.pos["n"]) - 1


def normal_force(m, k, node):
    return m.f[PHASE, normal_row(m, k), node]


model.c = Var(model.CONTACTS, within=Binary, initialize=0)
model.fingers = Var(within=Integers, bounds=lambda m: (m.nf, m.nc), initialize=lambda m: m.nf)

for _name, _var in (("Q_OBJECT", "q"), ("V_OBJECT", "v"), ("A_OBJECT", "a")):
    setattr(model, _name, Constraint(model.Q, model.NODES, rule=lambda m, j, n, _var=_var: (
        getattr(m, _var)[j, n] == 0)))
model.TANGENTS = Set(dimen=2, ordered=True, initialize=lambda m: [
    (k, s) for k in m.CONTACTS for s in range(1, GROUP + 1) if s != int(m.pos["n"])])
model.FC_NO_WRENCH = Constraint(model.TANGENTS, model.NODES, rule=lambda m, k, s, n: (
    m.f[PHASE, k + s - 1, n] == 0))
model.FC_NO_CONTACT = Constraint(model.CONTACTS, model.NODES, rule=lambda m, k, n: (
    (1 - m.c[k]) * normal_force(m, k, n) == 0))
model.FPC = Constraint(model.CONTACTS, model.NODES, rule=lambda m, k, n: (
    normal_force(m, k, n) >= 0))
model.FORM_CLOSURE = Constraint(model.CONTACTS, model.NODES, rule=lambda m, k, n: (
    normal_force(m, k, n) >= m.c[k]))


def _grasp_matrix(m, i, j, n):
    """G_ij = sum_k c_k J_(k,n),i J_(k,n),j over the contacts whose row has both entries."""
    terms = []
    for k in m.CONTACTS:
        row = jac_view(m, PHASE, normal_row(m, k), n)
        if i in row and j in row:
            terms.append(m.c[k] * row[i] * row[j])
    return sum(terms)


def _det(m, n):
    """det G by cofactor expansion along the first row (G symmetric)."""
    (a, b, c) = m.WRENCH
    g = {(i, j): m.G[i, j, n] for i in (a, b, c) for j in (a, b, c)}
    return (g[a, a] * (g[b, b] * g[c, c] - g[b, c] ** 2)
            - g[a, b] * (g[a, b] * g[c, c] - g[a, c] * g[b, c])
            + g[a, c] * (g[a, b] * g[b, c] - g[a, c] * g[b, b]))


model.G = Expression(model.WRENCH, model.WRENCH, model.NODES, rule=_grasp_matrix)
model.det_G = Expression(model.NODES, rule=_det)
model.MATRIX_RANK = Constraint(model.NODES, rule=lambda m, n: m.det_G[n] >= m.tol_det)
model.NUM_CONTACTS = Constraint(rule=lambda m: sum(m.c[k] for k in m.CONTACTS) == m.fingers)
model.NUM_FINGERS = Objective(rule=lambda m: m.fingers)

problem(model, objective="NUM_FINGERS",
        variables=["q", "v", "a", "f", "c", "fingers"],
        constraints=["EOM", "FC_NO_CONTACT", "FC_NO_WRENCH", "FPC", "Q_OBJECT", "V_OBJECT",
                     "A_OBJECT", "NUM_CONTACTS", "FORM_CLOSURE", "MATRIX_RANK"])
