"""Data statements of a one-phase, fixed-step trajectory problem (for generated data files).

Reads nothing; builds amplify_dat Statements that amplify_dat.write_pyomo_data writes as
Pyomo .dat / JSON, next to a robot's statements (e.g. UrdfRobot.statements()).
Provides:
    TRAPEZOIDAL         the 2-stage trapezoidal rule (A, b, c)
    HERMITE_SIMPSON     the 3-stage Lobatto IIIA tableau (A, b, c), exact to the last bit
    one_phase(n_steps, solver, tableau)
                        GRID_MAX = n_steps, subphase 1.1 on [0, n_steps], one integrator
                        ``solver`` covering (0, n_steps), MOD_MODULES ODE (grid, Sec. V;
                        Runge-Kutta, Sec. VII); no impacts, no constraint table
    param(name, entries, comment)   one param: {index tuple: value}, () for a scalar
Times in s; grid labels are integers (stage nodes are added by the model).
"""
from __future__ import annotations

from pyamplify.amplify_dat import Statement

TRAPEZOIDAL = (((0.0, 0.0), (0.5, 0.5)), (0.5, 0.5), (0.0, 1.0))
HERMITE_SIMPSON = (
    ((0.0, 0.0, 0.0), (5 / 24, 1 / 3, -1 / 24), (1 / 6, 2 / 3, 1 / 6)),
    (1 / 6, 2 / 3, 1 / 6),
    (0.0, 0.5, 1.0),
)


def param(name: str, entries: dict, comment: str | None = None) -> Statement:
    """A param statement; ``entries`` maps index tuples (``()`` for a scalar) to values."""
    return Statement("param", name, 0, [f"# {comment}"] if comment else [], dict(entries))


def _set(name: str, members: list, index: tuple = ()) -> Statement:
    return Statement("set", name, 0, members={index: [m if isinstance(m, tuple) else (m,)
                                                      for m in members]})


def one_phase(n_steps: int, solver: str, tableau: tuple) -> list[Statement]:
    """Grid and integrator statements of one phase of ``n_steps`` steps of ``tableau``."""
    a, b, c = tableau
    stages = range(1, len(b) + 1)
    return [
        param("GRID_MAX", {(): n_steps}, "grid: one phase, subphase 1.1 on [0, GRID_MAX]"),
        _set("SUBPHASES", [1.1]),
        param("subphases", {(1.1, "PHASE"): 1, (1.1, "BEG"): 0, (1.1, "END"): n_steps}),
        _set("ODE_SOLVERS", [solver]),
        param("ODE_K", {(solver,): len(b)}, f"Runge-Kutta tableau {solver}"),
        param("ODE_AK", {(solver, k, l_): a[k - 1][l_ - 1] for k in stages for l_ in stages}),
        param("ODE_bK", {(solver, k): b[k - 1] for k in stages}),
        param("ODE_cK", {(solver, k): c[k - 1] for k in stages}),
        _set("ODE_SUBGRID", [(0, n_steps)], index=(solver,)),
        _set("MOD_MODULES", ["ODE"]),
    ]
