# examples/python/sweep.py runs a (tiny) sweep and writes its figure.
import math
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
    # Overshoot of x'' + c x' + 4 x = step: 100 exp(-pi zeta / sqrt(1 - zeta^2)), zeta = c / 4.
    zeta = 0.4 / 4
    assert float(table[0][1]) == pytest.approx(100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)),
                                               abs=0.2)
    assert float(table[1][1]) == 0.0  # critically damped
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and figure.stat().st_size > 10000
