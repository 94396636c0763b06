"""A demo table against one of the paper's tables: objective, iterations, NLP size, wall time.

``run_table(Table(...), repeats)`` runs each demo in fresh ``pyamplify run`` processes,
writes results/<name>.md and prints a short summary (used by optimtraj.py, bipeds.py).
"""
from __future__ import annotations

import datetime
from collections import Counter
from dataclasses import dataclass

from benchlib import (RESULTS, DemoRuns, machine_lines, mean_sd, run_demos, solver_startup,
                      write_atomic)
from pyamplify.demos import PUBLISHED



@dataclass(frozen=True)
class Paper:
    """A row of a paper table (Amplify): wall time in seconds, sizes (vars, eq, ineq)."""

    label: str
    objective: float
    time_mean: float
    time_sd: float
    iterations: int
    sizes: tuple[int, int, int]


@dataclass(frozen=True)
class Table:
    """A benchmark against one paper table: results/<name>.md, its title and the rows."""

    name: str
    title: str
    source: str          # e.g. "paper Table 2"
    paper: dict[str, Paper]

WALL_TIME = (
    "Wall time here: *build* = problem file import + instantiation from the data file; "
    "*NL write* = Pyomo writing the .nl file; *solve* = the solver subprocess including its "
    "start-up and reading the .sol file back (Pyomo first runs `ipopt --version`, then "
    "`ipopt stub -AMPL`; `ipopt` is a Python console script that imports casadi, so each is a "
    "fresh interpreter); "
    "*total* = the whole `pyamplify.solve()` call (build + NL write + solve). The start of the "
    "`pyamplify run` process itself (interpreter, Pyomo import) is excluded from *total* and "
    "shown separately. The paper's time is AMPL elapsed + solver elapsed time.")


def _status(demo: DemoRuns) -> str:
    """Run outcomes with counts, e.g. ``optimal 10/10``."""
    counts = Counter(r.record["status"] if r.record else "failed" for r in demo.runs)
    return ", ".join(f"{status} {n}/{len(demo.runs)}" for status, n in counts.most_common())


def _objective(objective: float | None) -> str:
    """The objective to 10 significant digits."""
    return "n/a" if objective is None else f"{objective:.10g}"


def _relative_difference(name: str, objective: float | None) -> str:
    """(objective − published) / |published| against Amplify's full-precision objective."""
    published = PUBLISHED.get(name)
    if objective is None or published is None:
        return "n/a"
    return f"{(objective - published) / abs(published):.2e}"


def _times(demo: DemoRuns, key: str) -> str:
    """mean ± sd of one ``*_s`` key of the JSON records."""
    return mean_sd([r.get(key) for r in demo.records])


def _rows(demo: DemoRuns, paper: Paper) -> list[tuple[str, str, str]]:
    """(quantity, this run, paper) rows of a demo that produced at least one record."""
    first = demo.records[0]
    objective = first["objective"]
    sizes = " / ".join(str(first[k]) for k in ("n_vars", "n_eq", "n_ineq"))
    violation = max((r["max_violation"] for r in demo.records
                     if r.get("max_violation") is not None), default=None)
    return [
        ("objective", _objective(objective),
         f"{paper.objective:g} ({PUBLISHED.get(demo.demo, 'n/a')})"),
        ("relative objective difference", _relative_difference(demo.demo, objective), ""),
        ("status", _status(demo), ""),
        ("iterations", str(first["iterations"]), str(paper.iterations)),
        ("wall time total [s]", _times(demo, "total_s"), f"{paper.time_mean} ± {paper.time_sd}"),
        ("&nbsp;&nbsp;build [s]", _times(demo, "build_s"), ""),
        ("&nbsp;&nbsp;NL write [s]", _times(demo, "write_s"), ""),
        ("&nbsp;&nbsp;solve (solver subprocess) [s]", _times(demo, "solve_s"), ""),
        ("&nbsp;&nbsp;&nbsp;&nbsp;of which Ipopt's own time [s]",
         mean_sd([r.ipopt_s for r in demo.runs if r.record]), ""),
        ("`pyamplify run` process, not in total [s]",
         mean_sd([r.process_s for r in demo.runs if r.record]), ""),
        ("NLP vars / eq / ineq", sizes, " / ".join(map(str, paper.sizes))),
        ("max violation (worst run)", "n/a" if violation is None else f"{violation:.2e}", ""),
    ]


def _failures(demo: DemoRuns) -> list[str]:
    """Markdown lines naming the distinct reasons of failed runs."""
    reasons = Counter(r.error for r in demo.runs if r.record is None)
    return [f"- failed runs ({n}×): {reason}" for reason, n in reasons.items()]


def demo_section(table: Table, demo: DemoRuns) -> list[str]:
    """The markdown section of one demo: a table next to the paper, or why there is none."""
    paper = table.paper[demo.demo]
    lines = [f"## {paper.label}", ""]
    if demo.skipped:
        return lines + [f"Not run: {demo.skipped}.", ""]
    if demo.records:
        lines += [f"| | pyamplify (this machine) | Amplify ({table.source}) |", "|---|---|---|"]
        lines += [f"| {q} | {ours} | {theirs} |" for q, ours, theirs in _rows(demo, paper)]
    else:
        lines.append("No run produced a result.")
    failures = _failures(demo)
    return lines + [""] + (failures + [""] if failures else [])


def report(table: Table, demos: list[DemoRuns], startup: list[float]) -> str:
    """The whole results/<name>.md text."""
    records = [rec for d in demos for rec in d.records]
    versions = records[0]["versions"] if records else {}
    repeats = max((len(d.runs) for d in demos), default=0)
    lines = [f"# {table.title}: pyamplify vs. Amplify ({table.source})", "",
             f"Date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}", ""]
    lines += machine_lines(versions)
    lines += ["", f"Each demo ran {repeats} times, each in a fresh `python -m pyamplify.cli run "
              "DEMO --json --tee` process; times are mean ± sd over the runs.", "", WALL_TIME, "",
              f"Solver start-up alone (`ipopt --version`, one fresh Python + casadi process): "
              f"{mean_sd(startup)} s.", ""]
    for demo in demos:
        lines += demo_section(table, demo)
    return "\n".join(lines)


def summary_line(table: Table, demo: DemoRuns) -> str:
    """One stdout line per demo."""
    if demo.skipped or not demo.records:
        return f"{demo.demo}: {demo.skipped or 'no run produced a result'}"
    objective = demo.records[0]["objective"]
    paper = table.paper[demo.demo]
    return (f"{demo.demo}: {_status(demo)}, objective {_objective(objective)} "
            f"(rel. diff {_relative_difference(demo.demo, objective)}), "
            f"total {_times(demo, 'total_s')} s (paper {paper.time_mean} ± {paper.time_sd} s)")


def run_table(table: Table, repeats: int) -> None:
    """Run each demo of ``table`` ``repeats`` times, write its results file, print a summary."""
    output = RESULTS / f"{table.name}.md"
    print(f"{table.name}: {len(table.paper)} demos × {repeats} runs", flush=True)
    demos = run_demos(list(table.paper), repeats)
    write_atomic(output, report(table, demos, solver_startup(repeats)))
    for demo in demos:
        print(f"  {summary_line(table, demo)}")
    print(f"  -> {output}")
