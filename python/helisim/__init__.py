"""helisim from Python: fly the closed-loop helicopter simulator, identify OKID models, run the FDI
monitor and Monte Carlo campaigns, and read their data as NumPy arrays, in this process.

Units are SI throughout (s, m, m/s, rad, rad/s, m/s^2, Hz) unless a name says otherwise
(``heading_deg``); each log column's unit is in ``RunResult.units``. The C++ core releases the GIL
while it flies, identifies, monitors a batch of samples or runs a campaign, so Python threads fly in
parallel; runs are pure functions of their scenario and seed (no global state).

    import helisim
    r = helisim.run("scenarios/default.yaml", seed=3, overrides={"wind.w20": 10.0, "vehicle.mass": 8.4})
    r.summary["status"], r.columns["gyro_z"], r.events[:3]

Errors: bad input raises ``helisim.InputError`` (a ValueError; ``ScenarioError`` is the same class)
with the command line's message and ``file``, ``line``, ``column``, ``key``; ``OutputError`` (an
OSError), ``UsageError``, ``SetupError`` and ``IdentificationError`` as the command line's exit codes
distinguish them.
"""

import collections
import json
import math
import os
import tempfile
import threading

import numpy as np

from . import _helisim as _core
from ._helisim import (Bank, IdentificationError, InputError, Model, OutputError, Scenario, ScenarioError,
                       SetupError, UsageError)

__version__ = _core.__version__

__all__ = [
    "run", "load_scenario", "RunResult", "Event", "identify", "load_model", "FdiMonitor", "envelope_samples",
    "campaign", "campaign_runs", "load_training", "Scenario", "Model", "Bank", "InputError", "ScenarioError",
    "OutputError", "UsageError", "SetupError", "IdentificationError",
]

Event = collections.namedtuple("Event", ["t", "kind", "channel", "detail"])
Event.__doc__ = "A line of events.csv: t (s), kind (fault_onset, fdi_alarm, status, ...), channel, detail."


def _in_main_thread():
    return threading.current_thread() is threading.main_thread()


def _yaml_text(value):
    """A Python value as the YAML text of a key-path override (numbers in shortest round-trip form)."""
    if isinstance(value, str):
        return value  # YAML text as given: "threshold", "[{channel: gyro_z, type: stuck, start: 10}]"
    if isinstance(value, bool) or isinstance(value, np.bool_):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)  # shortest text that reads back to the same double
    if isinstance(value, (list, tuple, dict, np.ndarray)):
        if isinstance(value, np.ndarray):
            value = value.tolist()
        return json.dumps(value, allow_nan=False)  # JSON is YAML flow style
    raise TypeError(f"override value {value!r}: give a number, bool, str (YAML text), list or dict")


