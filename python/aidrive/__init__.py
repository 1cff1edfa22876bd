"""aidrive from Python: run diagrams in-process, read run folders and study tables.

    import aidrive
    log = aidrive.run("examples/damped_oscillator.yaml", set={"params.damping": 1.0},
                      duration=20)
    log["plant.out[0]"], log.attrs["units"]          # numpy arrays, units, labels
    df = aidrive.load("runs/damped_oscillator")      # a pandas DataFrame (or a Table)
    table = aidrive.load_study("runs/oscillator_study")

A run loads its diagram exactly as `aidrive run --set ...` does (the same loader, overrides,
error messages and run record); the simulation runs with the GIL released, and Ctrl-C stops
it at its next sample hit with a complete log (KeyboardInterrupt, the log on its `.log`).
Bad input raises InputError (a ValueError; the message names file:line:col as the CLI
prints it), a runtime failure RuntimeError (DivergenceError when the divergence guard
stopped it); both carry the log up to the failure on `.log` when the run had started.
See docs/python.md.
"""

import difflib
import math
import os
import re
import sys

try:
    import numpy as np
except ImportError as _missing:  # another python3 first on PATH (pyenv, a virtualenv)
    raise ImportError(
        f"aidrive needs numpy, which {sys.executable} cannot import ({_missing}); "
        "README's set-up installs Debian's python3-numpy for /usr/bin/python3: run "
        "/usr/bin/python3, or install numpy for this interpreter (docs/python.md)") from _missing

# Plugins (shared libraries adding block types) take the engine's symbols from the
# program that loads them: the extension shares its symbols (RTLD_GLOBAL), as the CLI does.
_flags = sys.getdlopenflags()
sys.setdlopenflags(_flags | os.RTLD_GLOBAL)
try:
    from . import _aidrive
finally:
    sys.setdlopenflags(_flags)

InputError = _aidrive.InputError
RuntimeError = _aidrive.RuntimeError  # noqa: A001 (a subclass of the built-in one)
DivergenceError = _aidrive.DivergenceError

__all__ = ["run", "load", "load_study", "Table", "InputError", "RuntimeError",
           "DivergenceError", "semantic_names", "version"]


def version():
    """aidrive's version and the git commit it was built from (as `aidrive --version`)."""
    return _aidrive.version()


class Table(dict):
    """Columns by name, each a 1-D numpy array, in the log's (or table's) order.

    `attrs` holds the metadata a pandas DataFrame gets as DataFrame.attrs: for a log
    "units", "labels", "docs" and "columns" (each a dict by column name; "columns" gives
    the log's own name, e.g. "plant.truth[0]" for "plant.truth.v_x"), and "stats",
    "record", "diagram" where known. A log column may also be looked up by its log name
    ("plant.truth[0]") and a whole port by "block.port" (a 2-D array, one column per element).
    """

    def __init__(self, columns=(), attrs=None):
        super().__init__(columns)
        self.attrs = attrs or {}

    def __missing__(self, key):
        by_log = {v: k for k, v in self.attrs.get("columns", {}).items()}
        if key in by_log:
            return self[by_log[key]]
        port = [k for k, v in sorted(self.attrs.get("columns", {}).items(),
                                     key=lambda kv: _element_index(kv[1]))
                if _port_of(v) == key]
        if port:
            return np.column_stack([self[k] for k in port])
        known = list(self) + list(by_log)
        near = difflib.get_close_matches(str(key), known, n=1)
        raise KeyError(f"no column {key!r}" + (f" (did you mean {near[0]!r}?)" if near else ""))

    @property
    def interrupted(self):
        """The run was stopped by a request (Ctrl-C, `stop`) before its duration."""
        return bool(self.attrs.get("stats", {}).get("interrupted", False))

    def to_pandas(self):
        """A pandas.DataFrame of the columns, with `attrs` as DataFrame.attrs."""
        import pandas as pd
        df = pd.DataFrame(dict(self))
        df.attrs.update(self.attrs)
        return df


_ELEMENT = re.compile(r"^(.*)\[(\d+)\]$")


def _port_of(name):
    m = _ELEMENT.match(name)
    return m.group(1) if m else name


def _element_index(name):
    m = _ELEMENT.match(name)
    return int(m.group(2)) if m else -1


def _identifier(label):
    return re.sub(r"[^0-9A-Za-z_]+", "_", label).strip("_")


def semantic_names(columns):
    """Column names after what each element carries: "plant.truth[0]" labelled "v_x" ->
    "plant.truth.v_x" ("yaw rate (gyro)" -> "yaw_rate_gyro"). `columns` is a list of
    (name, label); an element without a label, or whose label another element of the same
    port shares, keeps its log name."""
    labels_of_port = {}
    for name, label in columns:
        labels_of_port.setdefault(_port_of(name), []).append(_identifier(label))
    out = []
    for name, label in columns:
        port, ident = _port_of(name), _identifier(label)
        unique = ident and labels_of_port[port].count(ident) == 1 and _ELEMENT.match(name)
        out.append(f"{port}.{ident}" if unique else name)
    return out


