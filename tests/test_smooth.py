import math

import numpy as np
import pytest
from pyomo.environ import ConcreteModel, Var, value

from pyamplify.smooth import atan2

PTS = [(y, x) for y in np.linspace(-3, 3, 13) for x in np.linspace(-3, 3, 13)
       if abs(y) > 1e-3 or x > 0]


def test_grid_covers_four_quadrants():
    quads = {(np.sign(y), np.sign(x)) for y, x in PTS}
    assert {(1, 1), (1, -1), (-1, 1), (-1, -1)} <= quads


@pytest.mark.parametrize("y,x", PTS)
def test_float(y, x):
    r = atan2(float(y), float(x))
    assert isinstance(r, float)
    assert abs(r - np.arctan2(y, x)) <= 1e-12


def test_pyomo_expression():
    m = ConcreteModel()
    m.x, m.y = Var(), Var()
    e = atan2(m.y, m.x)
    mixed = atan2(m.y, 2.0)
    for y, x in PTS:
        m.x.set_value(float(x))
        m.y.set_value(float(y))
        assert abs(value(e) - np.arctan2(y, x)) <= 1e-12
    m.y.set_value(-1.5)
    assert abs(value(mixed) - np.arctan2(-1.5, 2.0)) <= 1e-12


def test_range_open():
    assert -math.pi < atan2(1e-3, -1.0) < math.pi
    assert -math.pi < atan2(-1e-3, -1.0) < math.pi


@pytest.mark.parametrize("x", [-2.0, -1e-3, 0.0])
def test_singular_set_floats(x):
    with pytest.raises(ZeroDivisionError):
        atan2(0.0, x)


def test_singular_set_pyomo():
    m = ConcreteModel()
    m.x, m.y = Var(initialize=-1.0), Var(initialize=0.0)
    e = atan2(m.y, m.x)
    with pytest.raises(ZeroDivisionError):
        value(e)
    m.x.set_value(0.0)
    with pytest.raises(ZeroDivisionError):
        value(e)


def test_near_negative_axis_accuracy():
    for y in (1e-3, -1e-3, 1e-6, -1e-6):
        assert abs(atan2(y, -1.0) - np.arctan2(y, -1.0)) <= 1e-9
