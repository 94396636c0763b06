"""Robot constraints (paper Sec. III, Table IV): the constraint table.

Reads (data): nr; constraint[r, col] for r in 1..nr, col in CONSTRAINT_COLS
    (PHASE, TYPE p/v/u, ROW, BODY, R_* row vector, F_* frame in BODY, F_O orientation flag).
Provides:
    R                   constraint-table entry IDs 1..nr
    CONSTRAINT_COLS     the table's columns
    constraint[r, col]  the table (strings for TYPE, numbers elsewhere)
"""
from __future__ import annotations

from pyomo.environ import Any, NonNegativeIntegers, Param, Set

CONSTRAINT_COLS = (
    "PHASE", "TYPE", "ROW", "BODY", "R_RX", "R_RY", "R_RZ", "R_PX", "R_PY", "R_PZ",
    "F_RX", "F_RY", "F_RZ", "F_PX", "F_PY", "F_PZ", "F_TH", "F_O",
)


def declare(m) -> None:
    """Declare the constraint table's data."""
    m.nr = Param(within=NonNegativeIntegers, default=0)
    m.R = Set(initialize=lambda m: range(1, int(m.nr) + 1), ordered=True)
    m.CONSTRAINT_COLS = Set(initialize=CONSTRAINT_COLS, ordered=True)
    m.constraint = Param(m.R, m.CONSTRAINT_COLS, within=Any, default=0)
