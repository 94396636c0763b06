"""The three biped demos (catalog B.5-B.7): Amplify's objectives from the published seeds
with Ipopt's default options, plus the physics each problem states."""
import json
import subprocess
import sys
from math import pi
from pathlib import Path

import numpy as np
import pytest
from pyomo.environ import value

import pyamplify
from pyamplify.demos import PUBLISHED
from paths import pyomo_cli_objective  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
# Amplify's post-presolve sizes (benchmark.csv); the minimal-coordinate and floating-base
# walkers reach them exactly, the HZD gait does not (see test_biped_hzd).
PAPER_SIZES = {"five_link": (266, 212, 2), "five_link_phc": (326, 300, 2)}


@pytest.fixture(scope="module")
def five_link():
    return pyamplify.solve("five_link")


@pytest.fixture(scope="module")
def five_link_phc():
    return pyamplify.solve("five_link_phc")


@pytest.mark.parametrize("demo", sorted(PAPER_SIZES))
def test_walkers_reproduce_objective_and_sizes(demo, request):
    r = request.getfixturevalue(demo)
    assert r.status == "optimal"
    assert r.objective == pytest.approx(PUBLISHED[demo], rel=1e-5)
    assert (r.n_vars, r.n_eq, r.n_ineq) == PAPER_SIZES[demo]
    assert r.max_violation < 1e-8


def test_five_link_step(five_link):
    """The swing foot lands 0.5 m ahead; relabelled heel strike; momentum conserved."""
    m = five_link.instance
    assert value(m.y[1, 1, 6]) == pytest.approx(0.5, abs=1e-9)
    assert value(m.y[1, 2, 6]) == pytest.approx(0.0, abs=1e-9)
    q6, q7 = five_link.trajectory["q"][:, 6], five_link.trajectory["q"][:, 7]
    A = np.array([[value(m.GAIT_A[i, j]) for j in m.Q] for i in m.Q])
    np.testing.assert_allclose(q7, A @ q6, atol=1e-9)
    for j in m.Q:
        assert value(m.CONSV_ANG_MOM[j].body) == pytest.approx(0.0, abs=1e-8)
    assert np.all(np.abs(five_link.trajectory["u"][0]) < 1e-12)  # unactuated ankle


def test_five_link_phc_stance(five_link_phc):
    """The stance ankle stays at the origin; the impact leaves the velocity unchanged."""
    m = five_link_phc.instance
    for k in m.GRID[1]:
        assert abs(value(m.yd[1, 1, k])) < 1e-8 and abs(value(m.yd[1, 2, k])) < 1e-8
    assert abs(value(m.y[1, 1, 0])) < 1e-9 and abs(value(m.y[1, 2, 0])) < 1e-9
    v = five_link_phc.trajectory["v"]
    np.testing.assert_allclose(v[:, 6], v[:, 5], atol=1e-7)
    assert max(abs(value(m.iota[2, r, 6])) for r in (1, 2)) < 1e-6


def test_pyomo_cli_and_run_json_routes(tmp_path):
    objective = pyomo_cli_objective(tmp_path, "five_link", "UTOT", "--solver=ipopt")
    assert objective == pytest.approx(PUBLISHED["five_link"], rel=1e-5)
    proc = subprocess.run([sys.executable, "-m", "pyamplify.cli", "run", "five_link_phc",
                           "--data", str(ROOT / "data" / "five_link_phc.json"), "--json"],
                          check=True, capture_output=True, text=True)
    record = json.loads(proc.stdout.strip().splitlines()[-1])
    assert record["objective"] == pytest.approx(PUBLISHED["five_link_phc"], rel=1e-5)


def test_biped_hzd():
    """TROPIC's HZD gait: objective, friction, clock and periodicity.

    NLP sizes: 2396 / 2382 / 208 here against AMPL's 2345 / 2331 / 206 after its presolve.
    """
    r = pyamplify.solve("biped_hzd")
    assert r.status == "optimal"
    assert r.objective == pytest.approx(PUBLISHED["biped_hzd"], rel=1e-5)
    assert r.max_violation < 1e-6
    m = r.instance
    for k in m.GRID0:
        fx, fz = value(m.f[1, 1, k]), value(m.f[1, 2, k])
        assert fz >= -1e-8 and abs(fx) <= 0.6 * fz + 1e-8
        assert value(m.vhc_taudot[k]) >= 0.05 - 1e-8
        assert all(abs(value(m.f[1, r, k])) <= 100 + 1e-8 for r in m.CON_U[1])
    q = r.trajectory["q"]
    A = np.array([[value(m.GAIT_A[i, j]) for j in m.Q] for i in m.Q])
    np.testing.assert_allclose(q[1:, 0], (A @ q[:, -1])[1:], atol=1e-7)
    assert 0.25 - 1e-8 <= value(m.t[25]) <= 0.75 + 1e-8
    assert value(m.y[1, 3, 25]) == pytest.approx(0.4 * value(m.t[25]), abs=1e-8)
    assert np.all(q[2] <= pi / 6 + 1e-8)
