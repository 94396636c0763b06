"""Writing AMPL ``.sol`` files (the text form read by AMPL and by Pyomo's sol readers).

Layout: the solver message, a blank line, an ``Options`` block (the AMPL options the
ASL echoes back, then the counts ``#constraints #duals #variables #primals``), one
dual per line, one primal per line, ``objno <objective> <solve_result_num>`` and
finally optional ``suffix`` blocks (only nonzero entries are listed).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

#: The AMPL options echoed by Ipopt's AMPL build: three options, values 1 1 0.
AMPL_OPTIONS = (1, 1, 0)

#: Suffix kind bits: 0 = variable target, 4 = real-valued.
VAR_REAL_SUFFIX = 4


@dataclass
class SolFile:
    """Contents of one ``.sol`` file; empty ``duals``/``primals`` mean "not returned"."""

    message: str
    n_con: int
    n_var: int
    solve_result_num: int
    duals: list[float] = field(default_factory=list)
    primals: list[float] = field(default_factory=list)
    var_suffixes: dict[str, list[float]] = field(default_factory=dict)


def _number(value: float) -> str:
    """Round-trip text for a float (``inf``/``nan`` are readable by Python's ``float``)."""
    return repr(float(value)) if not math.isfinite(value) else f"{value:.17g}"


def _suffix_lines(name: str, values: list[float]) -> list[str]:
    """One real-valued variable suffix block, listing only nonzero entries."""
    entries = [(i, v) for i, v in enumerate(values) if v != 0.0]
    lines = [f"suffix {VAR_REAL_SUFFIX} {len(entries)} {len(name) + 1} 0 0", name]
    lines += [f"{i} {_number(v)}" for i, v in entries]
    return lines


def sol_text(sol: SolFile) -> str:
    """Render ``sol`` in the AMPL ``.sol`` text format."""
    lines = [sol.message, "", "Options", str(len(AMPL_OPTIONS))]
    lines += [str(opt) for opt in AMPL_OPTIONS]
    lines += [str(sol.n_con), str(len(sol.duals)), str(sol.n_var), str(len(sol.primals))]
    lines += [_number(v) for v in sol.duals]
    lines += [_number(v) for v in sol.primals]
    lines.append(f"objno 0 {sol.solve_result_num}")
    for name, values in sol.var_suffixes.items():
        lines += _suffix_lines(name, values)
    return "\n".join(lines) + "\n"


def write_sol(path: Path, sol: SolFile) -> None:
    """Write ``sol`` to ``path``; duals/primals must be empty or of full length."""
    if sol.duals and len(sol.duals) != sol.n_con:
        raise ValueError(f"{len(sol.duals)} duals for {sol.n_con} constraints")
    if sol.primals and len(sol.primals) != sol.n_var:
        raise ValueError(f"{len(sol.primals)} primals for {sol.n_var} variables")
    path.write_text(sol_text(sol))
