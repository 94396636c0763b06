"""Test setup: the console scripts of this environment (ipopt, bonmin) come first on PATH."""
import os
import sys

os.environ["PATH"] = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