def _override_pairs(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        items = overrides.items()
    else:
        items = list(overrides)
    return [(str(k), _yaml_text(v)) for k, v in items]


def load_scenario(path, overrides=None, seed=None, duration=None):
    """Loads and validates a scenario file exactly as ``helisim run``/``helisim check`` do.

    path: the scenario YAML file. overrides: {key path: value}, e.g. {"wind.w20": 10.0 (m/s),
    "vehicle.mass": 8.4 (kg), "faults": "[{channel: gyro_z, type: stuck, start: 10}]"}; a str value
    is YAML text, numbers are written in shortest round-trip form. seed: master seed (int >= 0).
    duration: s of flight. Returns a Scenario. Raises InputError (file, line, column, key) for any
    bad input, with the command line's message.
    """
    return _core._load_scenario(os.fspath(path), _override_pairs(overrides),
                                None if seed is None else int(seed),
                                None if duration is None else float(duration))


def _pandas():
    try:
        import pandas
        return pandas
    except ImportError:
        return None


class RunResult:
    """The result of helisim.run.

    columns: {name: 1-D float64 array} of log.csv's columns (one row per control tick; t in s);
    units, docs: {name: unit}, {name: meaning} (docs/file-formats.md); log: a pandas DataFrame of the
    columns when pandas is installed, else the same dict as columns; events: [Event(t s, kind,
    channel, detail)] as events.csv; summary: summary.json as a dict (status, integrator counts,
    trim, FDI outcomes); status: "completed", "crashed", "diverged", "integrator_failure" or
    "interrupted"; scenario: the Scenario flown; out: the output directory (None without one);
    files: the files written there.
    """

    def __init__(self, scenario, raw, out):
        self.scenario = scenario
        self.out = out
        names = raw["names"]
        self.units = dict(zip(names, raw["units"]))
        self.docs = dict(zip(names, raw["docs"]))
        self.columns = dict(zip(names, raw["data"])) if raw["data"] is not None else {}
        self.events = [Event(*e) for e in raw["events"]]
        self.summary_json = raw["summary_json"]
        self.summary = json.loads(raw["summary_json"])
        self.events_csv = raw["events_csv"]
        self.files = list(raw["files"])
        self._frame = None

    @property
    def status(self):
        """How the run ended: completed, crashed, diverged, integrator_failure, interrupted."""
        return self.summary["status"]

    @property
    def log(self):
        """The log as a pandas DataFrame (pandas installed) or as the dict `columns`."""
        pd = _pandas()
        if pd is None:
            return self.columns
        if self._frame is None:
            self._frame = pd.DataFrame(self.columns)
        return self._frame

    def __repr__(self):
        return (f"<helisim.RunResult {self.scenario.name!r} seed {self.scenario.seed}: {self.status} at "
                f"{self.summary['status_time_s']} s, {len(self.columns.get('t', []))} rows>")


def run(scenario, seed=None, overrides=None, duration=None, out=None, log=True, write_log=True, plots=True,
        force=False):
    """Flies a scenario in closed loop in this process and returns a RunResult.

    scenario: a scenario file path or a Scenario from load_scenario. seed (int), overrides ({key
    path: value}) and duration (s): as load_scenario (a path only). out: a directory to write the
    command line's files into (scenario.resolved.yaml, log.csv, summary.json, events.csv and, with
    plots, the PNGs); refused if it exists and is not empty unless force. log: keep the log in
    memory (RunResult.columns); write_log: write out/log.csv. The GIL is released while flying;
    from the main thread, Ctrl-C ends the run (status interrupted) and raises KeyboardInterrupt.
    A simulated crash or divergence is a result (its status), not an exception.
    """
    if isinstance(scenario, Scenario):
        if seed is not None or overrides or duration is not None:
            raise TypeError("seed, overrides and duration apply to a scenario file: pass the path, or set them "
                            "in load_scenario")
        sc = scenario
    else:
        sc = load_scenario(scenario, overrides=overrides, seed=seed, duration=duration)
    out_dir = None if out is None else os.fspath(out)
    raw = _core._fly(sc, out_dir, bool(log), bool(write_log), bool(plots), bool(force), _in_main_thread())
    return RunResult(sc, raw, out_dir)


# ---- identification ----

def _as_columns(data):
    """(origin, {name: array}) of one log given as a RunResult, a dict of arrays or a DataFrame."""
    if isinstance(data, RunResult):
        origin = os.path.join(data.out, "log.csv") if data.out else f"<run {data.scenario.name} seed {data.scenario.seed}>"
        return origin, data.columns
    if isinstance(data, dict):
        return "<arrays>", data
    pd = _pandas()
    if pd is not None and isinstance(data, pd.DataFrame):
        return "<DataFrame>", {c: data[c].to_numpy() for c in data.columns}
    raise TypeError(f"a log is a CSV path, a RunResult, a dict of arrays or a DataFrame, not {type(data).__name__}")


def identify(logs, inputs, outputs, per_output=True, markov=20, order="auto", realization="era",
             offset_window=0.0, method="okid", t_from=None, t_to=None, decimate=1):
    """Identifies an OKID model (or the seed paper's per-output bank) from logs, as ``helisim identify``.

    logs: one log or a list of them; a log is a CSV path (log.csv, an imported flight), a RunResult,
    or a dict / DataFrame of arrays with a uniform time column "t" (s). inputs, outputs: column
    names (e.g. ["u_col", "u_lat", "u_lon", "u_ped"] (rad), ["gyro_x", "gyro_y"] (rad/s)).
    per_output: one model per output driven by all inputs (returns a Bank), else one model on all
    outputs (returns a Model). markov: p, observer Markov parameters. order: n, or "auto" (the
    largest gap of the Hankel singular values). realization: "era" or "era-dc". offset_window: s
    (0: operating point = mean over all data). method: "okid" or "arx". t_from, t_to: s, the time
    range used from each log. decimate: N (keep every N-th row; the model's dt becomes N dt) or
    {output: N} (per_output only). The GIL is released while identifying.
    """
    if isinstance(logs, (str, os.PathLike, RunResult, dict)) or (_pandas() and isinstance(logs, _pandas().DataFrame)):
        logs = [logs]
    inputs, outputs = list(inputs), list(outputs)
    sources = []
    for item in logs:
        if isinstance(item, (str, os.PathLike)):
            sources.append(os.fspath(item))
            continue
        origin, cols = _as_columns(item)
        names = ["t"] + [n for n in inputs + outputs if n != "t"]
        missing = [n for n in names if n not in cols]
        if missing:
            raise InputError(f"{origin}: no column {', '.join(repr(n) for n in missing)}; available columns: "
                             f"{', '.join(cols)}")
        sources.append((origin, names, [np.asarray(cols[n], dtype=np.float64).tolist() for n in names]))
    if order == "auto":
        order_n = 0
    elif isinstance(order, (int, np.integer)) and order >= 1:
        order_n = int(order)
    else:
        raise InputError(f"order must be a positive integer or 'auto', got {order!r}")
    if isinstance(decimate, dict):
        unknown = [k for k in decimate if k not in outputs]
        if unknown:
            raise InputError(f"decimate: {unknown[0]!r} is not one of the outputs")
        factors = [int(decimate.get(o, 1)) for o in outputs]
    else:
        factors = [int(decimate)] * len(outputs)
    return _core._identify(sources, inputs, outputs, bool(per_output), int(markov), order_n, realization,
                           float(offset_window), method, None if t_from is None else float(t_from),
                           None if t_to is None else float(t_to), factors)


def load_model(path):
    """Reads a model file (returns a Model) or a bank file (returns a Bank), strictly, as every
    command does; InputError with file, line and key for a malformed one."""
    return _core._load_model(os.fspath(path))


# ---- the FDI monitor ----

def envelope_samples(v_north, v_east, v_down, pitch, roll):
    """The identification envelope's samples of velocities (m/s, north east down) and attitudes (rad):
    an N x 4 array of (horizontal speed m/s, |vertical speed| m/s, |pitch| rad, |roll| rad), computed
    as the C++ monitor's users do (fdi::MakeEnvelopeSample)."""
    a = [np.atleast_1d(np.asarray(x, dtype=np.float64)) for x in (v_north, v_east, v_down, pitch, roll)]
    return _core._envelope_samples(*a)


def _threshold_list(thresholds):
    out = []
    for ch, v in thresholds.items():
        if isinstance(v, dict):
            out.append((str(ch), float(v["threshold"]), float(v.get("mean", 0.0)), float(v.get("stddev", 1.0))))
        else:
            out.append((str(ch), float(v), 0.0, 1.0))
    return out


class FdiMonitor:
    """The FDI monitor (fdi/monitor.h): the bank of observers, residuals (seed paper eq. 4.1),
    detectors and identification envelope, one sample at a time; the same code as in the loop and
    ``helisim fdi``.

    bank: a Bank, a Model, or a model/bank file path. thresholds: a thresholds file (from ``helisim
    calibrate``), or {residual channel: threshold} or {channel: {"threshold", "mean", "stddev"}}
    (CUSUM/GLR standardization); None: the config's, or none (statistics only, nothing declared).
    config: a monitor configuration file (``helisim fdi --config``: a scenario's fdi: keys except
    bank) or the same as a dict; None: defaults. sample_dt: s between samples (default: the bank's
    smallest model dt).
    """

    def __init__(self, bank, thresholds=None, config=None, sample_dt=None):
        if isinstance(bank, (str, os.PathLike)):
            bank = load_model(bank)
        if isinstance(bank, Model):
            bank = Bank([bank])
        config_path = config_yaml = None
        if isinstance(config, (str, os.PathLike)):
            config_path = os.fspath(config)
        elif isinstance(config, dict):
            config_yaml = json.dumps(config)
        elif config is not None:
            raise TypeError("config: a file path or a dict")
        thr_path = thr_list = None
        if isinstance(thresholds, (str, os.PathLike)):
            thr_path = os.fspath(thresholds)
        elif isinstance(thresholds, dict):
            thr_list = _threshold_list(thresholds)
        elif thresholds is not None:
            raise TypeError("thresholds: a file path or a dict")
        self._m = _core._Monitor(bank, config_path, config_yaml, thr_path, thr_list,
                                 None if sample_dt is None else float(sample_dt))

    def step(self, u, y, envelope=None):
        """One sample: u (input_names order, raw units: rad for the controls), y (output_names order,
        raw sensor units), envelope (horizontal_speed m/s, vertical_speed m/s, pitch rad, roll rad;
        None: inside). Returns "ok" or why the sample was rejected ("rejected_non_finite_output",
        ...); a rejected sample changes nothing. Then read residual, statistic, alarm, ..."""
        env = None if envelope is None else [float(x) for x in envelope]
        return self._m.step(np.asarray(u, dtype=np.float64), np.asarray(y, dtype=np.float64), env)

    def run(self, u, y, envelope=None):
        """N samples at once (GIL released): u N x m, y N x q, envelope N x 4 (see envelope_samples)
        or None. Returns a dict of arrays, one row per sample: residual, statistic,
        persistent_statistic (N x residual channels), alarm (uint8: 0 none, 1 warning, 2 alarm),
        prediction (N x q, raw units), status (uint8, 0 = ok), and events (list of dicts: sample,
        t s, kind, channel, detail, statistic, threshold)."""
        u = np.ascontiguousarray(np.atleast_2d(np.asarray(u, dtype=np.float64)))
        y = np.ascontiguousarray(np.atleast_2d(np.asarray(y, dtype=np.float64)))
        env = None if envelope is None else np.ascontiguousarray(np.asarray(envelope, dtype=np.float64))
        return self._m.run(u, y, env)

    def run_log(self, log):
        """Runs the monitor over a log as ``helisim fdi`` does (without injected faults): log is a
        RunResult, a dict of columns or a CSV path; u and y from the input_names and output_names
        columns; the envelope from the navigation estimate (est_vel_*, est_pitch, est_roll), else
        the true state (vel_*, pitch, roll), else not checked."""
        if isinstance(log, (str, os.PathLike)):
            with open(log) as f:
                names = f.readline().strip().split(",")
            data = np.loadtxt(log, delimiter=",", skiprows=1, ndmin=2)
            cols = {n: data[:, i] for i, n in enumerate(names)}
        else:
            cols = _as_columns(log)[1]
        u = np.column_stack([cols[n] for n in self.input_names])
        y = np.column_stack([cols[n] for n in self.output_names])
        env = None
        for pre in ("est_", ""):
            keys = [pre + k for k in ("vel_x", "vel_y", "vel_z", "pitch", "roll")]
            if all(k in cols for k in keys):
                env = envelope_samples(*(cols[k] for k in keys))
                break
        return self.run(u, y, env)

    def take_events(self):
        """Events since the last call (list of dicts: sample, t s, kind, channel, detail, ...)."""
        return self._m.take_events()

    input_names = property(lambda self: self._m.input_names, doc="inputs step() takes, in order")
    output_names = property(lambda self: self._m.output_names, doc="outputs (sensor channels) step() takes")
    residual_channels = property(lambda self: self._m.residual_channels,
                                 doc="residual channels, in the order of residual, statistic, alarm")
    residual = property(lambda self: self._m.residual, doc="R_k per residual channel (after smoothing)")
    statistic = property(lambda self: self._m.statistic, doc="s_k per residual channel")
    persistent_statistic = property(lambda self: self._m.persistent_statistic,
                                    doc="s~_k per residual channel (NaN during the warm-up)")
    alarm = property(lambda self: self._m.alarm, doc="per residual channel: 0 none, 1 warning, 2 alarm")
    prediction = property(lambda self: self._m.prediction, doc="one-step predictions of the outputs (raw units)")
    isolated_output = property(lambda self: self._m.isolated_output,
                               doc="per residual channel: index into output_names of the output named faulty")
    inside_envelope = property(lambda self: self._m.inside_envelope)
    samples = property(lambda self: self._m.samples, doc="samples taken")
    counters = property(lambda self: self._m.counters, doc="accepted and rejected samples, dropped events")
    thresholds = property(lambda self: self._m.thresholds, doc="{residual channel: threshold}")
    sample_dt = property(lambda self: self._m.sample_dt, doc="s between samples")
    bank = property(lambda self: self._m.bank)


# ---- campaigns ----

class _Record(dict):
    """A dict whose keys are also attributes."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def _read_runs_csv(path):
    import csv
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(header):
        values = [r[j] if j < len(r) else "" for r in body]
        try:
            cols[name] = np.array([float(v) for v in values])
        except ValueError:
            cols[name] = values
    return cols


def campaign(path, out=None, jobs=2, resume=False, training=None, plots=False, progress=None):
    """Flies a Monte Carlo campaign as ``helisim campaign`` (threads; GIL released) and writes its
    files into out (a new temporary directory when None): runs.csv, tables, summary.json, and with
    training a directory for the labelled training data (training.h5, see load_training).

    jobs: worker threads. resume: finish an interrupted campaign in out. plots: draw the PNGs.
    progress: called with a dict (done, total, this_session, elapsed_s s, stage, last_status) as
    runs finish. Returns a dict (attributes too): out, total, done, complete, interrupted, wall_s (s),
    summary (summary.json), runs ({runs.csv column: array or list}), training (the .h5 path or "").
    """
    out = tempfile.mkdtemp(prefix="helisim-campaign-") if out is None else os.fspath(out)
    r = _core._campaign(os.fspath(path), out, int(jobs), bool(resume),
                        None if training is None else os.fspath(training), bool(plots), progress, _in_main_thread())
    res = _Record(r)
    res["summary"] = json.loads(r["summary_json"]) if r["summary_json"] else None
    runs_csv = os.path.join(out, "runs.csv")
    res["runs"] = _read_runs_csv(runs_csv) if os.path.exists(runs_csv) else {}
    return res


def campaign_runs(path):
    """The runs a campaign file plans, without flying them: a list of dicts with run, seed, method,
    case, scenario (the base scenario file), duration (s or None) and overrides ([(key path, YAML
    text)]); run(scenario, seed=seed, duration=duration, overrides=dict(overrides)) flies the same
    run as the campaign does (uncalibrated thresholds: a calibrated campaign replaces them)."""
    return [_Record(d) for d in _core._campaign_runs(os.fspath(path))]


def load_training(path):
    """Reads the HDF5 training export (``helisim campaign --export-training DIR``: DIR/training.h5)
    into NumPy arrays; returns a dict (attributes too) with R runs, S samples, C sensor channels:
    time [S] s; inputs [R, S, 4] rad; sensors [R, S, C] (sensor_units); labels [R, S, C] uint8 (1
    where a fault is active); mask [R, S] uint8 (1 where the sample exists); fresh [R, S, G] uint8;
    residuals [R, S, Q] or None; input_names, input_units, sensor_names, sensor_units, fresh_names,
    residual_names; per run: run, seed, method, case, fault_channel, status, detection_time_s (s, -1
    none); campaign, format_version, control_rate (Hz)."""
    return _Record(_core._load_training(os.fspath(path)))
