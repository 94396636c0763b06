"""Scaling of build, NL size and solve with the grid size and the chain length (issue #7.4).

Inputs: none; every data dict is generated here. Robot: a planar serial chain of n revolute
links about z (each LINK_LENGTH m, LINK_MASS kg, COM at mid-link, IZZ = m l^2 / 12, gravity
along -y), hanging at q = 0. Problem: benchmarks/scaling_chain.py (minimum effort, rest to
rest from q = 0 to q_1 = TARGET rad, the other joints 0, in DURATION s; every joint
actuated, no limits) on N trapezoidal steps (TRAP, problem_data.TRAPEZOIDAL); q seeded
linearly from 0 to the target.
Sweep A: n = 4 links, N in STEPS_A. Sweep B: N = 25 steps, n in LINKS_B.
After one untimed warm-up build (first-use imports and caches), per point (REPEATS runs,
one process): build (problem file import + instantiation from the data dict), NL write,
NL file size, NLP sizes (benchlib.build_and_write); then, while affordable (_skip_reason),
an Ipopt solve through pyamplify.solve (status, iterations, solve time).
Outputs: results/scaling.md (machine, both tables, log-log exponents fitted with
numpy.polyfit, interpretation) and a summary on stdout.
"""
from __future__ import annotations

import datetime
import gc
import math
import statistics
import tempfile
from pathlib import Path

import numpy as np

import pyamplify
from benchlib import RESULTS, build_and_write, machine_lines, mean_sd, write_atomic
from pyamplify.amplify_dat import Statement
from pyamplify.problem_data import TRAPEZOIDAL, one_phase
from pyamplify.tree import ROBOT_COLS

REPEATS = 1
OUTPUT = RESULTS / "scaling.md"
PROBLEM = Path(__file__).resolve().parent / "scaling_chain.py"
LINK_LENGTH = 0.5                            # m
LINK_MASS = 1.0                              # kg
GRAVITY_MINUS_Y = (0.0, 0.0, 0.0, 0.0, 9.81, 0.0)
DURATION = 1.0                               # s
TARGET = 0.3                                 # rad, final q_1 (other joints 0)
LINKS_A, STEPS_A = 4, (25, 50, 100, 200)
STEPS_B, LINKS_B = 25, (2, 4, 8, 16, 32, 64)
SOLVE_MAX_S = 60.0                           # no solve after a chain whose solve took longer
SOLVE_MAX_LINKS = 32                         # nor beyond this chain length
QUANTITIES = {"build_s": "build", "write_s": "NL write", "nl_bytes": "NL size",
              "n_vars": "variables", "n_cons": "constraints", "solve_s": "solve",
              "iterations": "iterations"}


def chain_robot(links: int) -> dict:
    """nq, robot table and spat_ag of the planar chain (link i hangs from the end of i - 1)."""
    def row(i: int) -> dict[str, float]:
        base = {c: 0.0 for c in ROBOT_COLS} | {"Q_LB": -math.inf, "Q_UB": math.inf}
        joint = {"PARENT": i - 1, "S_RZ": 1.0}
        offset = {"F_PY": -1.0, "F_TH": LINK_LENGTH} if i > 1 else {}
        mass = {"MASS": LINK_MASS, "M_PY": -1.0, "M_TH": LINK_LENGTH / 2,
                "IZZ": LINK_MASS * LINK_LENGTH**2 / 12}
        return base | joint | offset | mass

    return {"nq": links,
            "robot": {(i, c): v for i in range(1, links + 1) for c, v in row(i).items()},
            "spat_ag": dict(enumerate(GRAVITY_MINUS_Y, start=1))}


def _key(key: tuple):
    """A data-dict index: the label itself for one index, else the tuple."""
    return key[0] if len(key) == 1 else key


def _data_dict(statements: list[Statement]) -> dict:
    """The params and sets of amplify_dat statements as a pyamplify data dict."""
    out = {}
    for s in statements:
        if s.kind == "set":
            lists = {index: [_key(m) for m in members] for index, members in s.members.items()}
            out[s.name] = lists[()] if () in lists else {_key(i): v for i, v in lists.items()}
        else:
            out[s.name] = s.entries[()] if () in s.entries else {
                _key(k): v for k, v in s.entries.items()}
    return out


def chain_data(links: int, steps: int) -> dict:
    """The whole data dict of the scaling_chain problem for ``links`` links, ``steps`` steps."""
    final = {j: TARGET if j == 1 else 0.0 for j in range(1, links + 1)}
    seeds = {"t_seed": {k: DURATION * k / steps for k in range(steps + 1)},
             "h_seed": {("TRAP", k): DURATION / steps for k in range(steps)},
             "q_seed": {(j, k): final[j] * k / steps for j in final for k in range(steps + 1)}}
    return (_data_dict(one_phase(steps, "TRAP", TRAPEZOIDAL)) | chain_robot(links)
            | {"duration": DURATION, "q_final": final} | seeds)


