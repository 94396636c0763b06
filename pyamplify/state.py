"""State (paper Sec. II, Fig. 1 "State"): generalized coordinates and their derivatives.

Reads: nq; GRID[0] (grid); robot[i, 'Q_LB'|'Q_UB'] (tree/spatial data, joint limits);
       seeds q_seed, v_seed, a_seed, u_seed (Params, default 0).
Provides:
    Q               joint indices 1..nq (q order)
    q[j, k]         generalized coordinates (rad or m), bounded by Q_LB/Q_UB
    v[j, k]         generalized velocities q-dot (rad/s or m/s)
    a[j, k]         generalized accelerations q-ddot (rad/s^2 or m/s^2)
    u[j, k]         generalized inputs (N m or N)
Helper: ``state(m, i, k)``, coordinate i of the state x = (q, v) (AMPL's defined variable x).
"""
from __future__ import annotations

import math

from pyomo.environ import NonNegativeIntegers, Param, Reals, Set, Var


def _q_bounds(m, j, k):
    lo, hi = float(m.robot[j, "Q_LB"]), float(m.robot[j, "Q_UB"])
    return (None if math.isinf(lo) else lo, None if math.isinf(hi) else hi)


def seeded_var(m, name: str, *index, **var_options) -> None:
    """Declare Var <name> over ``index`` with initial values from Param <name>_seed (default 0).

    Data files cannot initialise variables, so seeds are Params (``var x := ...`` of an
    Amplify file becomes ``param x_seed``).
    """
    setattr(m, f"{name}_seed", Param(*index, default=0, within=Reals))
    setattr(m, name, Var(*index, initialize=lambda m, *ix: getattr(m, f"{name}_seed")[ix],
                         **var_options))


def state(m, i: int, k):
    """State coordinate i of x = (q, v) at grid point k."""
    n = int(m.nq)
    return m.q[i, k] if i <= n else m.v[i - n, k]


def declare_dimension(m) -> None:
    """Declare nq and Q (needed by the robot table before the variables)."""
    m.nq = Param(within=NonNegativeIntegers)
    m.Q = Set(initialize=lambda m: range(1, int(m.nq) + 1), ordered=True)


def declare(m) -> None:
    """Declare the decision variables q, v, a, u on Q x GRID[0]."""
    seeded_var(m, "q", m.Q, m.GRID0, bounds=_q_bounds)
    for name in ("v", "a", "u"):
        seeded_var(m, name, m.Q, m.GRID0)
