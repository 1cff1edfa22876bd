# examples/python/sweep.py runs a (tiny) sweep and writes its figure.
import os
import subprocess
import sys

import pytest

import aidrive

from conftest import SOURCE_DIR

pytest.importorskip("matplotlib")


def test_the_sweep_example_runs_its_sweep_and_draws_the_figure(tmp_path):
    figure = tmp_path / "sweep.png"
    # The package this test imports, wherever PYTHONPATH found it (the script runs elsewhere).
    package_dir = os.path.dirname(os.path.dirname(os.path.abspath(aidrive.__file__)))
    env = dict(os.environ, PYTHONPATH=package_dir, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "sweep.py"),
                        "--damping", "0.4,4", "--duration", "8", "--out", str(figure)],
                       capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0, r.stderr
    table = [line.split() for line in r.stdout.splitlines()[1:3]]
    assert [float(row[0]) for row in table] == [0.4, 4.0]
    assert float(table[0][1]) > 10 and float(table[1][1]) == 0.0  # underdamped overshoots
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and figure.stat().st_size > 10000
