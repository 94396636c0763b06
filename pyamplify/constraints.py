"""Robot constraints (paper Sec. III, Table IV): the constraint table and its index sets.

Reads (data): nr; constraint[e, col] for e in 1..nr, col in CONSTRAINT_COLS
    (PHASE, TYPE p/v/u, ROW, BODY, R_* row vector, F_* frame in BODY, F_O orientation flag).
Reads (components): PHASES (grid), A (tree), nq (state).
Provides:
    R                   constraint-table entry IDs 1..nr
    CONSTRAINT_COLS     the table's columns
    constraint[e, col]  the table (strings for TYPE, numbers elsewhere)
    CON_ROWS            pairs (i, r): row r of phase i (entries sharing (i, r) are summed)
    CON_R[i, r]         the entries of row r of phase i (the frames by row of Table IV)
    CON_P, CON_V, CON_U[i]  physical, virtual and control-input rows of phase i
    CON_M, CON_F, CON_J[i]  motions P + V, forces P + U, Jacobians M + F
    CON_MROWS, CON_FROWS    pairs (i, r) with r in CON_M[i], resp. CON_F[i]
    CON_MGRID, CON_FGRID    triples (i, r, k) of those rows at the grid points k of phase i
                        (CON_MGRID: only where the dynamics are built, DYN_GRID)
    A_con[i]            union of the paths A[b] of the bodies b of phase i's entries, ascending
    CON_FRAME[e]        the first entry with the same BODY and F_* pose (frames are shared)
    CON_FRAMES          those representative entries
    CON_LOCAL           entries whose rows are expressed in the body-fixed frame {k}
                        (F_O = BODY); all others use the world-aligned frame {k-bar}
"""
from __future__ import annotations

from pyomo.environ import Any, BuildAction, NonNegativeIntegers, Param, Set

from pyamplify.errors import DataError

CONSTRAINT_COLS = (
    "PHASE", "TYPE", "ROW", "BODY", "R_RX", "R_RY", "R_RZ", "R_PX", "R_PY", "R_PZ",
    "F_RX", "F_RY", "F_RZ", "F_PX", "F_PY", "F_PZ", "F_TH", "F_O",
)
R_COLS = CONSTRAINT_COLS[4:10]
F_COLS = CONSTRAINT_COLS[10:17]
TYPES = ("p", "v", "u")


def entry(m, e) -> dict:
    """Constraint-table entry e as {column: value} (read once per instance)."""
    rows = m.__dict__.setdefault("_constraint_rows", {})
    if e not in rows:
        rows[e] = {c: m.constraint[e, c] for c in CONSTRAINT_COLS}
    return rows[e]


def _num(m, e, col) -> float:
    return float(entry(m, e)[col])


def _int_field(m, e, col, low: int, high: int | None = None) -> int:
    x = _num(m, e, col)
    if x != int(x) or x < low or (high is not None and x > high):
        span = f"{low}..{high}" if high is not None else f">= {low}"
        raise DataError(f"constraint entry {e} has {col} = {m.constraint[e, col]}",
                        field=f"constraint.{col}", fix=f"use an integer in {span}")
    return int(x)


def _check_entry(m, e) -> None:
    kind = str(m.constraint[e, "TYPE"])
    if kind not in TYPES:
        raise DataError(f"constraint entry {e} has TYPE {kind!r}", field="constraint.TYPE",
                        fix="use p (physical), v (virtual) or u (control input)")
    phase = _int_field(m, e, "PHASE", 1)
    if phase not in m.PHASES:
        raise DataError(f"constraint entry {e} is in phase {phase}, but the grid's phases are "
                        f"{list(m.PHASES)}", field="constraint.PHASE",
                        fix="add a subphase for that phase or drop the entry")
    _int_field(m, e, "ROW", 1)
    body = _int_field(m, e, "BODY", 0, int(m.nq))
    if _num(m, e, "F_O") not in (0.0, float(body)):
        raise DataError(f"constraint entry {e} has F_O = {m.constraint[e, 'F_O']}",
                        field="constraint.F_O",
                        fix=f"use F_O = {body} (body-fixed frame) or 0 (world-aligned frame)")
    if not any(_num(m, e, c) for c in R_COLS):
        raise DataError(f"constraint entry {e} selects nothing (all R_* are 0)",
                        field="constraint.R_*", fix="set the R_* component(s) the row constrains")


