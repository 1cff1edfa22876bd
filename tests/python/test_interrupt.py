# Ctrl-C in Python stops a run at its next hit: KeyboardInterrupt, with a complete log.
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

from conftest import OSCILLATOR, read_csv

CHILD = """
import json, sys, aidrive
try:
    aidrive.run(sys.argv[1], duration=1e6, out=sys.argv[2])
except KeyboardInterrupt as e:
    print(json.dumps({"rows": len(e.log["t"]), "t_end": float(e.log["t"][-1]),
                      "stats_t_end": e.log.attrs["stats"]["t_end"]}))
    raise
"""


def test_sigint_ends_a_run_with_keyboard_interrupt_and_a_complete_log(tmp_path):
    child = subprocess.Popen([sys.executable, "-c", CHILD, OSCILLATOR, str(tmp_path)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        log_csv = tmp_path / "log.csv"
        deadline = time.monotonic() + 60
        while not (log_csv.exists() and log_csv.stat().st_size > 1 << 15):
            assert child.poll() is None and time.monotonic() < deadline, child.communicate()
            time.sleep(0.01)
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=30)
    finally:
        if child.poll() is None:  # not stopped by the interrupt: the test fails, the child goes
            child.kill()
            child.wait()
    assert child.returncode != 0 and "KeyboardInterrupt" in err, (out, err)
    seen = json.loads(out)
    rows = read_csv(log_csv)
    # Complete: every row whole, as many as the run returned, ending where it stopped.
    assert all(len(r) == len(rows[0]) for r in rows)
    body = np.array(rows[1:], dtype=float)
    assert len(body) == seen["rows"] and body[-1, 0] == seen["t_end"]
    assert 0 < seen["t_end"] < 1e6
    record = open(tmp_path / "run.yaml").read()
    assert "exit: 130" in record and "result: interrupted" in record
