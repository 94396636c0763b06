"""Spot 120-degree twist jump (catalog B.10-B.12): the three tableaux from the published
seeds with Ipopt's default options.

Each variant solves in well under two minutes here, so all three run in CI. Ipopt 3.14
reaches local optima other than Amplify's (Ipopt 3.12.13; NEOS's 3.14.12 found others
again: obj2 13234.98 COL3, 13041.07 RK1, 14278.83 RK4), so obj2 is checked against the
spread of published local optima (5 %) and the solution against the problem's physics.
"""
from math import pi

import numpy as np
import pytest
from pyomo.environ import value

import pyamplify

# paper obj2 and Amplify's post-presolve sizes (benchmark.csv)
PAPER = {"col3": (13250.85, (14854, 14228, 480)), "rk1": (13087.32, (3706, 3080, 480)),
         "rk4": (13343.08, (14836, 14210, 480))}


@pytest.fixture(scope="module", params=sorted(PAPER))
def spot(request):
    return request.param, pyamplify.solve(f"spot_jump_{request.param}")


def test_spot_solves_to_a_local_optimum_of_the_published_size(spot):
    variant, r = spot
    obj2, sizes = PAPER[variant]
    assert r.status == "optimal"
    assert r.max_violation <= 1e-6
    assert (r.n_vars, r.n_eq, r.n_ineq) == sizes
    assert r.reported["obj2"] == pytest.approx(obj2, rel=0.05)
    assert r.to_json()["obj2"] == r.reported["obj2"]
    # obj1 - obj2: the stage nodes' terms and the seeded forces of node 50 (0.02 * 4 * 55^2)
    assert r.objective - r.reported["obj2"] >= 242.0 - 1e-6


def test_spot_jump_physics(spot):
    _, r = spot
    m = r.instance
    q = r.trajectory["q"]
    assert q[5, -1] == pytest.approx(2 * pi / 3, abs=1e-8)        # base yaw turned 120 deg
    np.testing.assert_allclose(r.trajectory["v"][:, [0, -1]], 0, atol=1e-8)
    for k in m.STEP_NODES:
        forces = [value(m.f[1, row, k]) for row in m.ROW_IDS]
        if k in m.SWING_NODES:
            assert max(map(abs, forces)) <= 1e-8
            continue
        for n in m.F_N:  # friction pyramid and foot at rest
            fz = value(m.f[1, n, k])
            assert fz >= -1e-8
            assert all(abs(value(m.f[1, n - t, k])) <= value(m.mu_lin) * fz + 1e-6 for t in (1, 2))
        assert max(abs(value(m.yd[1, row, k])) for row in m.ROW_IDS) <= 1e-7
    for (s, i) in m.ODE_STEPS:  # Ipopt relaxes bounds by bound_relax_factor = 1e-8
        assert 0.02 - 2e-8 <= value(m.h[s, i]) <= 0.1 + 2e-8