def measure(links: int, steps: int, solve: bool, workdir: Path) -> dict:
    """One run: build and NL write (sizes, bytes, times); the Ipopt solve if ``solve``.

    Collects garbage first, so that no timed section frees the previous point's instances.
    """
    gc.collect()
    data = chain_data(links, steps)
    built = build_and_write(PROBLEM, data, workdir)
    n_vars, n_eq, n_ineq = built["sizes"]
    out = built | {"n_vars": n_vars, "n_cons": n_eq + n_ineq}
    if solve:
        r = pyamplify.solve(problem=PROBLEM, data=data)
        out |= {"status": r.status, "iterations": r.iterations, "solve_s": r.solve_s,
                "objective": r.objective, "versions": r.versions}
    return out


def _skip_reason(links: int, last_solve_s: float | None) -> str | None:
    """Why a point is not solved, from its chain length and the previous solve (None: it is)."""
    if last_solve_s is not None and last_solve_s > SOLVE_MAX_S:
        return (f"not solved: the previous chain's solve took {last_solve_s:.0f} s "
                f"> {SOLVE_MAX_S:g} s")
    if links > SOLVE_MAX_LINKS:
        return f"not solved: more than {SOLVE_MAX_LINKS} links"
    return None


def _mean(runs: list[dict], key: str) -> float | None:
    xs = [r[key] for r in runs if r.get(key) is not None]
    return statistics.fmean(xs) if xs else None


def sweep(points: list[tuple[int, int]], repeats: int, workdir: Path,
          done: dict) -> dict[tuple[int, int], dict]:
    """Runs per (links, steps) point, in order, reusing ``done``; solves while affordable."""
    out, last_solve_s = {}, None
    for links, steps in points:
        if (links, steps) not in done:
            skip = _skip_reason(links, last_solve_s)
            runs = [measure(links, steps, skip is None, workdir) for _ in range(repeats)]
            done[links, steps] = {"runs": runs, "skip": skip}
            print(f"  n = {links}, N = {steps}: build {mean_sd([r['build_s'] for r in runs])} s, "
                  f"solve {skip or mean_sd([r['solve_s'] for r in runs]) + ' s'}", flush=True)
        out[links, steps] = done[links, steps]
        solve_s = _mean(out[links, steps]["runs"], "solve_s")
        last_solve_s = last_solve_s if solve_s is None else solve_s
    return out


def exponents(results: dict[tuple[int, int], dict], axis: int,
              tail: int | None = None) -> dict[str, float | None]:
    """Slope of log(quantity) on log(links) (axis 0) or log(steps) (axis 1), per quantity,
    over the points that have the quantity (only the last ``tail`` of them if given)."""
    fits = {}
    for key in QUANTITIES:
        pts = [(p[axis], _mean(r["runs"], key)) for p, r in results.items()]
        pts = [(x, y) for x, y in pts if y is not None and y > 0][-(tail or 0):]
        fits[key] = (float(np.polyfit(np.log([x for x, _ in pts]), np.log([y for _, y in pts]),
                                      1)[0]) if len(pts) >= 2 else None)
    return fits


def _row(links: int, steps: int, point: dict) -> str:
    runs, first = point["runs"], point["runs"][0]
    if point["skip"]:
        solved = [point["skip"], "", "", ""]
    else:
        statuses = "/".join(sorted({r["status"] for r in runs}))
        solved = [mean_sd([r["solve_s"] for r in runs]), str(first["iterations"]), statuses,
                  f"{first['objective']:.6g}"]
    cells = [str(links), str(steps), str(first["points"]), " / ".join(map(str, first["sizes"])),
             f"{first['nl_bytes']:,}", mean_sd([r["build_s"] for r in runs]),
             mean_sd([r["write_s"] for r in runs]), *solved]
    return "| " + " | ".join(cells) + " |"


def _table(results: dict[tuple[int, int], dict]) -> list[str]:
    head = ("| links n | steps N | grid points | NLP vars / eq / ineq | NL file [bytes] | "
            "build [s] | NL write [s] | solve [s] | iterations | status | objective |")
    return [head, "|---" * 11 + "|"] + [_row(n, s, p) for (n, s), p in results.items()]


def _exponent_line(label: str, fits: dict[str, float | None]) -> str:
    parts = [f"{name} {fits[k]:.2f}" for k, name in QUANTITIES.items() if fits[k] is not None]
    return f"- {label}: " + ", ".join(parts)


