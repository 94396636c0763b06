"""pyamplify: Amplify's trajectory-optimization library as declarative Pyomo models."""
from __future__ import annotations

__version__ = "0.1.0"
