"""pyamplify: Amplify's trajectory-optimization library as declarative Pyomo models.

    model = pyamplify.amplify_model()      # abstract core (grid, state, tree, dynamics, RK)
    pyamplify.problem(model, ...)          # the AMPL `problem` statement
    result = pyamplify.solve("acrobot")    # problems/acrobot.py + data/acrobot.dat
    M, b = pyamplify.dynamics(data, q, v)  # mass matrix and bias from the model's Expressions

Names are imported on first use, so the solver programs (pyamplify.solvers) start without
loading Pyomo.  With PYAMPLIFY_NEOS_URL set, importing pyamplify (as every problem file does)
points Pyomo's NEOS client there, so `pyomo solve --solver-manager=neos` reaches that server.
"""
from __future__ import annotations

import os
from importlib import import_module

__version__ = "0.1.0"

_EXPORTS = {
    "amplify_model": "pyamplify.core",
    "problem": "pyamplify.statement",
    "control_effort": "pyamplify.statement",
    "first_node": "pyamplify.statement",
    "last_node": "pyamplify.statement",
    "declare_rest_to_rest": "pyamplify.statement",
    "REST_TO_REST": "pyamplify.statement",
    "quadrature": "pyamplify.runge_kutta",
    "solve": "pyamplify.api",
    "dynamics": "pyamplify.api",
    "constraint_kinematics": "pyamplify.api",
    "PhaseKinematics": "pyamplify.api",
    "SolveResult": "pyamplify.api",
    "robot_from_urdf": "pyamplify.urdf",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'pyamplify' has no attribute {name!r}")


if os.environ.get("PYAMPLIFY_NEOS_URL"):
    import_module("pyamplify.neos_client").configure()