def _check(m) -> None:
    types: dict = {}
    for e in m.R:
        _check_entry(m, e)
        key = row_of(m, e)
        kind = str(m.constraint[e, "TYPE"])
        if types.setdefault(key, kind) != kind:
            raise DataError(f"row {key[1]} of phase {key[0]} mixes TYPE {types[key]!r} and "
                            f"{kind!r} (entry {e})", field="constraint.TYPE",
                            fix="entries summed into one row must share their TYPE")


def row_of(m, e) -> tuple[int, int]:
    """(phase, row) of table entry e."""
    return int(_num(m, e, "PHASE")), int(_num(m, e, "ROW"))


def body_of(m, e) -> int:
    """Body a table entry's frame is attached to (0 = world)."""
    return int(_num(m, e, "BODY"))


def frame_key(m, e) -> tuple:
    """What makes two entries share one frame: BODY and the F_* pose."""
    return (body_of(m, e),) + tuple(_num(m, e, c) for c in F_COLS)


def _rows(m, kinds: str):
    return lambda m, i: sorted({r for (p, r) in m.CON_ROWS if p == i
                                and str(entry(m, m.CON_R[p, r].first())["TYPE"]) in kinds})


def _once(m, key: str, compute):
    """compute(m), evaluated once per instance."""
    cache = m.__dict__.setdefault("_constraint_derived", {})
    if key not in cache:
        cache[key] = compute(m)
    return cache[key]


def _frames(m) -> dict:
    """frame_key -> the first entry with that frame."""
    def first_entries(m):
        first: dict = {}
        for e in m.R:
            first.setdefault(frame_key(m, e), e)
        return first
    return _once(m, "frames", first_entries)


def _entries_of(m) -> dict:
    """(phase, row) -> its entries, ascending."""
    def group(m):
        rows: dict = {}
        for e in m.R:
            rows.setdefault(row_of(m, e), []).append(e)
        return rows
    return _once(m, "rows", group)


def declare(m) -> None:
    """Declare the constraint table and the sets of Table IV (after grid and tree)."""
    m.nr = Param(within=NonNegativeIntegers, default=0)
    m.R = Set(initialize=lambda m: range(1, int(m.nr) + 1), ordered=True)
    m.CONSTRAINT_COLS = Set(initialize=CONSTRAINT_COLS, ordered=True)
    m.constraint = Param(m.R, m.CONSTRAINT_COLS, within=Any, default=0)
    m.CHECK_CONSTRAINTS = BuildAction(rule=_check)
    m.CON_ROWS = Set(dimen=2, ordered=True, initialize=lambda m: sorted(_entries_of(m)))
    m.CON_R = Set(m.CON_ROWS, ordered=True, initialize=lambda m, i, r: _entries_of(m)[i, r])
    for name, kinds in (("P", "p"), ("V", "v"), ("U", "u"), ("M", "pv"), ("F", "pu"),
                        ("J", "pvu")):
        setattr(m, f"CON_{name}", Set(m.PHASES, ordered=True, initialize=_rows(m, kinds)))
    m.CON_MROWS = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, r) for i in m.PHASES for r in m.CON_M[i]])
    m.CON_FROWS = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, r) for i in m.PHASES for r in m.CON_F[i]])
    m.CON_MGRID = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i, r, k) for (i, r) in m.CON_MROWS for k in m.GRID[i] if k in m.DYN_GRID])
    m.CON_FGRID = Set(dimen=3, ordered=True, initialize=lambda m: [
        (i, r, k) for (i, r) in m.CON_FROWS for k in m.GRID[i]])
    m.A_con = Set(m.PHASES, ordered=True, initialize=lambda m, i: sorted(
        {j for (p, r) in m.CON_ROWS if p == i for e in m.CON_R[p, r] for j in m.A[body_of(m, e)]}))
    m.CON_FRAME = Param(m.R, initialize=lambda m, e: _frames(m)[frame_key(m, e)])
    m.CON_FRAMES = Set(ordered=True, initialize=lambda m: sorted(set(_frames(m).values())))
    m.CON_LOCAL = Set(within=m.R, ordered=True, initialize=lambda m: [
        e for e in m.R if body_of(m, e) != 0 and _num(m, e, "F_O") == body_of(m, e)])
