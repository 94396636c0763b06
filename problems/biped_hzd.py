"""TROPIC's planar 7-DOF biped: a periodic HZD gait (catalog B.7, paper Sec. IX-B, Table 3).

Data: data/biped_hzd.dat (imported from Amplify's five-link-tropic.dat; the published
negative leg inertias are kept). Sagittal x-z plane, gravity along -z, one phase on
[0, 25], Hermite-Simpson. Constraint rows: 1-2 stance foot x, z and 3-4 swing foot x, z
(physical, forces f); 5-8 the relative hip and knee angles (virtual constraints);
9-12 the same angles as actuation channels (control inputs, torques f_9..f_12).
Outputs track Bezier curves with PD stabilisation (Kp, Kd from the data), Eq. JpJvBv:
    virtual rows: y_d = B1(tau_v), tau_v = (c q - c q(0)) / (c q(25) - c q(0)) (state clock)
    stance rows:  y_d = B0 (constant), tau_p = (t - t(0)) / (t(25) - t(0)) (time clock)
    gdd_des = y_d'' tau-dot^2 + y_d' tau-ddot - [Kp (y - g_des) + Kd (J v - gd_des)]
enforced by CONA at every node, CONQ and CONV at node 0. The impact closes the gait:
M(q(0)) (v(0) - R v(25)) = J(q(0))^T iota with the relabelling R = GAIT_A.
Objective UHZD: integral of the squared input-row forces (N^2 m^2 s). Published 5.73.
Run: pyomo solve problems/biped_hzd.py data/biped_hzd.dat --solver=ipopt
"""
from math import ceil, pi

from pyomo.environ import Constraint, Expression, Objective, Param, Reals, Set

from pyamplify import amplify_model, first_node, last_node, problem, quadrature
from pyamplify.bezier import bez_value
from pyamplify.crba import M_entry
from pyamplify.tja import jac_view

PHASE, VHC, PHC = 1, 1, 0   # the gait's phase; Bezier labels of the virtual / stance curves

model = amplify_model("biped_hzd")
model.ROW_IDS = Set(ordered=True, initialize=lambda m: sorted({r for _, r in m.CON_ROWS}))
model.vhc_c = Param(model.Q, within=Reals, default=0)        # clock direction c (hip x)
for _name in ("vhc_Kp", "vhc_Kv", "phc_Kp", "phc_Kv"):       # PD gains (1/s^2, 1/s)
    setattr(model, _name, Param(model.ROW_IDS, model.ROW_IDS, within=Reals, default=0))
model.GAIT_COORDS = Set(ordered=True)
model.GAIT_A = Param(model.GAIT_COORDS, model.GAIT_COORDS, within=Reals, default=0)
model.mu = Param(within=Reals)                 # friction coefficient
model.step_length_des = Param(within=Reals)    # m
model.step_time_des = Param(within=Reals)      # s


def stance_rows(m) -> list[int]:
    """Physical rows held by the stance foot (rows 1-2 of the data)."""
    return [r for r in m.CON_P[PHASE] if r <= 2]


# ------------------------------------------------------------------ clocks

def _state_clock(m, x, k):
    return sum(m.vhc_c[j] * x[j, k] for j in m.Q if m.vhc_c[j])


model.vhc_span = Expression(rule=lambda m: _state_clock(m, m.q, last_node(m))
                            - _state_clock(m, m.q, first_node(m)))
model.vhc_taudot = Expression(model.GRID0, rule=lambda m, k: _state_clock(m, m.v, k) / m.vhc_span)
model.vhc_tauddot = Expression(model.GRID0, rule=lambda m, k: _state_clock(m, m.a, k) / m.vhc_span)
model.phc_span = Expression(rule=lambda m: m.t[last_node(m)] - m.t[first_node(m)])


def _clock(m, label, x, k, span):
    """tau(k) = (x(k) - x(0)) / span; exactly 0 at the first node."""
    if k == first_node(m):
        return m.bez_tau[label, 1, k] == 0
    return m.bez_tau[label, 1, k] == (x(k) - x(first_node(m))) / span


model.VHC_CLCK = Constraint(model.GRID0, rule=lambda m, k: _clock(
    m, VHC, lambda k: _state_clock(m, m.q, k), k, m.vhc_span))
model.PHC_CLCK = Constraint(model.GRID0, rule=lambda m, k: _clock(
    m, PHC, lambda k: m.t[k], k, m.phc_span))


# ------------------------------------------------------------------ output tracking

def _feedback(m, kp, kd, rows, r, k):
    """Kp (y - g_des) + Kd (J v - gd_des) of row r (zero gains skipped)."""
    return sum(kp[r, s] * (m.y[PHASE, s, k] - m.g_des[PHASE, s, k])
               + kd[r, s] * (m.yd[PHASE, s, k] - m.gd_des[PHASE, s, k])
               for s in rows if kp[r, s] or kd[r, s])


def _curve(m, label, rows, r, d, k):
    """d-th tau derivative of the curve row that tracks constraint row r (0.0 above degree)."""
    return bez_value(m, label, 1, list(rows).index(r), d, k)


