"""Smooth closed forms of non-smooth library functions for use inside Pyomo expressions.

Reads: nothing. Provides: ``atan2(y, x)`` for floats or Pyomo expressions.
"""
from __future__ import annotations

from pyomo.environ import atan, sqrt


def _is_num(v) -> bool:
    return isinstance(v, (int, float))


def atan2(y, x):
    """Four-quadrant arctangent via the half-angle identity 2 atan(y / (sqrt(x^2 + y^2) + x)).

    Range: (-pi, pi) -- the value pi of math.atan2 on the negative x axis is not attained.
    Singular set: the non-positive x axis {y = 0, x <= 0}. For x < 0, y = 0 the denominator
    sqrt(x^2) + x is exactly zero (division by zero); at the origin it is 0/0. The function
    is discontinuous (jump of 2 pi) across x < 0 and not differentiable anywhere on that set;
    it is smooth (analytic) elsewhere. Near x < 0, |y| small the denominator suffers
    cancellation: in floating point it rounds to exactly 0 once |y| < ~1e-8 |x|, so the
    numerically singular set is a thin wedge around the negative x axis. With floats the singular set raises ZeroDivisionError; in a Pyomo
    expression evaluation fails there (ZeroDivisionError from ``value``), so keep the
    argument away from it (e.g. by bounds) in a model.
    Works for mixed float / Pyomo arguments; floats give a float.
    """
    if _is_num(y) and _is_num(x):
        import math
        return 2.0 * math.atan(y / (math.sqrt(x * x + y * y) + x))
    return 2 * atan(y / (sqrt(x ** 2 + y ** 2) + x))
