"""OptimTraj demos against the paper's Table 2 (writes results/optimtraj.md)."""
from __future__ import annotations

from paper_table import Paper, Table, run_table

REPEATS = 10
TABLE = Table("optimtraj", "OptimTraj demos", "paper Table 2", {
    "acrobot": Paper("acrobot (TRAP)", 69.88, 0.23, 0.03, 14, (132, 116, 18)),
    "cart_pole_force": Paper("cart-pole force", 229.29, 0.23, 0.02, 12, (202, 176, 0)),
    "cart_pole_time": Paper("cart-pole time", 1.15, 0.22, 0.02, 30, (80, 74, 0)),
    "moving_block": Paper("moving block", 12.06, 0.18, 0.02, 7, (116, 88, 0)),
})


def run(repeats: int) -> None:
    """Run the OptimTraj demos ``repeats`` times each."""
    run_table(TABLE, repeats)


if __name__ == "__main__":
    run(REPEATS)
