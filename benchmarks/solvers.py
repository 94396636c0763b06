"""Solver comparison on the time-optimal kinematic car (the paper's Figure 4 text).

Runs ``pyamplify run kinematic_car --solver NAME --json`` for every program of the
portfolio with its default options; writes results/solvers.md (status, objective,
iterations, wall time per solver, next to the paper's solvers) and two figures of the
Ipopt solution: results/kinematic_car_path.png (path with headings) and
results/kinematic_car_inputs.png (wheel speeds).
"""
from __future__ import annotations

import datetime
from collections import Counter

from benchlib import RESULTS, DemoRuns, machine_lines, mean_sd, run_demo, write_atomic
from pyamplify.demos import PUBLISHED
from pyamplify.solvers.portfolio import SOLVERS

REPEATS = 3
DEMO = "kinematic_car"
# label -> `pyamplify run` arguments of the runs with one non-default option
WITH_OPTION = {"uno (preset=ipopt)": ("--solver", "uno", "-o", "preset=ipopt")}
OUTPUT = RESULTS / "solvers.md"
PATH_PNG, INPUTS_PNG = RESULTS / "kinematic_car_path.png", RESULTS / "kinematic_car_inputs.png"

#: The paper (Sec. IX, Fig. 4 text; Amplify's benchmark.csv for the objectives): solver,
#: outcome, objective, mean ± sd wall time over 10 trials.
PAPER = [
    ("conopt", "converged", "1.9590243219206969", "0.35 ± 0.03"),
    ("Gurobi", "converged", "1.959024382921443", "3.85 ± 0.09"),
    ("Ipopt 3.12.13", "converged (204 iterations)", "1.9589704802783663", "0.94 ± 0.06"),
    ("LOQO", "converged", "1.9589703821413573", "0.30 ± 0.18"),
    ("filter", "failure", "–", "–"),
    ("Knitro", "no result", "–", "–"),
    ("Lancelot", "failure", "–", "–"),
    ("MINOS", "infeasible", "–", "–"),
    ("Snopt", "infeasible", "–", "–"),
]


def _status(runs: DemoRuns) -> str:
    counts = Counter(r.record["status"] if r.record else f"no result ({r.error})"
                     for r in runs.runs)
    return ", ".join(f"{status} {n}/{len(runs.runs)}" for status, n in counts.most_common())


def _row(label: str, runs: DemoRuns) -> str:
    """One table row: solver, version, status, objective, difference, iterations, times."""
    records = runs.records
    if not records:
        return f"| {label} | | {_status(runs)} | | | | | |"
    first = records[0]
    objective = first["objective"]
    diff = (objective - PUBLISHED[DEMO]) / PUBLISHED[DEMO] if objective is not None else None
    cells = [label, first["versions"].get(label.split()[0], "?"), _status(runs),
             "n/a" if objective is None else f"{objective:.10g}",
             "n/a" if diff is None else f"{diff:.1e}",
             str(first["iterations"] if first["iterations"] is not None else "n/a"),
             "n/a" if objective is None else f"{first['max_violation']:.1e}",
             mean_sd([r["total_s"] for r in records])]
    return "| " + " | ".join(cells) + " |"


def _plots(result) -> None:
    """The path with headings and the wheel inputs of one solve (Agg backend)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    inst, traj = result.instance, result.trajectory
    x, y, heading, t = traj["q"][0], traj["q"][1], traj["q"][2], traj["t"]
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(x, y, "-", color="tab:blue", label="axle midpoint")
    arrow = 0.08  # heading arrows of 8 cm, in data units
    ax.quiver(x, y, arrow * np.cos(heading), arrow * np.sin(heading), angles="xy",
              scale_units="xy", scale=1, color="tab:orange", width=0.005, label="heading")
    ax.plot(x[0], y[0], "o", ms=14, mfc="none", color="tab:red", label="start")
    ax.plot(x[-1], y[-1], "o", ms=14, mfc="none", color="tab:green", label="goal")
    ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", xlim=(-0.45, 0.55),
           ylim=(-0.95, 0.15), title=f"kinematic car, t_f = {result.objective:.6f} s (Ipopt)")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(PATH_PNG, dpi=120)
    fig, ax = plt.subplots(figsize=(6, 3.2))
    for name, label in (("u_L", "left wheel"), ("u_R", "right wheel")):
        values = [getattr(inst, name)[k].value for k in inst.GRID0]
        ax.step(t, values, where="post", label=label)
        ax.plot(t, values, "k.", ms=4)
    ax.set(xlabel="t [s]", ylabel="wheel speed [rad/s]", title="inputs (dots: grid points)")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(INPUTS_PNG, dpi=120)
    plt.close("all")


def _report(rows: dict[str, DemoRuns], repeats: int) -> str:
    versions = next((r.records[0]["versions"] for r in rows.values() if r.records), {})
    lines = ["# Solver comparison: time-optimal kinematic car (paper Sec. IX, Fig. 4)", "",
             f"Date: {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}",
             "", *machine_lines(versions), "",
             f"Each solver ran {repeats} times with its default options, each run in a fresh "
             f"`python -m pyamplify.cli run {DEMO} --solver NAME --json --tee` process, "
             "from the data file's seed (everything 0). Wall time = the whole "
             "`pyamplify.solve()` call (build, NL write, solver subprocess). Objective, "
             "iterations and violation are those of the first run; difference = relative to "
             f"Amplify's Ipopt objective {PUBLISHED[DEMO]!r}. A solver failure (AMPL code "
             "5xx, Pyomo's internalSolverError) returns no point: objective n/a.", "",
             "| solver | version | status | objective | difference | iterations | "
             "max violation | wall time [s] |", "|---|---|---|---|---|---|---|---|"]
    lines += [_row(name, runs) for name, runs in rows.items() if name in SOLVERS]
    lines += ["", "## With one non-default option", "",
              "Not part of the default-options comparison above: the option a user of that "
              "solver would set for a problem seeded at zero (Uno's interior-point preset "
              "instead of its default filter-SQP preset, whose first QP is infeasible at the "
              "zero seed).", "", "| solver | version | status | objective | difference | "
              "iterations | max violation | wall time [s] |", "|---|---|---|---|---|---|---|---|"]
    lines += [_row(name, runs) for name, runs in rows.items() if name not in SOLVERS]
    lines += ["", "## Paper (AMPL, same NLP: 391 variables, 341 equalities)", "",
              "| solver | outcome | objective | wall time [s] |", "|---|---|---|---|"]
    lines += [f"| {s} | {o} | {obj} | {w} |" for s, o, obj, w in PAPER]
    lines += ["", f"![path]({PATH_PNG.name})", "", f"![inputs]({INPUTS_PNG.name})", ""]
    return "\n".join(lines)


def run(repeats: int) -> None:
    """Run every solver ``repeats`` times on the car; write the report and the figures."""
    import pyamplify

    rows = {}
    runs = {name: ("--solver", name) for name in SOLVERS} | WITH_OPTION
    for label, extra in runs.items():
        rows[label] = DemoRuns(DEMO, [run_demo(DEMO, extra=extra) for _ in range(repeats)])
        print(f"  {label}: {_status(rows[label])}", flush=True)
    _plots(pyamplify.solve(DEMO))
    write_atomic(OUTPUT, _report(rows, repeats))
    print(f"wrote {OUTPUT}, {PATH_PNG.name}, {INPUTS_PNG.name}")