def _interpretation(fit_a: dict, fit_b: dict, last_b: dict) -> list[str]:
    per_iteration = fit_b["solve_s"] - fit_b["iterations"]
    per_iteration_last = last_b["solve_s"] - last_b["iterations"]
    return [
        f"- Fixed n = {LINKS_A}: NL size ∝ N^{fit_a['nl_bytes']:.2f}, NL write ∝ "
        f"N^{fit_a['write_s']:.2f}, build ∝ N^{fit_a['build_s']:.2f} (1 expected: every grid "
        "point carries the same dynamics; the problem file import is a fixed part of the "
        f"build); solve ∝ N^{fit_a['solve_s']:.2f}, lowered by the fixed solver start-ups and "
        f"an iteration count that varies (∝ N^{fit_a['iterations']:.2f}).",
        f"- Fixed N = {STEPS_B}: the NLP grows linearly with n (variables ∝ "
        f"n^{fit_b['n_vars']:.2f}), its expressions faster: NL size ∝ n^{fit_b['nl_bytes']:.2f}"
        f" over n = {LINKS_B[0]}-{LINKS_B[-1]} and n^{last_b['nl_bytes']:.2f} between the last "
        f"two chains, build ∝ n^{fit_b['build_s']:.2f} ({last_b['build_s']:.2f}), NL write ∝ "
        f"n^{fit_b['write_s']:.2f} ({last_b['write_s']:.2f}): the n² CRBA/RNEA terms of a "
        "serial chain take over only on long chains, short ones are dominated by the O(n) rest.",
        f"- Solve ∝ n^{fit_b['solve_s']:.2f} over the solved chains "
        f"(n^{last_b['solve_s']:.2f} between the last two): iterations ∝ "
        f"n^{fit_b['iterations']:.2f} ({last_b['iterations']:.2f}) times a time per iteration "
        f"∝ n^{per_iteration:.2f} ({per_iteration_last:.2f}), which grows with the expression "
        "graphs; the EOM rows couple all joints of a grid point.",
    ]


def report(res_a: dict, res_b: dict, repeats: int, versions: dict[str, str]) -> str:
    """The whole results/scaling.md text."""
    fit_a, fit_b, last_b = exponents(res_a, 1), exponents(res_b, 0), exponents(res_b, 0, 2)
    lines = ["# Scaling: build, NL size and solve against grid size and chain length", "",
             f"Date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}", ""]
    lines += machine_lines(versions)
    lines += ["", f"Problem: benchmarks/scaling_chain.py, a planar chain of n revolute links "
              f"({LINK_LENGTH} m, {LINK_MASS} kg, COM at mid-link, IZZ = m l²/12, gravity "
              f"along -y) from rest hanging at q = 0 to rest at q_1 = {TARGET} rad (others 0) "
              f"in {DURATION} s, minimum effort, every joint actuated, no limits; N trapezoidal "
              "steps (N + 1 grid points); q seeded linearly. "
              f"{repeats} run(s) per point in one process after one untimed warm-up build "
              "(mean ± sd; sd 0 for one run). "
              "*build* = problem file import + instantiation from the generated data dict "
              "(with the problem statement's presolve); *NL write* = Pyomo's NL writer (linear "
              "presolve off); *solve* = `pyamplify.solve`'s solve time (the Ipopt subprocess "
              "with its start-up and reading the solution back; that call builds and writes "
              "again, not counted here). NLP sizes are the NL file's.", "",
              f"## Sweep A: n = {LINKS_A} links, N = {', '.join(map(str, STEPS_A))}", ""]
    lines += _table(res_a)
    lines += ["", f"## Sweep B: N = {STEPS_B} steps, n = {', '.join(map(str, LINKS_B))}", "",
              f"Solved while the previous chain's solve took at most {SOLVE_MAX_S:g} s and "
              f"n ≤ {SOLVE_MAX_LINKS}; build and NL write for every n.", ""]
    lines += _table(res_b)
    lines += ["", "## Fitted exponents (slope of log y on log x, numpy.polyfit)", "",
              _exponent_line("against N (sweep A)", fit_a),
              _exponent_line("against n (sweep B; solve and iterations over the solved "
                             "points only)", fit_b),
              _exponent_line("against n, last two points of sweep B only", last_b),
              "", "## Interpretation", ""]
    return "\n".join(lines + _interpretation(fit_a, fit_b, last_b) + [""])


def run(repeats: int) -> None:
    """Run both sweeps ``repeats`` times per point, write results/scaling.md, print a summary."""
    print(f"scaling: sweep A (n = {LINKS_A}, N = {STEPS_A}), sweep B (N = {STEPS_B}, "
          f"n = {LINKS_B}), {repeats} run(s) per point", flush=True)
    done: dict = {}
    with tempfile.TemporaryDirectory(prefix="pyamplify-bench-scaling-") as tmp:
        build_and_write(PROBLEM, chain_data(LINKS_B[0], STEPS_B), Path(tmp))  # warm-up, untimed
        res_a = sweep([(LINKS_A, s) for s in STEPS_A], repeats, Path(tmp), done)
        res_b = sweep([(n, STEPS_B) for n in LINKS_B], repeats, Path(tmp), done)
    versions = next(r["versions"] for p in done.values() for r in p["runs"] if "versions" in r)
    write_atomic(OUTPUT, report(res_a, res_b, repeats, versions))
    print(f"  -> {OUTPUT}")


if __name__ == "__main__":
    run(REPEATS)