def _log_table(raw, attrs):
    """A Table from the extension's log (names, arrays, columns' (name, label, unit, doc))."""
    described = {c[0]: c for c in raw["columns"]}
    logged = raw["names"][1:]
    keys = semantic_names([(n, described.get(n, (n, ""))[1]) for n in logged])
    table = Table([("t", raw["arrays"][0])] + list(zip(keys, raw["arrays"][1:])), attrs)
    table.attrs["columns"] = dict(zip(keys, logged))
    table.attrs["labels"] = {k: described.get(n, (n, ""))[1] for k, n in zip(keys, logged)}
    table.attrs["units"] = {"t": "s"}
    table.attrs["units"].update(
        {k: described[n][2] if n in described else "" for k, n in zip(keys, logged)})
    table.attrs["docs"] = {k: described[n][3] if n in described else "" for k, n in zip(keys, logged)}
    return table


def _yaml_value(v):
    """A Python value as the YAML text of a --set value."""
    if v is None:
        return "~"
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)  # the shortest text that reads back to the same double
    if isinstance(v, str):
        return v
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ",".join(_yaml_value(x) for x in v) + "]"
    raise TypeError(f"cannot pass a {type(v).__name__} as an override value")


def _overrides(set, duration):  # noqa: A002 (the CLI's name)
    if set is None:
        sets = []
    elif isinstance(set, dict):
        sets = [f"{k}={_yaml_value(v)}" for k, v in set.items()]
    elif isinstance(set, str):
        sets = [set]
    else:
        sets = [str(s) for s in set]
    if duration is not None:
        sets.append(f"time.duration={_yaml_value(float(duration))}")
    return sets


def _stop_check(stop):
    if stop is None:
        return None
    if hasattr(stop, "is_set"):
        return stop.is_set
    if callable(stop):
        return stop
    raise TypeError("stop must be a threading.Event (or anything with is_set()) or a callable")


def run(diagram, set=None, duration=None, *, out=None, plugins=(), stop=None,  # noqa: A002
        poll=0.05):
    """Runs a diagram in this process and returns its log as a Table of numpy arrays.

    diagram   a diagram file (or a run record, runs/x/run.yaml), or YAML text (any string
              holding a newline)
    set       overrides as `aidrive run --set` takes them: {"params.damping": 1.0,
              "force.after": [2], "plant.noise": None (deletes it)} or ["key=value", ...]
    duration  time.duration in s (an override applied after `set`)
    out       a folder to write log.csv, log.columns.csv and run.yaml into, as `aidrive run
              --out DIR --no-plot` does (default: nothing is written)
    plugins   shared libraries of block types to load (as --plugin), besides the diagram's
              own `plugins:` list
    stop      a threading.Event (or a callable returning true) that stops the run at its
              next hit when set, checked every `poll` seconds
    Keys are the semantic column names (semantic_names); log.attrs holds units, labels,
    docs, the log names ("columns"), the solver counters ("stats") and, with `out`, the
    run record ("record").
    """
    text = isinstance(diagram, str) and "\n" in diagram
    path = diagram if text else os.fspath(diagram)
    command = "python: aidrive.run (" + " ".join(sys.argv) + ")"
    raw = _aidrive.run(path, text, _overrides(set, duration), [os.fspath(p) for p in plugins],
                       os.fspath(out) if out is not None else "", command,
                       _stop_check(stop), float(poll))
    attrs = {"stats": raw["stats"], "diagram_name": raw["name"], "resolved": raw["resolved"]}
    if out is not None:
        doc = _aidrive.read_yaml(os.path.join(os.fspath(out), "run.yaml"))
        attrs["record"] = doc.pop("record", {})
        attrs["diagram"] = doc
    log = _log_table(raw, attrs)
    failure = raw["python_error"]
    if failure is None and raw["error"] is not None:
        kind, message = raw["error"]
        failure = {"input": InputError, "divergence": DivergenceError}.get(kind, RuntimeError)(
            message)
    if failure is not None:
        failure.log = log
        raise failure
    return log


def _pandas_wanted(pandas):
    if pandas is False:
        return False
    try:
        import pandas  # noqa: F401
        return True
    except ImportError:
        if pandas:
            raise
        return False


