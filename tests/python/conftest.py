"""Shared fixtures: the package under test and the C++ reference program.

ctest sets PYTHONPATH to build-dir/python and BUBBLES_PY_REFERENCE to the reference program
(python/tests_support/reference.cpp), which prints what the C++ library computes as hex floats.
"""
import os
import pathlib
import subprocess

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("BUBBLES_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))


def _reference_program():
    path = os.environ.get("BUBBLES_PY_REFERENCE")
    if not path:
        pytest.fail("BUBBLES_PY_REFERENCE is not set: run the suite through ctest "
                    "(ctest --test-dir build -R python)")
    return path


class Reference:
    """Runs the C++ reference program and parses its 'name value ...' lines."""

    def __init__(self, program):
        self.program = program

    def __call__(self, *args):
        out = subprocess.run([self.program, *map(str, args)], capture_output=True, text=True,
                             check=True).stdout
        values = {}
        for line in out.splitlines():
            name, *numbers = line.split()
            values[name] = np.array([float.fromhex(x) for x in numbers], dtype=np.float64)
        return values

    def error(self, *args):
        """The message the C++ library throws for these arguments (the program's stderr)."""
        r = subprocess.run([self.program, *map(str, args)], capture_output=True, text=True)
        assert r.returncode == 1, r.stdout
        assert r.stderr.startswith("error: ")
        return r.stderr[len("error: "):].rstrip("\n")


@pytest.fixture(scope="session")
def reference():
    return Reference(_reference_program())


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


def same_bits(a, b):
    """True when the two float64 arrays hold identical bit patterns (NaNs included)."""
    a = np.ascontiguousarray(a, dtype=np.float64).ravel()
    b = np.ascontiguousarray(b, dtype=np.float64).ravel()
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))
