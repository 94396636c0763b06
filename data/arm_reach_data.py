"""Regenerate data/arm_reach.dat and data/arm_reach.json (problems/arm_reach.py) from a URDF.

    python data/arm_reach_data.py [OUT_DIR]        # default: data/

Robot: ur5_robot.urdf of the example-robot-data wheel (6 revolute joints, no gripper),
read by pyamplify.robot_from_urdf: robot table, joint limits (Q_LB/Q_UB) and the effort
limits u_max (N m). Grid: N_STEPS Hermite-Simpson steps over DURATION s. Task: rest at
q = 0 to rest at Q_FINAL (rad). Seeds: the smooth step q(t) = Q_FINAL (3 s^2 - 2 s^3),
s = t / DURATION, and its velocity, at the integer grid points.
"""
from __future__ import annotations

import sys
from pathlib import Path

from pyamplify.amplify_dat import AmplData, write_pyomo_data
from pyamplify.problem_data import HERMITE_SIMPSON, one_phase, param
from pyamplify.urdf import dat_header, example_robot, robot_from_urdf

URDF = "ur_description/urdf/ur5_robot.urdf"
N_STEPS = 20
DURATION = 1.5                                # s
Q_FINAL = (1.2, -0.8, 1.0, -0.6, 0.9, 0.4)    # rad, joint order of the URDF's tree


def _seeds(nq: int) -> list:
    """q_seed, v_seed, t_seed of the smooth step at the integer grid points."""
    q, v, t = {}, {}, {}
    for i in range(N_STEPS + 1):
        s = i / N_STEPS
        t[(i,)] = s * DURATION
        for j in range(1, nq + 1):
            q[(j, i)] = Q_FINAL[j - 1] * (3 * s**2 - 2 * s**3)
            v[(j, i)] = Q_FINAL[j - 1] * (6 * s - 6 * s**2) / DURATION
    return [param("q_seed", q, "seeds: smooth step from 0 to q_final"), param("v_seed", v),
            param("t_seed", t)]


def main(out_dir: str | Path = Path(__file__).resolve().parents[1] / "data") -> list[Path]:
    """Write arm_reach.dat and arm_reach.json into ``out_dir``; return their paths."""
    robot = robot_from_urdf(example_robot(URDF))
    nq = robot.nq
    task = [
        param("duration", {(): DURATION}, "task: horizon (s), final configuration (rad), "
                                          "torque limits = URDF efforts (N m)"),
        param("q_final", {(j,): Q_FINAL[j - 1] for j in range(1, nq + 1)}),
        param("u_max", {(j,): robot.effort[j - 1] for j in range(1, nq + 1)}),
    ]
    statements = (one_phase(N_STEPS, "HERM_SIMP", HERMITE_SIMPSON) + robot.statements()
                  + task + _seeds(nq))
    data = AmplData(robot.source, statements)
    header = dat_header("python data/arm_reach_data.py") + [
        f"# Robot from {URDF} (example-robot-data) by pyamplify.robot_from_urdf."]
    out = Path(out_dir)
    return [write_pyomo_data(data, out / "arm_reach.dat", "dat", header),
            write_pyomo_data(data, out / "arm_reach.json", "json")]


if __name__ == "__main__":
    for path in main(*sys.argv[1:2]):
        print(path)
