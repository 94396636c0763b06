import math

import numpy as np
import pytest
from pyomo.environ import AbstractModel, Set, value

from pyamplify import bezier
from pyamplify.bezier import bezier_expr, bezier_matrix, bezier_terms, falling

TAUS = np.linspace(0.0, 1.0, 11)
ORDERS = range(0, 9)
DERS = range(0, 4)


def bernstein(P, t):
    n = len(P) - 1
    return sum(math.comb(n, i) * t ** i * (1 - t) ** (n - i) * P[i] for i in range(n + 1))


def bernstein_deriv(P, t, d):
    """d-th derivative: hodograph control points n (P_{i+1} - P_i), applied d times."""
    Q = list(P)
    for _ in range(d):
        n = len(Q) - 1
        if n == 0:
            return 0.0
        Q = [n * (Q[i + 1] - Q[i]) for i in range(n)]
    return bernstein(Q, t)


def ctl(n, seed=0):
    return list(np.random.default_rng(100 * n + seed).uniform(-2, 2, n + 1))


@pytest.mark.parametrize("n", ORDERS)
def test_curve_equals_bernstein(n):
    P = ctl(n)
    for t in TAUS:
        assert abs(bezier_expr(P, float(t), 0) - bernstein(P, t)) <= 1e-12 * max(1, max(map(abs, P)))


@pytest.mark.parametrize("n", ORDERS)
@pytest.mark.parametrize("d", [1, 2, 3])
def test_derivatives(n, d):
    P = ctl(n, d)
    h = 1e-5
    scale = max(1.0, *(abs(bernstein_deriv(P, t, d)) for t in TAUS))
    for t in TAUS:
        got = bezier_expr(P, float(t), d)
        assert abs(got - bernstein_deriv(P, t, d)) <= 1e-12 * scale * 10 ** d
        fd = (bezier_expr(P, t + h, d - 1) - bezier_expr(P, t - h, d - 1)) / (2 * h)
        assert abs(got - fd) <= 1e-6 * scale


def test_derivative_beyond_degree_is_zero():
    assert bezier_expr([1.0, 2.0], 0.3, 2) == 0.0
    assert bezier_terms(1, 2) == []
    assert bezier_expr([3.0], 0.7, 0) == 3.0


@pytest.mark.parametrize("n", ORDERS)
def test_matrix_falling_factorial(n):
    def a(j, k):
        return k - min(j, k - 1)
    B = bezier_matrix(n)
    assert len(B) == n + 1 and all(len(row) == n + 1 for row in B)
    for r in range(n + 1):
        for c in range(n + 1):
            if c > r:
                assert B[r][c] == 0.0
                continue
            f1 = falling(n, r) / (math.factorial(c) * math.factorial(r - c))
            f2 = math.prod((n - j) / (a(j, c) * a(j, r - c)) for j in range(r))
            assert B[r][c] == pytest.approx((-1) ** (r - c) * f1, rel=1e-15)
            assert B[r][c] == pytest.approx((-1) ** (r - c) * f2, rel=1e-12)
    # tau^T B P reproduces the Bernstein form
    P = ctl(n, 7)
    for t in TAUS:
        tv = np.array([t ** r for r in range(n + 1)])
        assert abs(tv @ np.array(B) @ np.array(P) - bernstein(P, t)) <= 1e-10


def test_falling():
    assert falling(5, 0) == 1 and falling(5, 2) == 20 and falling(3, 4) == 0
    assert falling(8, 8) == math.factorial(8)


@pytest.mark.parametrize("n", ORDERS)
@pytest.mark.parametrize("d", DERS)
def test_terms_nonzero(n, d):
    B = bezier_matrix(n)
    terms = bezier_terms(n, d)
    assert all(coef != 0.0 for _, _, coef in terms)
    assert all(r >= d and c <= r for r, c, _ in terms)
    expect = {(r, c) for r in range(d, n + 1) for c in range(r + 1) if B[r][c] != 0}
    assert {(r, c) for r, c, _ in terms} == expect


