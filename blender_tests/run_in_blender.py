"""Runs pytest inside Blender's Python: blender -b --python blender_tests/run_in_blender.py -- ARGS."""
import sys

import pytest

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else ["blender_tests"]
code = pytest.main(args + ["-p", "no:cacheprovider"])
sys.stdout.flush()
sys.exit(int(code))
