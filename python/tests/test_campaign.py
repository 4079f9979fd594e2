# helisim.campaign, campaign_runs and load_training against helisim campaign.
import json

import numpy as np

from conftest import cli, read_csv_columns, same_bits, src

CAMPAIGN = """format_version: 1
name: tiny
scenario: {scenario}
seed: 7
duration: 8
parameters:
  wind.w20: {{dist: uniform, min: 2, max: 6}}
faults:
  channels: [gyro_z]
  start: 4
  types:
    - {{type: stuck}}
  runs_per_cell: 2
fault_free_runs: 1
outputs: {{plots: false, residuals: true}}
"""


def write_campaign(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(CAMPAIGN.format(scenario=src("scenarios", "examples", "fdi.yaml")))
    return path


def test_campaign_and_training_data_equal_the_cli(helisim, tmp_path):
    path = write_campaign(tmp_path)
    cli("campaign", path, "--out", tmp_path / "cli", "--jobs", 2, "--quiet", "--no-plots",
        "--export-training", tmp_path / "cli_training")
    seen = []
    r = helisim.campaign(path, out=tmp_path / "py", jobs=2, training=tmp_path / "py_training",
                         progress=lambda p: seen.append(p["done"]))
    assert r.complete and r.total == 3 and r.done == 3 and seen
    with open(tmp_path / "cli" / "runs.csv", "rb") as a, open(tmp_path / "py" / "runs.csv", "rb") as b:
        assert a.read() == b.read()
    with open(tmp_path / "cli" / "summary.json") as f:
        ref_summary = json.load(f)
    for s in (ref_summary, r.summary):  # wall time, and where the training file went
        s["session"].pop("wall_s")
        s.pop("training")
    assert r.summary == ref_summary
    for name in ("tables.md", "tables.csv", "detection_probability.csv", "false_alarm_rate.csv"):
        with open(tmp_path / "cli" / name, "rb") as a, open(tmp_path / "py" / name, "rb") as b:
            assert a.read() == b.read(), name
    assert list(r.runs["run"]) == [0, 1, 2] and r.runs["case"] == ["fault_free", "stuck", "stuck"]

    t = helisim.load_training(r.training)
    ref = helisim.load_training(tmp_path / "cli_training" / "training.h5")
    R, S, C = t.sensors.shape
    assert (R, S) == (3, 801) and C == len(t.sensor_names) and t.labels.shape == (R, S, C)
    assert t.mask.shape == (R, S) and t.mask.dtype == np.uint8 and t.mask.all()
    assert t.inputs.shape == (R, S, 4) and t.input_names == ["u_col", "u_lat", "u_lon", "u_ped"]
    assert t.time[1] == 0.01 and t.control_rate == 100 and t.campaign == "tiny"
    assert t.residuals is not None and t.residuals.shape[2] == len(t.residual_names)
    for name in ("time", "inputs", "sensors", "residuals", "detection_time_s"):
        assert same_bits(t[name], ref[name]), name
    for name in ("labels", "mask", "fresh", "run", "seed"):
        assert np.array_equal(t[name], ref[name]), name
    assert t.case == ["fault_free", "stuck", "stuck"] and t.fault_channel == ["", "gyro_z", "gyro_z"]
    # the labels mark the stuck gyro from its onset at 4 s
    z = t.sensor_names.index("gyro_z")
    assert t.labels[0, :, z].sum() == 0
    assert t.labels[1, 400:, z].all() and not t.labels[1, :399, z].any()
    # a run of the plan flown with helisim.run is the campaign's run (its training CSV)
    plan = helisim.campaign_runs(path)
    assert [p.run for p in plan] == [0, 1, 2] and plan[1].case == "stuck"
    p = plan[1]
    one = helisim.run(p.scenario, seed=p.seed, duration=p.duration, overrides=dict(p.overrides))
    assert same_bits(one.columns["gyro_z"], t.sensors[1, :, z])
    csv_run = read_csv_columns(tmp_path / "py_training" / "runs" / "run_000001.csv")
    assert same_bits(csv_run["gyro_z"], one.columns["gyro_z"])
