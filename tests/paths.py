"""Where the tests find the repository and the original Amplify data (shared/ beside the clone)."""
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = Path(os.environ.get("PYAMPLIFY_REFERENCE_DATA",
                                ROOT.parent / "shared" / "reference" / "amplify-data"))