def _times(curve, factor):
    """curve * factor, with the structural zero of a derivative above the degree kept 0."""
    return 0.0 if isinstance(curve, float) and curve == 0 else curve * factor


model.VHC_ROWS = Set(dimen=2, ordered=True, initialize=lambda m: [
    (r, k) for r in m.CON_V[PHASE] for k in m.GRID[PHASE]])
model.PHC_ROWS = Set(dimen=2, ordered=True, initialize=lambda m: [
    (r, k) for r in stance_rows(m) for k in m.GRID[PHASE]])


def _vhc_a(m, r, k):
    rows = m.CON_V[PHASE]
    return m.gdd_des[PHASE, r, k] == (
        _times(_curve(m, VHC, rows, r, 2, k), m.vhc_taudot[k] ** 2)
        + _times(_curve(m, VHC, rows, r, 1, k), m.vhc_tauddot[k])
        - _feedback(m, m.vhc_Kp, m.vhc_Kv, rows, r, k))


def _phc_a(m, r, k):
    rows = stance_rows(m)
    return m.gdd_des[PHASE, r, k] == (
        _times(_curve(m, PHC, rows, r, 2, k), m.phc_span ** -2)
        - _feedback(m, m.phc_Kp, m.phc_Kv, m.CON_P[PHASE], r, k))


model.VHC_Q = Constraint(model.VHC_ROWS, rule=lambda m, r, k: (
    m.g_des[PHASE, r, k] == _curve(m, VHC, m.CON_V[PHASE], r, 0, k)))
model.VHC_V = Constraint(model.VHC_ROWS, rule=lambda m, r, k: (
    m.gd_des[PHASE, r, k] == _times(_curve(m, VHC, m.CON_V[PHASE], r, 1, k), m.vhc_taudot[k])))
model.VHC_A = Constraint(model.VHC_ROWS, rule=_vhc_a)
model.PHC_Q = Constraint(model.PHC_ROWS, rule=lambda m, r, k: (
    m.g_des[PHASE, r, k] == _curve(m, PHC, stance_rows(m), r, 0, k)))
model.PHC_V = Constraint(model.PHC_ROWS, rule=lambda m, r, k: (
    m.gd_des[PHASE, r, k] == _times(_curve(m, PHC, stance_rows(m), r, 1, k), 1 / m.phc_span)))
model.PHC_A = Constraint(model.PHC_ROWS, rule=_phc_a)


# ------------------------------------------------------------------ gait

SWING_X, SWING_Z = 3, 4   # swing-foot rows


def _end(m, row, rate=False):
    return (m.yd if rate else m.y)[PHASE, row, last_node(m)]


def _relabelled(m, x, j):
    """(R x(25))_j with the relabelling R = GAIT_A on the configuration coordinates."""
    return sum(m.GAIT_A[j, c] * x[c, last_node(m)] for c in m.Q if m.GAIT_A[j, c])


def _impact_balance(m, j):
    """M(q(0)) (v(0) - R v(25)) - sum_r J_r(q(0))^T iota_r(25) = 0 over the stance rows."""
    k0 = first_node(m)
    lhs = sum(M_entry(m, j, l_, k0) * (m.v[l_, k0] - _relabelled(m, m.v, l_))
              for l_ in m.Q if M_entry(m, j, l_, k0) is not None)
    impulse = sum(jac_view(m, PHASE, r, k0)[j] * m.iota[PHASE, r, last_node(m)]
                  for r in stance_rows(m) if j in jac_view(m, PHASE, r, k0))
    return lhs - impulse == 0


def _mid_node(m):
    """The middle node of the gait's grid (the ceil(n/2)-th of its n nodes)."""
    return m.GRID[PHASE].at(ceil(len(m.GRID[PHASE]) / 2))


model.T0 = Constraint(rule=lambda m: m.t[first_node(m)] == 0)
model.TF = Constraint(rule=lambda m: (0.25, m.t[last_node(m)], 0.75))
model.STEP_LENGTH = Constraint(rule=lambda m: (0.1, _end(m, SWING_X), 0.5))
model.STEP_HEIGHT = Constraint(rule=lambda m: _end(m, SWING_Z) == 0)
model.WALKING_SPEED = Constraint(rule=lambda m: _end(m, SWING_X) == (
    m.step_length_des / m.step_time_des * m.t[last_node(m)]))
model.THETA_DOT = Constraint(model.GRID0, rule=lambda m, k: m.vhc_taudot[k] >= 0.05)
model.SWING_FOOT_HEIGHT = Constraint(rule=lambda m: m.y[PHASE, SWING_Z, _mid_node(m)] >= 0.1)
model.GROUND_CLEARANCE = Constraint(model.GRID0, rule=lambda m, k: m.y[PHASE, SWING_Z, k] >= 0)
model.STANCE_POSITION_AT_0 = Constraint(model.ROW_IDS, rule=lambda m, r: (
    m.y[PHASE, r, first_node(m)] == 0 if r in stance_rows(m) else Constraint.Skip))
