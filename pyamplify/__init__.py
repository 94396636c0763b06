"""pyamplify: Amplify's trajectory-optimization library as declarative Pyomo models.

    model = pyamplify.amplify_model()      # abstract core (grid, state, tree, dynamics, RK)
    pyamplify.problem(model, ...)          # the AMPL `problem` statement
    result = pyamplify.solve("acrobot")    # problems/acrobot.py + data/acrobot.dat
    M, b = pyamplify.dynamics(data, q, v)  # mass matrix and bias from the model's Expressions
"""
from __future__ import annotations

from pyamplify.core import amplify_model
from pyamplify.problem import control_effort, first_node, last_node, problem
from pyamplify.runge_kutta import quadrature

__version__ = "0.1.0"


def __getattr__(name: str):
    if name in ("solve", "dynamics", "SolveResult"):
        from pyamplify import api

        return getattr(api, name)
    raise AttributeError(name)


__all__ = ["amplify_model", "problem", "quadrature", "control_effort", "first_node", "last_node", "solve", "dynamics", "SolveResult"]
