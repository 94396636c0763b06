"""Test setup: the console scripts of this environment (ipopt, bonmin, ...) come first on PATH.

A portfolio program missing there (an environment installed before it was added to
pyproject.toml) is provided as a small script calling the same entry point.
"""
import os
import shutil
import sys
import tempfile

os.environ["PATH"] = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")


def _provide_missing_programs() -> None:
    from pyamplify.solvers.portfolio import SOLVERS

    missing = [name for name in SOLVERS if shutil.which(name) is None]
    if not missing:
        return
    folder = tempfile.mkdtemp(prefix="pyamplify-test-bin-")
    for name in missing:
        path = os.path.join(folder, name)
        with open(path, "w") as f:
            f.write(f"#!{sys.executable}\nimport sys\nfrom pyamplify.solvers.portfolio import main\n"
                    "sys.exit(main())\n")
        os.chmod(path, 0o755)
    os.environ["PATH"] = folder + os.pathsep + os.environ["PATH"]


_provide_missing_programs()
