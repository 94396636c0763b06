"""Robot kinematic tree (paper Sec. VI-A, Table III): connectivity sets from the parent array.

Reads: nq, Q (state); robot[i, col] for i in Q, col in ROBOT_COLS (data; only PARENT here).
Provides:
    ROBOT_COLS      the robot table's columns
    robot[i, col]   the robot table (Param)
    L0, L1, Lm1     links root->leaves (0..nq), without root (1..nq), leaves->root (nq..0)
    P[i]            parent of link i (Param)
    C[i]            children of link i, ascending
    S[i]            subtree rooted at i (i first), ascending
    A[i]            path from i to the root, descending (i, P[i], ..., 0)
The parent array must describe a tree rooted at 0 with regular numbering (parent < child);
networkx checks it and the error names the offending body.
"""
from __future__ import annotations

import networkx as nx
from pyomo.environ import Any, Param, Set

from pyamplify.errors import DataError

ROBOT_COLS = (
    "PARENT", "S_RX", "S_RY", "S_RZ", "S_PX", "S_PY", "S_PZ", "Q_LB", "Q_UB",
    "F_RX", "F_RY", "F_RZ", "F_PX", "F_PY", "F_PZ", "F_TH",
    "MASS", "M_RX", "M_RY", "M_RZ", "M_PX", "M_PY", "M_PZ", "M_TH",
    "IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ",
)
_DEFAULTS = {"Q_LB": float("-inf"), "Q_UB": float("inf")}


def tree_graph(parents: dict[int, int]) -> nx.DiGraph:
    """Directed tree parent -> child from ``parents[i]``; raises DataError if not regular."""
    g = nx.DiGraph()
    g.add_node(0)
    for i, p in sorted(parents.items()):
        if p != int(p) or not 0 <= p < i:
            raise DataError(f"body {i} has PARENT {p}; parents must be bodies numbered below "
                            f"the child (0 = world)", field="robot.PARENT",
                            fix="renumber bodies so that every parent precedes its children")
        g.add_edge(int(p), i)
    if not nx.is_arborescence(g):
        raise DataError("the PARENT column does not describe a tree rooted at 0",
                        field="robot.PARENT", fix="give each body exactly one parent")
    return g


def _parents(m) -> dict[int, int]:
    return {i: float(m.robot[i, "PARENT"]) for i in m.Q}


def _check_tree(m) -> list[int]:
    tree_graph(_parents(m))
    return list(range(0, int(m.nq) + 1))


def declare(m) -> None:
    """Declare the robot table and the connectivity sets of Table III."""
    m.ROBOT_COLS = Set(initialize=ROBOT_COLS, ordered=True)
    m.robot = Param(m.Q, m.ROBOT_COLS, within=Any,
                    default=lambda m, i, c: _DEFAULTS.get(c, 0.0))
    m.L0 = Set(initialize=_check_tree, ordered=True)
    m.L1 = Set(initialize=lambda m: list(m.L0)[1:], ordered=True)
    m.Lm1 = Set(initialize=lambda m: list(reversed(m.L0)), ordered=True)
    m.P = Param(m.L1, initialize=lambda m, i: int(float(m.robot[i, "PARENT"])))
    m.C = Set(m.L0, ordered=True, initialize=lambda m, i: [c for c in m.L1 if m.P[c] == i])
    m.S = Set(m.Lm1, ordered=True,
              initialize=lambda m, i: sorted([i] + [s for c in m.C[i] for s in m.S[c]]))
    m.A = Set(m.L0, ordered=True,
              initialize=lambda m, i: [0] if i == 0 else [i] + list(m.A[m.P[i]]))
