"""Spot jump-twist at scale (issue #7, paper Table 4): COL3, RK1 and RK4 against the targets.

Each variant runs in a fresh ``pyamplify run spot_jump_<tableau> --json --tee -o
print_timing_statistics=yes`` process. From its JSON record and log: model build, NL
write, the solver-side load (the driver's .nl read and CasADi's derivative setup), Ipopt's
iterations and its split between function evaluations and its own linear algebra, total
wall time and the peak RSS of the process tree. Writes results/spot.md.
"""
from __future__ import annotations

import datetime
import re

from benchlib import RESULTS, Run, machine_lines, run_demo, write_atomic

REPEATS = 1
OUTPUT = RESULTS / "spot.md"
VARIANTS = ("col3", "rk1", "rk4")
# paper Table 4: Amplify obj2, wall time, iterations; Horizon RK4
PAPER = {"col3": (13250.85, 199.74, 172), "rk1": (13087.32, 217.56, 201),
         "rk4": (13343.08, 159.83, 136)}
HORIZON_RK4_S = 43.20
_LOG = {
    "read_s": r"pyamplify driver: \.nl read ([0-9.]+) s",
    "setup_s": r"derivative setup ([0-9.]+) s",
    "ipopt_own_s": r"Total seconds in IPOPT \(w/o function evaluations\)\s*=\s*([0-9.]+)",
    "eval_s": r"Total seconds in NLP function evaluations\s*=\s*([0-9.]+)",
}


def figures(run: Run) -> dict:
    """The JSON record plus the timings read from the log."""
    out = dict(run.record or {})
    for key, pattern in _LOG.items():
        found = re.findall(pattern, run.log)
        out[key] = float(found[-1]) if found else None
    out["process_s"], out["peak_rss_mb"] = run.process_s, run.peak_rss_mb
    return out


def _pct(part, whole) -> str:
    return "n/a" if part is None or not whole else f"{100 * part / whole:.1f} %"


def _row(variant: str, f: dict) -> str:
    obj2, wall, its = PAPER[variant]
    ipopt = (f["ipopt_own_s"] or 0) + (f["eval_s"] or 0)
    build = (f.get("build_s") or 0) + (f.get("write_s") or 0)
    rel = "n/a" if f.get("obj2") is None else f"{(f['obj2'] - obj2) / obj2:+.2%}"
    return (f"| {variant.upper()} | {f.get('status')} | {f.get('objective', float('nan')):.6f} | "
            f"{f.get('obj2', float('nan')):.4f} ({obj2}; {rel}) | {f.get('iterations')} ({its}) "
            f"| {f.get('max_violation', float('nan')):.1e} | {f.get('build_s', 0):.2f} | "
            f"{f.get('write_s', 0):.2f} | {f['read_s'] or 0:.2f} + {f['setup_s'] or 0:.2f} | "
            f"{f['eval_s'] or 0:.2f} / {ipopt:.2f} ({_pct(f['eval_s'], ipopt)}) | "
            f"{f.get('total_s', 0):.1f} ({wall}) | {_pct(build, f.get('total_s'))} | "
            f"{f['peak_rss_mb'] or 0:.0f} |")


def _targets(results: dict[str, dict]) -> list[str]:
    lines = []
    for variant, f in results.items():
        ipopt = (f["ipopt_own_s"] or 0) + (f["eval_s"] or 0)
        build = (f.get("build_s") or 0) + (f.get("write_s") or 0)
        total = f.get("total_s") or float("inf")
        lines.append(
            f"- {variant.upper()}: build + NL write {_pct(build, total)} of total (target <= 5 %, "
            f"{'met' if build <= 0.05 * total else 'missed'}); function evaluations "
            f"{_pct(f['eval_s'], ipopt)} of Ipopt time (target <= 50 %, "
            f"{'met' if (f['eval_s'] or 0) <= 0.5 * ipopt else 'missed'}); peak RSS "
            f"{f['peak_rss_mb'] or 0:.0f} MB (target <= 4096 MB, "
            f"{'met' if (f['peak_rss_mb'] or 0) <= 4096 else 'missed'})")
    rk4 = results.get("rk4", {}).get("total_s")
    if rk4 is not None:
        lines.append(f"- RK4 end to end {rk4:.1f} s against Horizon's {HORIZON_RK4_S} s: "
                     f"{'met' if rk4 < HORIZON_RK4_S else 'missed'}")
    return lines


def report(results: dict[str, dict]) -> str:
    """The results/spot.md text."""
    versions = next((f["versions"] for f in results.values() if f.get("versions")), {})
    lines = ["# Spot jump-twist: pyamplify vs. Amplify (paper Table 4)", "",
             f"Date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}", ""]
    lines += machine_lines(versions)
    lines += ["", "One fresh `pyamplify run spot_jump_<tableau> --json --tee -o "
              "print_timing_statistics=yes` process per variant; Ipopt default options "
              "otherwise. Paper figures in parentheses. *solver load* = the driver's .nl read + "
              "CasADi's derivative setup (expanding the graph to SX, building the Jacobian and "
              "Hessian); *evals / Ipopt* = Ipopt's time in function evaluations over its total "
              "(evaluations + its own linear algebra).", "",
              "| tableau | status | objective (obj1) | obj2 (paper; diff) | iterations (paper) | "
              "max viol. | build [s] | NL write [s] | solver load [s] | evals / Ipopt [s] | "
              "total [s] (paper) | build+write share | peak RSS [MB] |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += [_row(v, f) for v, f in results.items()]
    lines += ["", "## Targets", ""] + _targets(results)
    return "\n".join(lines) + "\n"


def run(repeats: int) -> None:
    """Run each variant ``repeats`` times; the table and the targets use the last run."""
    results = {}
    for variant in VARIANTS:
        for _ in range(repeats):
            results[variant] = figures(run_demo(f"spot_jump_{variant}", timeout_s=1800.0,
                                                extra=("-o", "print_timing_statistics=yes")))
            print(f"  spot_jump_{variant}: {results[variant].get('status')}, "
                  f"total {results[variant].get('total_s')} s", flush=True)
    write_atomic(OUTPUT, report(results))
    print(f"  -> {OUTPUT}")


if __name__ == "__main__":
    run(REPEATS)
