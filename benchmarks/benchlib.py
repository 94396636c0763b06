"""Shared helpers of the benchmark scripts: demo subprocesses, build timing, statistics,
machine info, output."""
from __future__ import annotations

import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from pyamplify.api import _nl_sizes, demo_files, load_problem
from pyamplify.datafile import DataSource, instantiate
from pyamplify.solvers.path import ensure_solvers_on_path

RESULTS = Path(__file__).resolve().parent / "results"
_IPOPT_SECONDS = re.compile(r"Total seconds in IPOPT\s*=\s*([0-9.eE+-]+)")


@dataclass
class Run:
    """One ``pyamplify run DEMO --json`` subprocess: its JSON record or why there is none."""

    record: dict | None
    process_s: float
    ipopt_s: float | None = None
    error: str | None = None
    log: str = ""                    # the run's stdout (the solver log with --tee)
    peak_rss_mb: float | None = None  # largest resident set of the process tree


@dataclass
class DemoRuns:
    """All runs of one demo, or the reason it was not run."""

    demo: str
    runs: list[Run] = field(default_factory=list)
    skipped: str | None = None

    @property
    def records(self) -> list[dict]:
        """The JSON records of the runs that produced one."""
        return [r.record for r in self.runs if r.record is not None]


def _last_json(stdout: str) -> dict | None:
    """The JSON object on the last non-empty stdout line, if it is one."""
    lines = [line for line in stdout.splitlines() if line.strip()]
    if not lines:
        return None
    try:
        record = json.loads(lines[-1])
    except json.JSONDecodeError:
        return None
    return record if isinstance(record, dict) else None


def _failure(proc: subprocess.CompletedProcess) -> str:
    """A one-line reason for a run that printed no JSON record."""
    lines = [line for line in (proc.stderr + proc.stdout).splitlines() if line.strip()]
    return f"exit {proc.returncode}: {lines[-1] if lines else 'no output'}"


# runs a command and reports the peak RSS of its process tree (KiB, Linux) on stderr
_PEAK_RSS = ("import resource, subprocess, sys; p = subprocess.run(sys.argv[1:]); "
             "print('PEAK_RSS_KB', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, "
             "file=sys.stderr); sys.exit(p.returncode)")
_PEAK_LINE = re.compile(r"PEAK_RSS_KB (\d+)")


def run_demo(demo: str, timeout_s: float = 600.0, extra: tuple[str, ...] = ()) -> Run:
    """Solve ``demo`` in a fresh ``python -m pyamplify.cli run DEMO --json --tee`` process.

    ``--tee`` streams the Ipopt log so that Ipopt's own "Total seconds in IPOPT" can be read;
    the JSON record stays the last stdout line.  ``extra``: more ``pyamplify run`` arguments.
    The process runs under a small wrapper that reports the peak RSS of its process tree.
    """
    cmd = [sys.executable, "-c", _PEAK_RSS, sys.executable, "-m", "pyamplify.cli", "run", demo,
           "--json", "--tee", *extra]
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return Run(None, time.perf_counter() - t0, error=f"timeout after {timeout_s:g} s")
    process_s = time.perf_counter() - t0
    record = _last_json(proc.stdout)
    found = _IPOPT_SECONDS.findall(proc.stdout)
    ipopt_s = float(found[-1]) if found else None
    peak = _PEAK_LINE.findall(proc.stderr)
    return Run(record, process_s, ipopt_s, None if record else _failure(proc), proc.stdout,
               int(peak[-1]) / 1024 if peak else None)


def run_demos(demos: list[str], repeats: int) -> list[DemoRuns]:
    """``repeats`` runs of each demo whose problem file exists (others are marked skipped)."""
    out = []
    for demo in demos:
        problem, _ = demo_files(demo)
        if not problem.is_file():
            out.append(DemoRuns(demo, skipped=f"problem file {problem.name} does not exist yet"))
            continue
        out.append(DemoRuns(demo, [run_demo(demo) for _ in range(repeats)]))
        print(f"  {demo}: {len(out[-1].records)}/{repeats} runs with a result", flush=True)
    return out


def solver_startup(repeats: int) -> list[float]:
    """Wall times of ``ipopt --version``, the query Pyomo runs before each solve."""
    ensure_solvers_on_path()
    cmd = [shutil.which("ipopt") or "ipopt", "--version"]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return times


def build_and_write(problem: Path, data: DataSource, workdir: Path) -> dict:
    """Build ``problem`` on ``data`` and write its NL file into ``workdir``/nl.

    Returns the times (s) of the build (problem file import + instantiation, with the
    problem statement's presolve) and of Pyomo's NL write (linear presolve off, as in
    ``pyamplify.solve``), the NL file size (bytes), the NLP sizes (variables, equalities,
    inequalities) and the number of grid points.
    """
    t0 = time.perf_counter()
    inst = instantiate(load_problem(problem), data)
    t1 = time.perf_counter()
    nl_dir = workdir / "nl"
    nl_dir.mkdir(exist_ok=True)
    nl = nl_dir / "model.nl"
    inst.write(str(nl), format="nl", io_options={"linear_presolve": False})
    t2 = time.perf_counter()
    return {"points": len(inst.GRID0), "sizes": _nl_sizes(nl_dir), "nl_bytes": nl.stat().st_size,
            "build_s": t1 - t0, "write_s": t2 - t1}


def mean_sd(values: list[float | None], digits: int = 3) -> str:
    """``mean ± sd`` of the values that are not None (sd 0 for a single value), or ``n/a``."""
    xs = [x for x in values if x is not None]
    if not xs:
        return "n/a"
    sd = statistics.stdev(xs) if len(xs) > 1 else 0.0
    return f"{statistics.fmean(xs):.{digits}f} ± {sd:.{digits}f}"


def cpu_model() -> str:
    """The CPU model name from /proc/cpuinfo (or what platform knows)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_lines(versions: dict[str, str]) -> list[str]:
    """Markdown bullet lines: CPU, cores, OS, Python and the solver stack versions."""
    stack = ", ".join(f"{k} {versions[k]}" for k in ("pyomo", "casadi", "ipopt", "pyamplify")
                      if k in versions) or "n/a (no run produced a result)"
    return [f"- CPU: {cpu_model()}, {os.cpu_count()} cores",
            f"- OS: {platform.platform()}",
            f"- Python: {platform.python_version()} ({sys.executable})",
            f"- Versions: {stack}",
            "- Load average (1, 5, 15 min) when the report was written: "
            + ", ".join(f"{x:.2f}" for x in os.getloadavg())]


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f"{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
