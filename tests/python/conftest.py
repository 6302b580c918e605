"""Fixtures of the Python module's tests: the C++ reference program and the example files."""
import json
import os
import subprocess

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("CIMPC_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
TRAJOPT_DIR = os.path.join(SOURCE_DIR, "examples", "trajopt")


@pytest.fixture(scope="session")
def reference():
    """Evaluates a request with the C++ API (tests/python/reference.cpp) and returns its JSON."""
    program = os.environ.get("CIMPC_PYTHON_REFERENCE")
    if not program:
        pytest.fail("CIMPC_PYTHON_REFERENCE is not set: run the tests through ctest (the 'python' test)")

    def run(request):
        done = subprocess.run([program], input=json.dumps(request), capture_output=True, text=True, check=False)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    return run


def assert_close(actual, expected, name=""):
    """Equal to 1e-12 relative to the larger of 1 and the entry's size (bitwise in practice)."""
    actual = np.asarray(actual, dtype=float)
    expected = np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, f"{name}: shape {actual.shape} vs {expected.shape}"
    scale = np.maximum(1.0, np.abs(expected))
    worst = np.max(np.abs(actual - expected) / scale) if actual.size else 0.0
    assert worst <= 1e-12, f"{name}: differs by {worst:.3g} (relative)"
