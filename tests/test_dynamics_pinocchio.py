"""pyamplify.dynamics against the Pinocchio oracle (tests/oracle.py).

Tolerance: rtol = 1e-9 plus an absolute floor atol = 1e-9 * scale with
scale = max(1, ||M_pin||_F, ||b_pin||_2), so entries that are structurally zero (or
cancel) are compared against the size of the whole dynamics, not against themselves.
"""
from __future__ import annotations

import numpy as np
import pytest

import oracle

pyamplify = pytest.importorskip("pyamplify")
if not hasattr(pyamplify, "dynamics"):
    pytest.skip("pyamplify.dynamics(data, q, v) is not implemented yet", allow_module_level=True)

RTOL = 1e-9
RANDOM_SEEDS = range(5)
N_BODIES = 7
N_STATES = 3


def to_pyomo_data(robot: oracle.Robot, spat_ag: tuple[float, ...]) -> dict:
    """Return the Pyomo data dict {"nq", "robot": {(i, col): value}, "spat_ag": {1..6: value}} (1-based)."""
    return {
        "nq": len(robot),
        "robot": {(i, col): robot[i][col] for i in sorted(robot) for col in oracle.ROBOT_COLS},
        "spat_ag": {k: float(a) for k, a in enumerate(spat_ag, start=1)},
    }


def random_states(seed: int, nq: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Return N_STATES random (q, v): q uniform in [-pi, pi] (rad or m), v standard normal."""
    rng = np.random.default_rng(1000 + seed)
    return [(rng.uniform(-np.pi, np.pi, nq), rng.normal(size=nq)) for _ in range(N_STATES)]


def cases() -> list[tuple[str, oracle.Robot, tuple[float, ...], int]]:
    """Return (id, robot, spat_ag, state seed): the demo robots and random trees under tilted gravity."""
    demos = [(name, robot, spat_ag) for name, (robot, spat_ag) in oracle.DEMO_ROBOTS.items()]
    spat_ag = (0.0, 0.0, 0.0, 1.5, 9.81, -0.5)
    randoms = [
        (f"random{seed}", oracle.random_robot(np.random.default_rng(seed), N_BODIES), spat_ag)
        for seed in RANDOM_SEEDS
    ]
    return [(*case, k) for k, case in enumerate(demos + randoms)]


CASES = cases()


@pytest.mark.parametrize(("name", "robot", "spat_ag", "state_seed"), CASES, ids=[c[0] for c in CASES])
def test_dynamics_match_pinocchio(
    name: str, robot: oracle.Robot, spat_ag: tuple[float, ...], state_seed: int
) -> None:
    model = oracle.pinocchio_model(robot, spat_ag)
    data = to_pyomo_data(robot, spat_ag)
    for q, v in random_states(state_seed, len(robot)):
        mass_pin, bias_pin = oracle.pin_dynamics(model, q, v)
        mass, bias = pyamplify.dynamics(data, q, v)
        atol = 1e-9 * max(1.0, np.linalg.norm(mass_pin), np.linalg.norm(bias_pin))
        np.testing.assert_allclose(mass, mass_pin, rtol=RTOL, atol=atol, err_msg=f"{name} M, q={q}")
        np.testing.assert_allclose(bias, bias_pin, rtol=RTOL, atol=atol, err_msg=f"{name} b, q={q}, v={v}")
