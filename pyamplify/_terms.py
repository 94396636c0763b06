"""Build-time sparse algebra shared by the dynamics modules (our presolve).

A row of a spatial quantity is a list of terms ``(coef, factor, ...)``. Factors come from a
*view*: a dict from an entry's index to either ``True`` (pattern pass: which entries are
structurally nonzero) or the Pyomo component entry (expression pass). A quantity's index set
is the set of rows whose term list is non-empty, so no ``0 * x`` term is ever built.
"""
from __future__ import annotations

from functools import reduce
from operator import mul
from typing import Callable, Iterable

from pyomo.environ import Expression, Set

class _Pattern:
    """The factor of the pattern pass: "some nonzero, non-constant value"."""

    def __repr__(self) -> str:
        return "PATTERN"


PATTERN = _Pattern()


def view(keys: Iterable, get: Callable | None = None) -> dict:
    """Map each structurally nonzero key to ``get(key)``, or to PATTERN if get is None."""
    return {key: (PATTERN if get is None else get(key)) for key in keys}


def _tup(key) -> tuple:
    return key if isinstance(key, tuple) else (key,)


def _untup(t: tuple):
    return t[0] if len(t) == 1 else t


def component_view(m, name: str, nz_name: str, owner, k=None, symmetric: bool = False) -> dict:
    """View of the entries of ``m.<name>[owner, key, k]`` over the pattern ``m.<nz_name>[owner]``.

    ``owner`` is a link or a tuple of links; k None gives the pattern view. With
    ``symmetric`` the pattern is an upper triangle and both (r, c) and (c, r) are keyed.
    """
    cache = m.__dict__.setdefault("_view_cache", {})
    key = (name, owner, k)
    if key not in cache:
        get = None if k is None else (lambda e: getattr(m, name)[_tup(owner) + _tup(e) + (k,)])
        cache[key] = (symmetric_view if symmetric else view)(getattr(m, nz_name)[owner], get)
    return cache[key]


def symmetric_view(keys: Iterable, get: Callable | None = None) -> dict:
    """View of a symmetric matrix stored as its upper triangle (r <= c)."""
    out = {}
    for r, c in keys:
        out[r, c] = out[c, r] = PATTERN if get is None else get((r, c))
    return out


def total(terms: list[tuple]):
    """Sum of coef * product(factors) over the terms."""
    parts = []
    for coef, *factors in terms:
        if not factors:
            parts.append(coef)
            continue
        prod = reduce(mul, factors)
        parts.append(prod if coef == 1 else coef * prod)
    return sum(parts[1:], parts[0])


def nonzero(keys: Iterable, terms_of: Callable[[object], list]) -> list:
    """Keys whose term list is non-empty (used by pattern Set rules)."""
    return [key for key in keys if terms_of(key)]


# ---------------------------------------------------------------- constant-folding quantities
#
# A *quantity* <name>[owner, key, k] is declared from ``terms_of(m, owner, key, k)``. Views of
# quantities hold floats for entries that are constant at build time, so products fold them
# into coefficients. The pattern pass (k None) classifies every entry once:
#   no terms           structural zero: absent from views
#   only constants     a float (the sum), no component
#   one term 1 * x     an alias of x, no component
#   anything else      an Expression entry, indexed by <NAME>_NZ[owner]


def term(coef: float, *factors) -> tuple | None:
    """The term coef * factors with float factors folded into coef; None if it vanishes."""
    rest = []
    for f in factors:
        if isinstance(f, (int, float)):
            coef *= f
        else:
            rest.append(f)
    return None if coef == 0 else (coef, *rest)


def terms(*candidates) -> list[tuple]:
    """The candidates that are terms (``term`` returns None for vanishing ones)."""
    return [t for t in candidates if t is not None]


def times(found: list[tuple], factor) -> list[tuple]:
    """The terms multiplied by ``factor`` (a float folds into the coefficients)."""
    return terms(*(term(c, *fs, factor) for c, *fs in found))


