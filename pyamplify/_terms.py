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

PATTERN = True  # the factor used in the pattern pass


def view(keys: Iterable, get: Callable | None = None) -> dict:
    """Map each structurally nonzero key to ``get(key)``, or to PATTERN if get is None."""
    return {key: (PATTERN if get is None else get(key)) for key in keys}


def _tup(key) -> tuple:
    return key if isinstance(key, tuple) else (key,)


def component_view(m, name: str, nz_name: str, owner, k=None, symmetric: bool = False) -> dict:
    """View of the entries of ``m.<name>[owner, key, k]`` over the pattern ``m.<nz_name>[owner]``.

    ``owner`` is a link or a tuple of links; k None gives the pattern view. With
    ``symmetric`` the pattern is an upper triangle and both (r, c) and (c, r) are keyed.
    """
    get = None if k is None else (lambda key: getattr(m, name)[_tup(owner) + _tup(key) + (k,)])
    return (symmetric_view if symmetric else view)(getattr(m, nz_name)[owner], get)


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
