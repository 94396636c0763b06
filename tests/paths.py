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
