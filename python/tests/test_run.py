# helisim.run and helisim.load_scenario against the command line.
import json
import os
import threading

import numpy as np
import pytest

from conftest import cli, read_csv_columns, same_bits, src

VOLATILE = {"wall_s", "real_time_factor"}  # wall-clock figures of summary.json


def summary_without_wall(s):
    return {k: v for k, v in s.items() if k not in VOLATILE}


def assert_log_equals_csv(columns, csv_path):
    ref = read_csv_columns(csv_path)
    assert list(columns) == list(ref)
    for name in ref:
        assert same_bits(columns[name], ref[name]), f"column {name} differs"


def test_run_log_equals_cli_log_bit_for_bit(helisim, cli_default_log):
    r = helisim.run(src("scenarios", "default.yaml"), seed=3, duration=60)
    assert r.status == "completed"
    assert len(r.columns["t"]) == 6001
    assert_log_equals_csv(r.columns, cli_default_log / "log.csv")
    with open(cli_default_log / "summary.json") as f:
        ref = json.load(f)
    assert summary_without_wall(r.summary) == summary_without_wall(ref)
    with open(cli_default_log / "events.csv") as f:
        assert r.events_csv == f.read()
    assert r.units["gyro_z"] == "rad/s" and r.units["t"] == "s"


def test_fdi_scenario_log_and_files_equal_cli(helisim, tmp_path):
    """With faults and the FDI in the loop (fault labels, res_, alarm_ columns), and the files."""
    scenario = src("scenarios", "examples", "fdi.yaml")
    cli("run", scenario, "--duration", 85, "--no-plots", "--out", tmp_path / "cli")
    r = helisim.run(scenario, duration=85, out=tmp_path / "py", plots=False)
    assert any(n.startswith("alarm_") for n in r.columns) and any(n.startswith("fault_") for n in r.columns)
    assert_log_equals_csv(r.columns, tmp_path / "cli" / "log.csv")
    for name in ("log.csv", "events.csv", "scenario.resolved.yaml"):
        with open(tmp_path / "cli" / name, "rb") as a, open(tmp_path / "py" / name, "rb") as b:
            assert a.read() == b.read(), name
    with open(tmp_path / "py" / "summary.json") as f:
        assert summary_without_wall(json.load(f)) == summary_without_wall(r.summary)
    assert [e.channel for e in r.events if e.kind == "fault_onset"] == ["acc_y", "mag_x", "gyro_z"]
    assert r.summary["faults"][0]["detected"] is True


def test_overrides_apply_and_are_validated(helisim):
    sc = helisim.load_scenario(src("scenarios", "default.yaml"), overrides={"wind.w20": 10.0, "vehicle.mass": 8.4},
                               seed=5, duration=3)
    assert sc.seed == 5 and sc.duration == 3.0
    assert "mass: 8.4" in sc.resolved_yaml and "w20: 10" in sc.resolved_yaml
    a = helisim.run(sc)
    b = helisim.run(src("scenarios", "default.yaml"), seed=5, duration=3)
    assert not same_bits(a.columns["pos_z"], b.columns["pos_z"])  # the heavier helicopter flies otherwise
    # the same overrides give the same run
    c = helisim.run(src("scenarios", "default.yaml"), seed=5, duration=3,
                    overrides={"wind.w20": 10.0, "vehicle.mass": 8.4})
    assert same_bits(a.columns["pos_z"], c.columns["pos_z"])
    with pytest.raises(helisim.InputError) as e:
        helisim.load_scenario(src("scenarios", "default.yaml"), overrides={"vehicle.mass": -1.0})
    assert e.value.key == "vehicle.mass" and "mass" in str(e.value)
    with pytest.raises(helisim.InputError) as e:
        helisim.load_scenario(src("scenarios", "default.yaml"), overrides={"wind.no_such_key": 1})
    assert "no_such_key" in str(e.value)


def test_bad_scenario_raises_with_file_line_and_key(helisim, tmp_path):
    with open(src("scenarios", "default.yaml")) as f:
        lines = f.read().splitlines()
    lineno = next(i for i, l in enumerate(lines) if l.startswith("duration:")) + 1
    lines[lineno - 1] = "duration: -5"
    bad = tmp_path / "bad.yaml"
    bad.write_text("\n".join(lines) + "\n")
    # the included files are relative to the scenario: link them beside it
    for sub in ("vehicles", "sensors"):
        os.symlink(src("scenarios", sub), tmp_path / sub)
    with pytest.raises(helisim.ScenarioError) as e:
        helisim.load_scenario(bad)
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(bad) and e.value.line == lineno and e.value.key == "duration"
    p = cli("check", bad, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"helisim: error: {e.value}"  # the command line's text
    with pytest.raises(helisim.InputError) as e:
        helisim.run(tmp_path / "missing.yaml")
    assert "missing.yaml" in str(e.value)


def test_output_dir_refused_when_not_empty(helisim, tmp_path):
    (tmp_path / "x").write_text("x")
    with pytest.raises(helisim.UsageError):
        helisim.run(src("scenarios", "default.yaml"), duration=1, out=tmp_path, plots=False)


def test_two_threads_fly_the_same_runs_as_sequential(helisim):
    path = src("scenarios", "default.yaml")
    seq = [helisim.run(path, seed=s, duration=10) for s in (11, 12)]
    par = [None, None]

    def fly(i, s):
        par[i] = helisim.run(path, seed=s, duration=10)

    threads = [threading.Thread(target=fly, args=(i, s)) for i, s in enumerate((11, 12))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(seq, par):
        assert list(a.columns) == list(b.columns)
        for n in a.columns:
            assert same_bits(a.columns[n], b.columns[n]), n
        assert a.events == b.events
    assert not same_bits(seq[0].columns["gyro_x"], seq[1].columns["gyro_x"])


def test_log_without_memory_and_pandas_or_dict(helisim):
    r = helisim.run(src("scenarios", "default.yaml"), duration=1, log=False)
    assert r.columns == {} and r.status == "completed"
    r = helisim.run(src("scenarios", "default.yaml"), duration=1)
    try:
        import pandas  # noqa: F401
        assert list(r.log.columns) == list(r.columns)
    except ImportError:
        assert r.log is r.columns
