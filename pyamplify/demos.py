"""The demos: their names, the problem file of those that share one, the solver of the
demos that are not solved by Ipopt, and Amplify's published objectives."""
from __future__ import annotations

DEMOS = ("acrobot", "cart_pole_force", "cart_pole_time", "moving_block", "five_link",
         "five_link_phc", "biped_hzd", "spot_jump_col3", "spot_jump_rk1", "spot_jump_rk4",
         "arm_reach", "kinematic_car", "grasp")
# demos whose problem file is not problems/<demo>.py (the data file is always data/<demo>.dat)
PROBLEM_OF = {f"spot_jump_{t}": "spot_jump" for t in ("col3", "rk1", "rk4")}

# Demos not solved by Ipopt (pyamplify.solve and `pyamplify run` without a solver).
DEMO_SOLVERS: dict[str, str] = {"grasp": "bonmin"}

# Bonmin's advice for nonconvex models (users' manual, "Getting good solutions to nonconvex
# problems"): NLP branch-and-bound, the root relaxation re-solved from random points.
BONMIN_NONCONVEX: dict[str, object] = {"bonmin.algorithm": "B-BB",
                                       "bonmin.num_resolve_at_root": 5}

# Objectives published by Amplify (benchmark.csv, Ipopt 3.12.13, default options).
PUBLISHED = {
    "acrobot": 69.87764162063803,
    "cart_pole_force": 229.2912807061394,
    "cart_pole_time": 1.1459372561375376,
    "moving_block": 12.0558576371725,
    "five_link": 260.4300852955142,
    "five_link_phc": 443.14228437220777,
    "biped_hzd": 5.730000208385529,
    "kinematic_car": 1.9589704802783663,
    "grasp": 4,  # fingers (Gurobi 12.0.3, SCIP 9.2.2, RAPOSa; catalog B.9)
}
