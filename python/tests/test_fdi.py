# helisim.identify, load_model and FdiMonitor against helisim identify and helisim fdi.
import numpy as np
import pytest

from conftest import cli, read_csv_columns, same_bits, src

INPUTS = ["u_col", "u_lat", "u_lon", "u_ped"]
OUTPUTS = ["gyro_x", "gyro_y", "gyro_z"]


def test_identify_on_a_simulated_log_matches_the_cli_model_file(helisim, cli_default_log, tmp_path):
    log = str(cli_default_log / "log.csv")
    cli("identify", log, "--inputs", ",".join(INPUTS), "--outputs", ",".join(OUTPUTS), "--per-output",
        "--out", tmp_path / "bank.yaml")
    bank = helisim.identify(log, inputs=INPUTS, outputs=OUTPUTS, per_output=True)
    assert isinstance(bank, helisim.Bank) and len(bank) == 3 and bank.outputs == OUTPUTS
    with open(tmp_path / "bank.yaml") as f:
        assert bank.to_yaml() == f.read()
    bank.save(tmp_path / "py_bank.yaml")
    with open(tmp_path / "bank.yaml") as a, open(tmp_path / "py_bank.yaml") as b:
        assert a.read() == b.read()
    m = bank[0]
    assert m.A.shape == (m.order, m.order) and m.B.shape == (m.order, 4) and m.K.shape == (m.order, 1)
    assert m.fit[0]["output"] == "gyro_x" and m.fit[0]["one_step_vaf"] > 50
    # from arrays (the same doubles): the same matrices
    cols = read_csv_columns(log)
    from_arrays = helisim.identify({n: cols[n] for n in ["t"] + INPUTS + OUTPUTS}, inputs=INPUTS, outputs=OUTPUTS)
    for a, b in zip(bank, from_arrays):
        for name in ("A", "B", "C", "D", "K", "input_offset", "output_offset", "input_scale", "output_scale"):
            assert same_bits(getattr(a, name), getattr(b, name)), name
    # one model on all outputs, and load_model of either file kind
    # (at the automatic order: on 60 s of flight a joint model of three gyros at a small fixed order
    # predicts gyro_x worse than its mean, which identify refuses since issue 14)
    cli("identify", log, "--inputs", ",".join(INPUTS), "--outputs", ",".join(OUTPUTS), "--order", "auto",
        "--out", tmp_path / "model.yaml")
    model = helisim.identify(log, inputs=INPUTS, outputs=OUTPUTS, per_output=False, order="auto")
    assert isinstance(model, helisim.Model) and model.order >= 1
    with open(tmp_path / "model.yaml") as f:
        assert model.to_yaml() == f.read()
    assert isinstance(helisim.load_model(tmp_path / "model.yaml"), helisim.Model)
    loaded = helisim.load_model(tmp_path / "bank.yaml")
    assert isinstance(loaded, helisim.Bank) and loaded.to_yaml() == bank.to_yaml()
    pred = model.predict(np.column_stack([cols[n] for n in INPUTS]), np.column_stack([cols[n] for n in OUTPUTS]))
    assert pred.shape == (len(cols["t"]), 3)


def test_identify_errors_name_the_problem(helisim, cli_default_log, tmp_path):
    log = str(cli_default_log / "log.csv")
    with pytest.raises(helisim.InputError) as e:
        helisim.identify(log, inputs=INPUTS, outputs=["no_such"])
    assert "no_such" in str(e.value)
    bad = tmp_path / "bad_model.yaml"
    bad.write_text("format_version: 1\ndt: 0.01\n")
    with pytest.raises(helisim.InputError) as e:
        helisim.load_model(bad)
    assert e.value.file == str(bad)


def test_monitor_alarms_equal_helisim_fdi_on_the_same_log(helisim, cli_default_log, tmp_path):
    log = cli_default_log / "log.csv"
    banks = src("scenarios", "banks")
    faults = tmp_path / "stuck.yaml"
    faults.write_text("faults:\n  - {channel: gyro_z, type: stuck, start: 40, duration: 10}\n")
    out = tmp_path / "fdi"
    cli("fdi", f"{banks}/okid.yaml", log, "--thresholds", f"{banks}/okid.thresholds.yaml", "--config",
        f"{banks}/monitor.yaml", "--inject", faults, "--no-plots", "--out", out)
    ref = read_csv_columns(out / "log.csv")  # inputs, the channels after the injection, res_, alarm_
    orig = read_csv_columns(log)
    mon = helisim.FdiMonitor(f"{banks}/okid.yaml", thresholds=f"{banks}/okid.thresholds.yaml",
                             config=f"{banks}/monitor.yaml", sample_dt=0.01)
    u = np.column_stack([ref[n] for n in mon.input_names])
    y = np.column_stack([ref[n] for n in mon.output_names])
    env = helisim.envelope_samples(*(orig[n] for n in ("est_vel_x", "est_vel_y", "est_vel_z", "est_pitch", "est_roll")))
    # sample by sample for the first 10 s ...
    n_step = 1000
    alarms, residuals = [], []
    for k in range(n_step):
        assert mon.step(u[k], y[k], env[k]) == "ok"
        alarms.append(mon.alarm.copy())
        residuals.append(mon.residual.copy())
    # ... then the rest at once
    rest = mon.run(u[n_step:], y[n_step:], env[n_step:])
    alarm = np.vstack([np.array(alarms), rest["alarm"]])
    residual = np.vstack([np.array(residuals), rest["residual"]])
    for j, ch in enumerate(mon.residual_channels):
        assert same_bits(alarm[:, j].astype(np.float64), ref[f"alarm_{ch}"]), ch
        assert same_bits(residual[:, j], ref[f"res_{ch}"]), ch
    assert alarm[:, mon.residual_channels.index("gyro_z.flat")].max() == 2  # the stuck gyro is declared
    assert mon.samples == len(u)
    kinds = {e["kind"] for e in rest["events"]}
    assert "fdi_alarm" in kinds
    # run_log does what helisim fdi does with the envelope columns (here on the injected log + the estimate)
    fresh = helisim.FdiMonitor(f"{banks}/okid.yaml", thresholds=f"{banks}/okid.thresholds.yaml",
                               config=f"{banks}/monitor.yaml", sample_dt=0.01)
    cols = dict(ref)
    cols.update({n: orig[n] for n in orig if n.startswith("est_")})
    again = fresh.run_log(cols)
    assert np.array_equal(again["alarm"], alarm)


def test_monitor_with_thresholds_as_a_dict(helisim):
    bank = helisim.load_model(src("scenarios", "banks", "okid.yaml"))
    mon = helisim.FdiMonitor(bank, thresholds={ch: 1e9 for ch in ["gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y",
                                                                     "acc_z", "mag_x", "mag_y", "mag_z", "gps_x",
                                                                     "gps_y", "gps_z"]}, sample_dt=0.01)
    assert mon.thresholds["gyro_x"] == 1e9
    u = np.zeros(len(mon.input_names))
    y = np.zeros(len(mon.output_names))
    y[0] = np.nan
    assert mon.step(u, y) == "rejected_non_finite_output"
    assert mon.counters["rejected_non_finite_output"] == 1 and mon.samples == 0
    with pytest.raises(helisim.InputError):
        helisim.FdiMonitor(bank, thresholds={"no_such_channel": 1.0}, sample_dt=0.01)
