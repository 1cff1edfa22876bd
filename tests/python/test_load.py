# aidrive.load and aidrive.load_study read back what a run and a study wrote.
import os

import numpy as np
import pytest

import aidrive
from conftest import HIERARCHICAL, SOURCE_DIR, read_csv

pd = pytest.importorskip("pandas")


def test_load_reads_back_a_run_folder_with_units_and_its_record(tmp_path):
    log = aidrive.run(HIERARCHICAL, set={"cmd.after": [0, 0, 0.4]}, duration=0.2, out=tmp_path)
    df = aidrive.load(tmp_path)
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(log)
    for name in log:
        assert np.array_equal(df[name].to_numpy(), log[name]), name  # CSV loses nothing
    assert df.attrs["units"]["plant.truth.v_x"] == "m/s"
    assert df.attrs["columns"]["plant.truth.v_x"] == "plant.truth[0]"
    record = df.attrs["record"]
    assert record["overrides"] == ["cmd.after=[0,0,0.4]", "time.duration=0.2"]
    assert record["status"]["exit"] == 0 and record["counters"]["t_end"] == 0.2
    assert df.attrs["diagram"]["diagram"] == "hierarchical"
    # Without pandas: a Table of numpy arrays with the same attrs.
    table = aidrive.load(tmp_path / "log.csv", pandas=False)
    assert isinstance(table, aidrive.Table) and not isinstance(table, pd.DataFrame)
    assert np.array_equal(table["plant.truth.v_x"], log["plant.truth.v_x"])
    assert table.attrs["units"] == df.attrs["units"]
    # The record runs again to the same log, as `aidrive run runs/x/run.yaml` does.
    again = aidrive.run(tmp_path / "run.yaml")
    assert all(np.array_equal(again[name], log[name]) for name in log)


STUDY = """
study: py_study
report: {report}
logs: {logs}
defaults:
  diagram: examples/damped_oscillator.yaml
  set: [time.duration=6]
runs:
  - {{name: "soft, 0.4", set: [params.damping=0.4], group: under}}
  - {{name: firm, set: [params.damping=4.0], group: over}}
metrics:
  - {{name: "rise [s]", kind: rise_time, signal: "plant.out[0]", from: 1.0}}
  - {{name: "overshoot [%]", kind: overshoot, signal: "plant.out[0]", from: 1.0}}
  - {{name: final, kind: mean, signal: "plant.out[0]", window: [5, 6]}}
"""


def test_load_study_reads_back_the_table_its_manifest_names(cli, tmp_path):
    logs, report = tmp_path / "logs", tmp_path / "report" / "RESULTS.md"
    study = tmp_path / "study.yaml"
    study.write_text(STUDY.format(report=report, logs=logs))
    r = cli("study", str(study), "--no-figures", "-j", "2")
    assert r.returncode == 0, r.stderr
    df = aidrive.load_study(logs)  # the table is not beside the logs: the manifest says where
    rows = read_csv(report.with_suffix(".csv"))
    assert list(df.columns) == rows[0]
    assert list(df["run"]) == ["soft, 0.4", "firm"]  # RFC 4180 quoting read back
    assert list(df["ok"]) == [True, True] and list(df["status"]) == ["ok", "ok"]
    for j, name in enumerate(rows[0][4:], start=4):
        assert np.array_equal(df[name].to_numpy(),
                              [float(r[j]) if r[j] else np.nan for r in rows[1:]], equal_nan=True)
    assert df["overshoot [%]"][0] > 10 > df["overshoot [%]"][1]  # critically damped: ~none
    assert df.attrs["units"] == {"t_end": "s", "rise [s]": "s", "overshoot [%]": "%", "final": ""}
    assert df.attrs["manifest"]["study"] == "py_study"
    # Each run's folder loads as a run.
    firm = aidrive.load(df.attrs["runs"]["firm"])
    assert firm.attrs["record"]["overrides"] == ["time.duration=6", "params.damping=4.0"]
    assert aidrive.load_study(report.with_suffix(".csv"), pandas=False)["run"][1] == "firm"