def cross(x: dict, y: dict, r: int) -> list[tuple]:
    """Terms of (x cross y)[r] for 3-vector views keyed 1..3."""
    r1, r2 = r % 3 + 1, (r + 1) % 3 + 1
    return terms(*(term(sg, x[a], y[b]) for sg, a, b in ((1.0, r1, r2), (-1.0, r2, r1))
                   if a in x and b in y))


def dot(c: dict, x: dict) -> list[tuple]:
    """Terms of sum_a c[a] x[a] over the keys both views hold."""
    return terms(*(term(1.0, c[a], x[a]) for a in c if a in x))


def not_zero(found: list[tuple]) -> bool:
    """False for an empty term list or constants summing to zero."""
    return _classify(found) != "zero"


def _classify(found: list[tuple]):
    """'zero', a float constant, 'alias' or 'expr' for an entry's pattern-pass terms."""
    if not found:
        return "zero"
    if all(len(t) == 1 for t in found):
        value = sum(t[0] for t in found)
        return "zero" if value == 0 else value
    if len(found) == 1 and len(found[0]) == 2 and found[0][0] == 1.0:
        return "alias"
    return "expr"


def _kinds(m, name: str) -> dict:
    store = m.__dict__.setdefault("_quantity_kinds", {})
    return store.setdefault(name, {})


def declare_quantity(m, name: str, owners: str, keys, terms_of: Callable,
                     grid_of: Callable | None = None, owner_dim: int = 1) -> None:
    """Declare quantity <name>[owner, key, k] for owners of the ordered Set ``owners``.

    ``keys`` is a tuple or a function of the instance returning one; ``grid_of(m, owner)``
    gives the grid points of an owner (default DYN_GRID); ``owner_dim`` is the length of an
    owner tuple. Owners are classified in their set order, so a recursion may read
    the views of owners earlier in the set.
    """
    nz_name = f"{name.upper()}_NZ"

    def keys_of(m) -> tuple:
        return keys(m) if callable(keys) else keys

    def pattern(m, *owner):
        owner = owner[0] if len(owner) == 1 else owner
        ks = keys_of(m)
        kinds = {key: _classify(terms_of(m, owner, key, None)) for key in ks}
        _kinds(m, name)[owner] = {key: kd for key, kd in kinds.items() if kd != "zero"}
        return [key for key, kd in kinds.items() if kd == "expr"]

    def index(m):
        grid = grid_of or (lambda m, o: m.DYN_GRID)
        return [(o, key, k) for o in getattr(m, owners) for key in getattr(m, nz_name)[o]
                for k in grid(m, o)]

    setattr(m, nz_name, Set(getattr(m, owners), dimen=None, ordered=True, initialize=pattern))
    entries = Set(dimen=None, ordered=True, initialize=lambda m: [
        _tup(o) + _tup(key) + (k,) for o, key, k in index(m)])
    setattr(m, f"{name.upper()}_IDX", entries)

    def expression(m, *ix):
        no, nk = owner_dim, len(_tup(keys_of(m)[0]))
        owner, key = _untup(ix[:no]), _untup(ix[no:no + nk])
        return total(terms_of(m, owner, key, ix[-1]))

    setattr(m, name, Expression(entries, rule=expression))


def quantity_view(m, name: str, owner, terms_of: Callable, k=None) -> dict:
    """View key -> float | component | PATTERN of quantity <name> of ``owner`` at k."""
    views = m.__dict__.setdefault("_quantity_views", {})
    if k is not None and (name, owner, k) in views:
        return views[name, owner, k]
    kinds = _kinds(m, name).get(owner, {})
    if k is None:
        return {key: (kd if isinstance(kd, float) else PATTERN) for key, kd in kinds.items()}
    comp, out = getattr(m, name), {}
    for key, kd in kinds.items():
        if isinstance(kd, float):
            out[key] = kd
        elif kd == "expr":
            out[key] = comp[_tup(owner) + _tup(key) + (k,)]
        else:  # an alias: the single factor of its single term
            out[key] = terms_of(m, owner, key, k)[0][1]
    views[name, owner, k] = out
    return out
