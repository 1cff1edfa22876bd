# Shared by the Python tests (tests/CMakeLists.txt runs each file under ctest with
# PYTHONPATH=<build>/python and AIDRIVE_CLI=<the aidrive command>, from the source tree).
import csv
import os
import subprocess

import pytest

SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OSCILLATOR = os.path.join(SOURCE_DIR, "examples", "damped_oscillator.yaml")
HIERARCHICAL = os.path.join(SOURCE_DIR, "diagrams", "hierarchical.yaml")


@pytest.fixture
def cli():
    """Runs the aidrive command; returns the CompletedProcess."""
    exe = os.environ.get("AIDRIVE_CLI", os.path.join(SOURCE_DIR, "build", "engine", "cli", "aidrive"))

    def call(*args):
        return subprocess.run([exe, *args], capture_output=True, text=True, cwd=SOURCE_DIR)
    return call


def read_csv(path):
    """The rows of a CSV file, by Python's own reader (not aidrive's)."""
    with open(path, newline="") as f:
        return list(csv.reader(f))
