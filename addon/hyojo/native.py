"""The one place that imports the compiled module, lazily, with a clear error when it is unusable."""
import glob
import os
import sys

_module = None


class NativeModuleError(ImportError):
    """The compiled module is missing or was built for another Python."""


def expected_tag():
    return "cpython-%d%d" % sys.version_info[:2]


def load():
    """Return hyojo._native, importing it on first use."""
    global _module
    if _module is None:
        try:
            from . import _native
        except ImportError as error:
            here = os.path.dirname(os.path.abspath(__file__))
            found = sorted(os.path.basename(p) for p in glob.glob(os.path.join(here, "_native*")))
            raise NativeModuleError(
                "Hyojo's native module cannot be loaded: this Python expects a build tagged %s, found %s "
                "(%s). Rebuild with 'make' in the Hyojo source folder."
                % (expected_tag(), ", ".join(found) or "none", error)) from error
        _module = _native
    return _module