def _data():
    return {None: {
        "BEZ_LBLS": {None: ["a", "b"]},
        "bez": {("a", "DER"): 2, ("a", "CP_ROW"): 2, ("a", "CP_COL"): 6,
                ("b", "DER"): 2, ("b", "CP_ROW"): 1, ("b", "CP_COL"): 6},
        "BEZ_SUBGRID": {"a": [1], "b": [1, 2]},
        "bez_subgrid": {("a", 1, "BEG"): 0, ("a", 1, "END"): 3,
                        ("b", 1, "BEG"): 2, ("b", 1, "END"): 5,
                        ("b", 2, "BEG"): 5, ("b", 2, "END"): 7},
        "bez_ctls_seed": {("a", 1, 1, 3): 0.5},
    }}


def _instance():
    m = AbstractModel()
    bezier.declare_grid(m)
    m.GRID0 = Set(ordered=True, initialize=lambda m: sorted([*m.BEZ_GRID, 2.5, 6.5]))
    bezier.declare(m)
    return m.create_instance(data=_data())


def test_declare_structure():
    i = _instance()
    assert list(i.BEZ_GRID) == list(range(0, 8))
    assert len(i.bez_ctls) == 2 * 6 + 1 * 6 * 2
    assert value(i.bez_ctls["a", 1, 1, 3]) == 0.5 and value(i.bez_ctls["a", 1, 0, 0]) == 0
    assert i.bez_tau["b", 2, 5].bounds == (0, 1)
    assert ("b", 1, 5) in i.bez_tau and ("b", 2, 4) not in i.bez_tau
    assert ("a", 1, 2.5) in i.bez_tau and ("b", 2, 6.5) in i.bez_tau  # stage points too
    assert len(i.bez_y) == 2 * 3 * 5 + 1 * 3 * (5 + 4)


def test_declare_matches_pure_functions():
    i = _instance()
    rng = np.random.default_rng(3)
    for idx in i.bez_ctls:
        i.bez_ctls[idx].set_value(float(rng.uniform(-1, 1)))
    for idx in i.bez_tau:
        i.bez_tau[idx].set_value(float(rng.uniform(0, 1)))
    for (l, s, r, d, k) in i.bez_y:
        P = [value(i.bez_ctls[l, s, r, c]) for c in range(6)]
        t = value(i.bez_tau[l, s, k])
        assert abs(value(i.bez_y[l, s, r, d, k]) - bezier_expr(P, t, d)) <= 1e-12
        assert abs(value(i.bez_y[l, s, r, d, k]) - bernstein_deriv(P, t, d)) <= 1e-10


def test_derivatives_above_the_degree_are_structural_zeros():
    """A constant curve (one control point) has no derivative entries; bez_value gives 0."""
    from pyamplify.bezier import bez_value
    from pyamplify.errors import DataError

    m = AbstractModel()
    bezier.declare_grid(m)
    m.GRID0 = Set(ordered=True, initialize=lambda m: list(m.BEZ_GRID))
    bezier.declare(m)
    i = m.create_instance(data={None: {
        "BEZ_LBLS": {None: ["c"]}, "bez": {("c", "DER"): 2, ("c", "CP_ROW"): 2, ("c", "CP_COL"): 1},
        "BEZ_SUBGRID": {"c": [1]}, "bez_subgrid": {("c", 1, "BEG"): 0, ("c", 1, "END"): 2},
        "bez_ctls_seed": {("c", 1, 1, 0): 0.25}}})
    assert {d for (_, _, _, d, _) in i.bez_y} == {0}
    assert value(bez_value(i, "c", 1, 1, 0, 2)) == 0.25
    assert bez_value(i, "c", 1, 1, 2, 2) == 0.0
    with pytest.raises(DataError, match="DER"):
        bez_value(i, "c", 1, 1, 3, 2)