def load(run_dir, pandas=None):
    """Reads a run folder: its log.csv (and log.columns.csv) and run.yaml.

    Returns a pandas DataFrame when pandas is installed (pandas=False: a Table of numpy
    arrays; pandas=True: pandas or ImportError). Columns have the semantic names of
    semantic_names ("plant.truth.v_x"), t first; attrs holds "units", "labels", "docs",
    "columns" (the log's own names), "record" (the run record's `record:` section: commit,
    overrides, solver, counters, status) and "diagram" (the resolved diagram).
    A path to a log.csv is taken too.
    """
    run_dir = os.fspath(run_dir)
    log_path = run_dir if run_dir.endswith(".csv") else os.path.join(run_dir, "log.csv")
    folder = os.path.dirname(log_path)
    attrs = {}
    record_path = os.path.join(folder, "run.yaml")
    if os.path.exists(record_path):
        doc = _aidrive.read_yaml(record_path)
        attrs["record"] = doc.pop("record", {})
        attrs["diagram"] = doc
        attrs["stats"] = attrs["record"].get("counters", {})
    table = _log_table(_aidrive.read_log(log_path), attrs)
    return table.to_pandas() if _pandas_wanted(pandas) else table


_METRIC_UNITS = {"rise_time": "s", "settling_time": "s", "overshoot": "%", "stable": ""}


def _study_table_path(path):
    """The table of a study: a .csv given, or the one its manifest (study.yaml) names."""
    if path.endswith(".csv"):
        return path, None
    manifest_path = os.path.join(path, "study.yaml")
    manifest = _aidrive.read_yaml(manifest_path) if os.path.exists(manifest_path) else None
    candidates = []
    if manifest and manifest.get("table"):
        candidates += [manifest["table"], os.path.join(path, os.path.basename(manifest["table"]))]
    candidates.append(os.path.join(path, "RESULTS.csv"))
    for c in candidates:
        if os.path.exists(c):
            return c, manifest
    raise InputError(f"'{path}' holds no study table (no study.yaml naming one, no RESULTS.csv)")


def _metric_units(manifest, logs_dir):
    """Each metric's unit, from the study file's metric kinds and signals (best effort: a
    mean or peak has its signal's unit, read from the first run's log.columns.csv)."""
    units = {}
    try:
        study = _aidrive.read_yaml(manifest["file"])
        first = manifest["runs"][0]["name"] if manifest.get("runs") else None
        cols = {}
        if first:
            raw = os.path.join(logs_dir, first, "log.csv")
            if os.path.exists(raw):
                cols = {c[0]: c[2] for c in _aidrive.read_log(raw)["columns"]}
        for m in study.get("metrics", []):
            kind, signal = m.get("kind", ""), m.get("signal")
            signals = signal if isinstance(signal, list) else [signal]
            units[m["name"]] = _METRIC_UNITS.get(
                kind, next((cols[s] for s in signals if s in cols), ""))
    except (InputError, KeyError, TypeError, IndexError, AttributeError):
        pass
    return units


def load_study(path, pandas=None):
    """Reads a study's table (RESULTS.csv; `path` is the study's log folder holding
    study.yaml, or the .csv itself): one row per run, the columns run, group, ok, status,
    t_end and one per metric (NaN where a metric is undefined).

    Returns a pandas DataFrame when pandas is installed (pandas=False: a Table); attrs
    holds "manifest" (study.yaml: the study file, aidrive's commit, each run's outcome),
    "units" (t_end in s; each metric's from its kind and signal) and "runs" (run name ->
    its folder, for load()).
    """
    path = os.fspath(path)
    table_path, manifest = _study_table_path(path)
    rows = _aidrive.read_csv(table_path)
    if not rows or rows[0][:5] != ["run", "group", "ok", "status", "t_end"]:
        raise InputError(f"'{table_path}' is not an aidrive study table "
                         "(header run,group,ok,status,t_end,...)")
    header, body = rows[0], rows[1:]
    for i, r in enumerate(body):
        if len(r) != len(header):
            raise InputError(f"{table_path}:{i + 2}: {len(r)} fields, the header has "
                             f"{len(header)}")

    def numbers(j):
        return np.array([float(r[j]) if r[j] != "" else np.nan for r in body], dtype=float)

    columns = [("run", np.array([r[0] for r in body], dtype=object)),
               ("group", np.array([r[1] for r in body], dtype=object)),
               ("ok", np.array([r[2] == "1" for r in body], dtype=bool)),
               ("status", np.array([r[3] for r in body], dtype=object)),
               ("t_end", numbers(4))]
    columns += [(header[j], numbers(j)) for j in range(5, len(header))]
    logs_dir = path if os.path.isdir(path) else os.path.dirname(table_path)
    attrs = {"manifest": manifest or {}, "units": {"t_end": "s"}, "table": table_path,
             "runs": {r[0]: os.path.join(logs_dir, r[0]) for r in body}}
    if manifest:
        attrs["units"].update(_metric_units(manifest, logs_dir))
    table = Table(columns, attrs)
    return table.to_pandas() if _pandas_wanted(pandas) else table