model.SWING_IMPACT_VELX = Constraint(rule=lambda m: (-0.01, _end(m, SWING_X, rate=True), 0.01))
model.SWING_IMPACT_VELZ = Constraint(rule=lambda m: _end(m, SWING_Z, rate=True) <= -0.25)
model.BEZIER_COEFFS = Constraint(model.BEZ_CTL_IDX, rule=lambda m, l_, s, r, c: (
    -5, m.bez_ctls[l_, s, r, c], 5))
model.PERIODICITY_CONSTRAINT_Q = Constraint(model.Q, rule=lambda m, j: (
    m.q[j, first_node(m)] == _relabelled(m, m.q, j) if j > 1 else Constraint.Skip))
model.PERIODICITY_CONSTRAINT_IME = Constraint(model.Q, rule=_impact_balance)


def _f(m, r, k):
    return m.f[PHASE, r, k]


model.PYRAMID_POINT_PLANAR_LB = Constraint(model.GRID0, rule=lambda m, k: (
    -m.mu * _f(m, 2, k) <= _f(m, 1, k)))
model.PYRAMID_POINT_PLANAR_UB = Constraint(model.GRID0, rule=lambda m, k: (
    _f(m, 1, k) <= m.mu * _f(m, 2, k)))
model.NORMAL_FORCE = Constraint(model.GRID0, rule=lambda m, k: _f(m, 2, k) >= 0)
model.V_BNDS = Constraint(model.Q, model.GRID0, rule=lambda m, j, k: (-20, m.v[j, k], 20))
model.A_BNDS = Constraint(model.Q, model.GRID0, rule=lambda m, j, k: (-100, m.a[j, k], 100))
model.FC_BNDS = Constraint(model.PHC_ROWS, rule=lambda m, r, k: (-1000, _f(m, r, k), 1000))
model.F_ZERO = Constraint(model.CON_FGRID, rule=lambda m, i, r, k: (
    m.f[i, r, k] == 0 if r in m.CON_P[i] and r > 2 else Constraint.Skip))
model.U_BNDS = Constraint(model.CON_FGRID, rule=lambda m, i, r, k: (
    (-100, m.f[i, r, k], 100) if r in m.CON_U[i] else Constraint.Skip))
model.U_ZERO = Constraint(model.Q, model.GRID0, rule=lambda m, j, k: m.u[j, k] == 0)
model.TORSO_PX = Constraint(model.GRID0, rule=lambda m, k: (-0.5, m.q[1, k], 0.5))
model.TORSO_PZ = Constraint(model.GRID0, rule=lambda m, k: (0.5, m.q[2, k], 1.25))
model.TORSO_RY = Constraint(model.GRID0, rule=lambda m, k: (-pi / 6, m.q[3, k], pi / 6))
model.HIPS = Constraint([4, 5], model.GRID0, rule=lambda m, j, k: (-pi, m.q[j, k], pi))
model.KNEES = Constraint([6, 7], model.GRID0, rule=lambda m, j, k: (5 * pi / 180, m.q[j, k], pi))


def input_effort(m):
    """Integral of the squared forces of the control-input rows (N^2 m^2 s)."""
    return quadrature(m, lambda m, k: sum(m.f[PHASE, r, k] ** 2 for r in m.CON_U[PHASE]))


model.UHZD = Objective(rule=input_effort)


def _tracked(m, i, r, k) -> bool:
    return r in stance_rows(m) or r in m.CON_V[i]


problem(model, objective="UHZD",
        variables=["t", "q", "v", "a", "u", "f", "iota", "bez_tau", "bez_ctls",
                   "g_des", "gd_des", "gdd_des", "h"],
        constraints=["PHC_CLCK", "PHC_Q", "PHC_V", "PHC_A", "VHC_CLCK", "VHC_Q", "VHC_V", "VHC_A",
                     ("CONA", _tracked),
                     ("CONQ", lambda m, i, r, k: _tracked(m, i, r, k) and k == first_node(m)),
                     ("CONV", lambda m, i, r, k: _tracked(m, i, r, k) and k == first_node(m)),
                     "EOM", "ODE_DEFSTEP", "ODE_DEFQ", "ODE_COLQ", "ODE_DEFV", "ODE_COLV",
                     "ODE_DEFTIME", "ODE_COLTIME", "T0", "TF", "STEP_LENGTH", "STEP_HEIGHT",
                     "WALKING_SPEED", "THETA_DOT", "SWING_FOOT_HEIGHT", "GROUND_CLEARANCE",
                     ("STANCE_POSITION_AT_0", lambda m, r: r == 1),
                     "SWING_IMPACT_VELX", "SWING_IMPACT_VELZ", "BEZIER_COEFFS",
                     "PERIODICITY_CONSTRAINT_Q", "PERIODICITY_CONSTRAINT_IME",
                     "PYRAMID_POINT_PLANAR_LB", "PYRAMID_POINT_PLANAR_UB", "NORMAL_FORCE",
                     "V_BNDS", "A_BNDS", "FC_BNDS", "U_BNDS", "F_ZERO", "U_ZERO",
                     "TORSO_PX", "TORSO_PZ", "TORSO_RY", "HIPS", "KNEES"])
