"""Where the tests find the repository and the original Amplify data (shared/ beside the clone).

Tests that read the original Amplify files call ``require_reference()``: without the files
they are skipped on a user's machine, but they fail under CI (``CI`` set), where the
files are laid out beside the clone.
"""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_CANDIDATES = [ROOT.parent / "shared", ROOT.parent.parent / "shared", Path("/work/shared")]
REFERENCE = Path(os.environ.get("PYAMPLIFY_REFERENCE_DATA") or next(
    (c / "reference" / "amplify-data" for c in _CANDIDATES if (c / "reference").is_dir()),
    _CANDIDATES[0] / "reference" / "amplify-data"))


def require_reference(module_level: bool = False) -> Path:
    """REFERENCE if it exists; otherwise skip (fail under CI)."""
    if REFERENCE.is_dir():
        return REFERENCE
    msg = (f"original Amplify data not found at {REFERENCE} "
           "(set PYAMPLIFY_REFERENCE_DATA to the folder of the Amplify .dat files)")
    if os.environ.get("CI"):
        pytest.fail(msg, pytrace=False)
    pytest.skip(msg, allow_module_level=module_level)


def pyomo_cli_objective(tmp_path: Path, demo: str, objective: str, *args: str) -> float:
    """Objective value of ``pyomo solve problems/DEMO.py data/DEMO.dat ARGS`` (the Pyomo CLI)."""
    import json
    import subprocess
    import sys

    out = tmp_path / "results.json"
    subprocess.run([sys.executable, "-m", "pyomo.scripting.pyomo_main", "solve",
                    str(ROOT / "problems" / f"{demo}.py"), str(ROOT / "data" / f"{demo}.dat"),
                    *args, f"--save-results={out}"], check=True, cwd=tmp_path, capture_output=True)
    return json.loads(out.read_text())["Solution"][1]["Objective"][objective]["Value"]
