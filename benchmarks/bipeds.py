"""The three biped demos against the paper's Tables 2 and 3 (writes results/bipeds.md).

five_link and five_link_phc are rows of Table 2 (OptimTraj's five-link biped); biped_hzd
is the Amplify row of Table 3 (TROPIC's planar 7-DOF biped; Amplify's evaluation time
there was 11.90 +- 0.29 s of the 31.95 s).
"""
from __future__ import annotations

from paper_table import Paper, Table, run_table

REPEATS = 3
TABLE = Table("bipeds", "Biped demos", "paper Tables 2 and 3", {
    "five_link": Paper("five-link biped, minimal coordinates (HS)", 260.43, 0.50, 0.08, 11,
                       (266, 212, 2)),
    "five_link_phc": Paper("five-link biped, floating base + stance constraint (HS)", 443.14,
                           0.53, 0.03, 13, (326, 300, 2)),
    "biped_hzd": Paper("TROPIC planar 7-DOF HZD gait (HS)", 5.73, 31.95, 0.63, 206,
                       (2345, 2331, 206)),
})


def run(repeats: int) -> None:
    """Run the biped demos ``repeats`` times each."""
    run_table(TABLE, repeats)


if __name__ == "__main__":
    run(REPEATS)
