"""The demos: name -> (problem file stem in problems/, data file stem in data/)."""
from __future__ import annotations

DEMOS: dict[str, tuple[str, str]] = {
    "acrobot": ("acrobot", "acrobot"),
    "cart_pole_force": ("cart_pole_force", "cart_pole_force"),
    "cart_pole_time": ("cart_pole_time", "cart_pole_time"),
    "moving_block": ("moving_block", "moving_block"),
    "five_link": ("five_link", "five_link"),
    "five_link_phc": ("five_link_phc", "five_link_phc"),
    "biped_hzd": ("biped_hzd", "biped_hzd"),
    "spot_jump_col3": ("spot_jump", "spot_jump_col3"),
    "spot_jump_rk1": ("spot_jump", "spot_jump_rk1"),
    "spot_jump_rk4": ("spot_jump", "spot_jump_rk4"),
    "arm_reach": ("arm_reach", "arm_reach"),
    "kinematic_car": ("kinematic_car", "kinematic_car"),
}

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
}
