# aidrive.run: the same log as the CLI, overrides, errors mapped to the CLI's exit classes,
# the GIL released while it simulates.
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import aidrive
from conftest import HIERARCHICAL, OSCILLATOR, read_csv


def test_a_runs_arrays_units_and_labels_match_the_cli_csv(cli, tmp_path):
    out = tmp_path / "cli"
    r = cli("run", HIERARCHICAL, "--set", "time.duration=0.3", "--set", "plant.on_box=true",
            "--out", str(out), "--no-plot", "-q")
    assert r.returncode == 0, r.stderr
    log = aidrive.run(HIERARCHICAL, set={"plant.on_box": True}, duration=0.3)
    rows = read_csv(out / "log.csv")
    header, body = rows[0], np.array(rows[1:], dtype=float)
    # Every CSV column, found under its semantic name, holds the very same doubles.
    by_log = {v: k for k, v in log.attrs["columns"].items()}
    assert list(log)[0] == "t" and np.array_equal(log["t"], body[:, 0])
    assert [by_log[c] for c in header[1:]] == list(log)[1:]
    for j, name in enumerate(header[1:], start=1):
        assert np.array_equal(log[by_log[name]], body[:, j]), name
    # Units and labels are those of log.columns.csv; labelled elements get semantic names.
    described = {row[0]: row for row in read_csv(out / "log.columns.csv")[1:]}
    for name, (_, label, unit, doc) in described.items():
        assert log.attrs["units"][by_log[name]] == unit
        assert log.attrs["labels"][by_log[name]] == label
        assert log.attrs["docs"][by_log[name]] == doc
    assert by_log["plant.truth[0]"] == "plant.truth.v_x"
    assert log.attrs["units"]["plant.truth.v_x"] == "m/s"
    assert by_log["plant.truth[2]"] == "plant.truth.yaw_rate"
    assert by_log["top.mu_x[0]"] == "top.mu_x[0]"  # no label: the log name
    # The log's own names and whole ports look up too.
    assert np.array_equal(log["plant.truth[0]"], log["plant.truth.v_x"])
    assert log["plant.encoders"].shape == (len(log["t"]), 2)


def test_overrides_apply_as_with_set_and_duration_wins(tmp_path):
    base = aidrive.run(OSCILLATOR, duration=8)
    assert base["t"][-1] == 8.0
    # Static gain of the oscillator: position -> after / omega2.
    assert base["plant.out[0]"][-1] == pytest.approx(1 / 4.0, abs=0.02)
    log = aidrive.run(OSCILLATOR, set={"force.after": 2, "params.omega2": 8.0,
                                       "params.damping": 4, "time.duration": 100},
                      duration=8, out=tmp_path)
    assert log["t"][-1] == 8.0
    assert log["plant.out[0]"][-1] == pytest.approx(2 / 8.0, abs=0.01)
    assert log["force.out[0]"][-1] == 2.0
    # The record says what was overridden, as the CLI's does.
    assert log.attrs["record"]["overrides"] == ["force.after=2", "params.omega2=8.0",
                                                "params.damping=4", "time.duration=100",
                                                "time.duration=8.0"]
    assert log.attrs["record"]["status"]["result"] == "completed"


def test_a_diagram_may_be_given_as_yaml_text():
    text = open(OSCILLATOR).read()
    log = aidrive.run(text, set=["force.after=3"], duration=2)
    assert log["force.out[0]"][-1] == 3.0 and log.attrs["diagram_name"] == "damped_oscillator"


def test_a_typo_in_a_set_key_raises_input_error_naming_it():
    with pytest.raises(aidrive.InputError) as e:
        aidrive.run(OSCILLATOR, set={"force.aftr": 2}, duration=1)
    assert "force.aftr" in str(e.value) and "after" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_a_bad_diagram_raises_input_error_at_file_line_col(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("diagram: bad\nblocks:\n  a: {type: stepp}\n")
    with pytest.raises(aidrive.InputError) as e:
        aidrive.run(str(bad))
    assert str(e.value).startswith(f"{bad}:3:")
    assert "stepp" in str(e.value) and "step" in str(e.value)


def test_a_diverging_run_raises_runtime_error_with_the_log_so_far():
    with pytest.raises(aidrive.RuntimeError) as e:
        aidrive.run(OSCILLATOR, set={"params.damping": -4.0, "time.bound": 100}, duration=30)
    assert isinstance(e.value, aidrive.DivergenceError)
    assert isinstance(e.value, RuntimeError)  # the built-in one: except RuntimeError catches it
    assert "exceeds the divergence bound" in str(e.value)
    log = e.value.log
    assert 1.0 < log["t"][-1] < 30.0 and log.attrs["stats"]["completed"] is False


def test_the_gil_is_released_while_it_simulates(tmp_path):
    # The main thread sees the log grow while the run is under way. With the GIL held through
    # the run it could not look before the run had ended, and would see one size only. (poll
    # is long: the waiting thread runs no Python, which would hand the GIL over, meanwhile.)
    result = {}
    worker = threading.Thread(target=lambda: result.update(
        log=aidrive.run(OSCILLATOR, duration=200, out=tmp_path, poll=1e3)))
    worker.start()
    log_csv, sizes = tmp_path / "log.csv", set()
    while "log" not in result and worker.is_alive():
        if log_csv.exists():
            sizes.add(log_csv.stat().st_size)
        time.sleep(0.001)
    worker.join()
    assert result["log"]["t"][-1] == 200
    assert len(sizes - {0}) >= 2, sizes


def test_a_stop_event_stops_the_run_at_its_next_hit(tmp_path):
    stop = threading.Event()
    result = {}
    worker = threading.Thread(target=lambda: result.update(
        log=aidrive.run(OSCILLATOR, duration=2e4, out=tmp_path, stop=stop, poll=0.01)))
    worker.start()
    log_csv = tmp_path / "log.csv"
    while worker.is_alive() and not (log_csv.exists() and log_csv.stat().st_size > 1 << 16):
        time.sleep(0.005)
    stop.set()
    worker.join()
    log = result["log"]
    assert log.interrupted and log["t"][-1] < 2e4
    assert log.attrs["stats"]["t_end"] == log["t"][-1]
    assert log.attrs["record"]["status"]["exit"] == 130


def test_an_interpreter_without_numpy_is_told_what_to_install():
    child = subprocess.run(
        [sys.executable, "-c", "import sys; sys.modules['numpy'] = None; import aidrive"],
        capture_output=True, text=True)
    assert child.returncode != 0
    assert "aidrive needs numpy" in child.stderr and "python3-numpy" in child.stderr, child.stderr
