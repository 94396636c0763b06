"""Build cost of URDF robots: URDF read, model instantiation and NL write at 50 grid points.

Robots: a generated 30-joint tree URDF (random revolute joints, fixed sensor links to
merge; no download needed) and, when the example-robot-data wheel is installed, the UR5
of the arm_reach demo. Problem: problems/arm_reach.py (minimum effort, rest to rest,
joint and torque limits) on 50 trapezoidal grid points (49 steps), data written as a
Pyomo .dat file by pyamplify.robot_from_urdf and read back as `pyomo solve` would.
Writes results/urdf.md and prints a summary. Nothing is solved.
"""
from __future__ import annotations

import datetime
import tempfile
import time
from pathlib import Path

import numpy as np

from benchlib import RESULTS, build_and_write, machine_lines, mean_sd, write_atomic
from pyamplify.amplify_dat import AmplData, write_pyomo_data
from pyamplify.api import PROBLEMS
from pyamplify.errors import DataError
from pyamplify.problem_data import TRAPEZOIDAL, one_phase, param
from pyamplify.urdf import example_robot, robot_from_urdf

REPEATS = 3
OUTPUT = RESULTS / "urdf.md"
GRID_POINTS = 50
TREE_JOINTS = 30


def _inertial(rng: np.random.Generator, mass: float) -> str:
    """A random physical <inertial>: principal moments from second moments, off-centre COM."""
    a, b, c = mass * rng.uniform(0.001, 0.01, size=3)
    ixx, iyy, izz = b + c, a + c, a + b
    x, y, z = rng.normal(scale=0.05, size=3)
    return (f'<inertial><origin xyz="{x} {y} {z}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0" ixz="0" iyz="0"/></inertial>')


def _joint(name: str, kind: str, parent: str, child: str, rng: np.random.Generator) -> str:
    xyz, rpy = rng.normal(scale=0.15, size=3), rng.uniform(-np.pi, np.pi, size=3)
    axis = rng.normal(size=3)
    limit = '<limit lower="-3.1" upper="3.1" effort="200" velocity="5"/>' if kind != "fixed" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>'
            f'<axis xyz="{" ".join(map(str, axis / np.linalg.norm(axis)))}"/>{limit}</joint>')


def tree_urdf(n_joints: int, seed: int = 0) -> str:
    """A random kinematic tree of ``n_joints`` revolute joints; every 5th link carries a
    fixed sensor link with its own mass (merged by robot_from_urdf)."""
    rng = np.random.default_rng(seed)
    parts = ['<link name="world"/>']
    for i in range(1, n_joints + 1):
        parent = "world" if i == 1 else f"link{int(rng.integers(1, i))}"
        parts.append(f'<link name="link{i}">{_inertial(rng, float(rng.uniform(0.5, 3)))}</link>')
        parts.append(_joint(f"joint{i}", "revolute", parent, f"link{i}", rng))
        if i % 5 == 0:
            parts.append(f'<link name="sensor{i}">{_inertial(rng, 0.2)}</link>')
            parts.append(_joint(f"sensor_joint{i}", "fixed", f"link{i}", f"sensor{i}", rng))
    return f'<robot name="tree{n_joints}">{"".join(parts)}</robot>'


def _write_data(robot, path: Path) -> None:
    """The arm_reach task on GRID_POINTS trapezoidal points for ``robot``, as a .dat file."""
    joints = range(1, robot.nq + 1)
    task = [param("duration", {(): 2.0}),
            param("q_final", {(j,): 0.5 for j in joints}),
            param("u_max", {(j,): robot.effort[j - 1] for j in joints})]
    statements = one_phase(GRID_POINTS - 1, "TRAP", TRAPEZOIDAL) + robot.statements() + task
    write_pyomo_data(AmplData(robot.source, statements), path, "dat")


def measure(urdf: Path, workdir: Path) -> dict:
    """Times (s) of one URDF read, data write, instantiation and NL write, and NLP sizes."""
    t0 = time.perf_counter()
    robot = robot_from_urdf(urdf)
    t1 = time.perf_counter()
    data = workdir / "robot.dat"
    _write_data(robot, data)
    t2 = time.perf_counter()
    return {"nq": robot.nq, "read_s": t1 - t0, "data_s": t2 - t1,
            **build_and_write(PROBLEMS / "arm_reach.py", data, workdir)}


def _robots(workdir: Path) -> dict[str, Path]:
    """Label -> URDF path of the benchmarked robots (the UR5 only with example-robot-data)."""
    tree = workdir / f"tree{TREE_JOINTS}.urdf"
    tree.write_text(tree_urdf(TREE_JOINTS))
    robots = {f"generated tree, {TREE_JOINTS} joints": tree}
    try:
        robots["UR5 (example-robot-data), 6 joints"] = example_robot(
            "ur_description/urdf/ur5_robot.urdf")
    except DataError:
        pass
    return robots


def _table(results: dict[str, list[dict]]) -> list[str]:
    lines = ["| robot | joints | grid points | NLP vars / eq / ineq | URDF read [s] | "
             "data write [s] | instantiation [s] | NL write [s] |", "|---" * 8 + "|"]
    for label, runs in results.items():
        first = runs[0]
        times = [mean_sd([r[k] for r in runs]) for k in ("read_s", "data_s", "build_s", "write_s")]
        lines.append(f"| {label} | {first['nq']} | {first['points']} | "
                     f"{' / '.join(map(str, first['sizes']))} | {' | '.join(times)} |")
    return lines


def report(results: dict[str, list[dict]], repeats: int) -> str:
    """The whole results/urdf.md text."""
    import casadi
    import pyomo.version

    from pyamplify import __version__

    versions = {"pyomo": pyomo.version.version, "casadi": casadi.__version__,
                "pyamplify": __version__}
    lines = ["# URDF robots: build cost at 50 grid points", "",
             f"Date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}", ""]
    lines += machine_lines(versions)
    lines += ["", f"Problem: problems/arm_reach.py (minimum effort, rest to rest, joint and torque "
              f"limits from the URDF) on {GRID_POINTS} trapezoidal grid points; {repeats} runs "
              "in one process, mean ± sd. *URDF read* = `robot_from_urdf`; *data write* = the "
              "Pyomo .dat file; *instantiation* = problem file import + `create_instance` from "
              "that file, including the problem statement's presolve; *NL write* = Pyomo's NL "
              "writer (linear presolve off, as in `pyamplify.solve`). The first run of the "
              "first robot also pays for importing yourdfpy. NLP sizes are after the problem "
              "statement's presolve (single-variable rows become bounds). Nothing is solved.", ""]
    return "\n".join(lines + _table(results) + [""])


def run(repeats: int) -> None:
    """Measure each robot ``repeats`` times, write results/urdf.md, print a summary."""
    with tempfile.TemporaryDirectory(prefix="pyamplify-bench-urdf-") as tmp:
        workdir = Path(tmp)
        robots = _robots(workdir)
        print(f"urdf: {len(robots)} robots × {repeats} runs", flush=True)
        results = {label: [measure(path, workdir) for _ in range(repeats)]
                   for label, path in robots.items()}
    write_atomic(OUTPUT, report(results, repeats))
    for label, runs in results.items():
        print(f"  {label}: instantiation {mean_sd([r['build_s'] for r in runs])} s, "
              f"NL write {mean_sd([r['write_s'] for r in runs])} s")
    print(f"  -> {OUTPUT}")


if __name__ == "__main__":
    run(REPEATS)
