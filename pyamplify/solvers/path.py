"""Make the AMPL-protocol solver programs of this environment findable by Pyomo."""
from __future__ import annotations

import os
import shutil
import sys


def ensure_solvers_on_path() -> None:
    """Append the interpreter's script folder to PATH when ``ipopt`` is not on it yet.

    A venv used without activation has its console scripts (ipopt, bonmin) beside
    ``sys.executable`` but not on PATH.
    """
    if shutil.which("ipopt") is None:
        os.environ["PATH"] = os.environ.get("PATH", "") + os.pathsep + os.path.dirname(sys.executable)
