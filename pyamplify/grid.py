"""Grid layout (paper Sec. V, Table II): subphases, phases and grid points.

Reads (data):
    GRID_MAX            largest grid label n_max
    SUBPHASES           subphase labels S (reals, not 0)
    subphases[j, col]   col in PHASE, BEG, END: phase = floor(j), interval [a_j, b_j]
    PIM                 impact pairs (pre-impact label, post-impact label)
    MOD_MODULES         model modules contributing grid points (ODE, PIM, BEZ)
    DAT_MODULES, DAT_GRID[d]   grid points listed directly in the data
Reads (components of other modules): ODE_GRID (runge_kutta), BEZ_GRID (bezier).

Provides:
    PHASES              P = {floor(j) : j in S}
    SUBPHASES_OF[i]     S^i
    GRID[0]             all grid points, ordered (Table II); GRID[i] for phase i
    GRID0               the same set as GRID[0], for use as an index set
    GRID_SUB[j]         grid points of subphase j
    PHASE_GRID          pairs (i, k) with k in GRID[i]
    DYN_GRID            grid points where the dynamics are built (kinematics, M, b, J, EOM
                        and the output constraints): all of GRID[0] unless the model sets
                        DYNAMICS_NODES (``amplify_model(dynamics_nodes=...)``)
    DYN_PHASE_GRID      pairs (i, k) of PHASE_GRID with k in DYN_GRID
    PHASE_OF[k]         phase of grid point k
    t[k]                discretised time (Var, seeded from t_seed)
"""
from __future__ import annotations

import math

from pyomo.environ import Any, BuildAction, NonNegativeReals, Param, Reals, Set

from pyamplify.errors import DataError
from pyamplify.state import seeded_var

SUBPHASE_COLS = ("PHASE", "BEG", "END")
LABEL_DIGITS = 6  # grid labels are compared after rounding to this many decimals


def label(x: float) -> float | int:
    """Canonical grid label: integers stay ints, fractions are rounded."""
    r = round(float(x), LABEL_DIGITS)
    return int(r) if r == int(r) else r


def declare_labels(m) -> None:
    """Declare the grid's data: subphase table, impact pairs and module lists."""
    m.GRID_MAX = Param(within=NonNegativeReals, default=0)
    m.SUBPHASES = Set(within=Reals, ordered=Set.SortedOrder)
    m.SUBPHASE_COLS = Set(initialize=SUBPHASE_COLS, ordered=True)
    m.subphases = Param(m.SUBPHASES, m.SUBPHASE_COLS, within=Reals)
    m.PIM = Set(dimen=2, within=Reals * Reals, ordered=True)
    m.MOD_MODULES = Set(within=Any, ordered=True)
    m.DAT_MODULES = Set(within=Any, ordered=True)
    m.DAT_GRID = Set(m.DAT_MODULES, within=Reals, ordered=True)
    m.CHECK_SUBPHASES = BuildAction(rule=_check_subphases)


def _interval(m, j) -> tuple[float, float]:
    return float(m.subphases[j, "BEG"]), float(m.subphases[j, "END"])


def _check_subphases(m) -> None:
    """Paper checks: phase = floor(label), BEG <= END, subphases do not overlap."""
    spans = []
    for j in m.SUBPHASES:
        if math.floor(j) == 0:
            raise DataError(f"subphase {j} would be phase 0, which is reserved for GRID[0]",
                            field="SUBPHASES", fix="use labels such as 1.1, 2.1")
        for col in SUBPHASE_COLS:
            if (j, col) not in m.subphases:
                raise DataError(f"subphase {j} has no {col}", field="subphases",
                                fix=f"add a {col} column entry for {j}")
        if float(m.subphases[j, "PHASE"]) != math.floor(j):
            raise DataError(f"subphase {j} has PHASE {m.subphases[j, 'PHASE']}, expected "
                            f"floor({j}) = {math.floor(j)}", field="subphases",
                            fix="set PHASE to the integer part of the subphase label")
        beg, end = _interval(m, j)
        if beg > end:
            raise DataError(f"subphase {j} has BEG {beg} > END {end}", field="subphases",
                            fix="swap BEG and END")
        if end > float(m.GRID_MAX):
            raise DataError(f"subphase {j} ends at {end} > GRID_MAX {m.GRID_MAX}",
                            field="subphases", fix="raise GRID_MAX or shorten the subphase")
        spans.append((beg, end, j))
    spans.sort()
    for (_, e0, j0), (b1, _, j1) in zip(spans, spans[1:]):
        if b1 <= e0:
            raise DataError(f"subphases {j0} and {j1} overlap (grid point {b1})",
                            field="subphases", fix="make the [BEG, END] intervals disjoint")


def _module_points(m) -> set:
    points: set = set()
    for mod in m.MOD_MODULES:
        if mod == "ODE":
            points.update(m.ODE_GRID)
        elif mod == "PIM":
            points.update(x for pair in m.PIM for x in pair)
        elif mod == "BEZ":
            points.update(getattr(m, "BEZ_GRID", ()))
        else:
            raise DataError(f"unknown model module {mod!r}", field="MOD_MODULES",
                            fix="use ODE, PIM or BEZ (grid points of data modules go in DAT_GRID)")
    for d in m.DAT_MODULES:
        points.update(m.DAT_GRID[d])
    return points


def subphase_of(m, k) -> object | None:
    """The subphase whose [BEG, END] holds grid label k, or None."""
    for j in m.SUBPHASES:
        beg, end = _interval(m, j)
        if beg <= k <= end:
            return j
    return None


def _grid0(m):
    pts = {label(k) for k in _module_points(m)}
    return sorted(k for k in pts if 0 <= k <= float(m.GRID_MAX) and subphase_of(m, k) is not None)


def _grid(m, i):
    return [k for k in m.GRID0 if i == 0 or math.floor(subphase_of(m, k)) == i]


def _dyn_grid(m):
    """Grid points that get the dynamics: all, or those the model's DYNAMICS_NODES chooses."""
    choose = getattr(m, "DYNAMICS_NODES", None)
    if choose is None:
        return list(m.GRID0)
    chosen = set(choose(m))
    return [k for k in m.GRID0 if k in chosen]


def declare(m) -> None:
    """Declare phases, grids and time on ``m`` (after declare_labels and the grid modules)."""
    m.PHASES = Set(initialize=lambda m: sorted({int(math.floor(j)) for j in m.SUBPHASES}))
    m.SUBPHASES_OF = Set(m.PHASES, initialize=lambda m, i: [j for j in m.SUBPHASES
                                                            if math.floor(j) == i])
    m.GRID_IDX = Set(initialize=lambda m: [0] + list(m.PHASES))
    m.GRID0 = Set(within=Reals, ordered=True, initialize=_grid0)
    m.GRID = Set(m.GRID_IDX, within=Reals, ordered=True, initialize=_grid)
    m.GRID_SUB = Set(m.SUBPHASES, within=Reals, ordered=True, initialize=lambda m, j: [
        k for k in m.GRID0 if _interval(m, j)[0] <= k <= _interval(m, j)[1]])
    m.PHASE_GRID = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, k) for i in m.PHASES for k in m.GRID[i]])
    m.DYN_GRID = Set(within=m.GRID0, ordered=True, initialize=_dyn_grid)
    m.DYN_PHASE_GRID = Set(dimen=2, ordered=True, initialize=lambda m: [
        (i, k) for (i, k) in m.PHASE_GRID if k in m.DYN_GRID])
    m.PHASE_OF = Param(m.GRID0, initialize=lambda m, k: int(math.floor(subphase_of(m, k))))
    seeded_var(m, "t", m.GRID0)
