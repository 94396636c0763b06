"""Evaluate Pyomo expressions with named subexpressions shared, not re-expanded.

Pyomo's ``value()`` walks named Expressions as a tree, which is exponential in the depth of
the recursive dynamics (each link's entries reference several of its parent's). This walks
the DAG once: every named Expression is evaluated once per cache.
"""
from __future__ import annotations

from pyomo.core.expr.numvalue import native_types, value


def evaluate(expr, cache: dict | None = None) -> float:
    """Value of ``expr`` at the current variable values; ``cache`` may be shared across calls."""
    cache = {} if cache is None else cache
    return _eval(expr, cache)


def _eval(e, cache: dict) -> float:
    if type(e) in native_types:
        return e
    if not e.is_expression_type():
        return value(e)
    if e.is_named_expression_type():
        key = id(e)
        if key not in cache:
            cache[key] = _eval(e.expr, cache)
        return cache[key]
    return e._apply_operation([_eval(arg, cache) for arg in e.args])
