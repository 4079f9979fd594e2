#!/usr/bin/python3
"""The cost of flying from a Python loop: N runs of D s through helisim.run (no files, the log kept
in memory) against the same N runs through `helisim campaign --jobs 1` (one process, no logs).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/run_vs_campaign.py --runs 100 --repeat 3

The campaign is the quick campaign's flight (scenarios/examples/fdi.yaml, the FDI in the loop, wind
and mass drawn at random) without faults or calibration; the Python loop flies the runs its plan
lists (helisim.campaign_runs), so both sides fly the same seeds and values. Prints the median over
the repeats of each side's wall time (s), their ratio, and the median per-run time of the loop.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import helisim

CAMPAIGN = """format_version: 1
name: python_bench
scenario: {scenario}
seed: 2024
duration: {duration}
parameters:
  wind.w20: {{dist: uniform, min: 5, max: 15.433}}
  wind.mean_speed: {{dist: normal, mean: 3, stddev: 1, min: 0, max: 6}}
  vehicle.mass: {{dist: normal, mean: 8.2, stddev: 0.15, min: 7.8, max: 8.6}}
fault_free_runs: {runs}
outputs: {{plots: false}}
"""


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    top = os.path.abspath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--duration", type=float, default=30.0, help="s of flight per run")
    ap.add_argument("--repeat", type=int, default=1, help="alternating repeats of both sides (medians)")
    ap.add_argument("--helisim", default=os.path.join(top, "build", "tools", "helisim"))
    ap.add_argument("--scenario", default=os.path.join(top, "scenarios", "examples", "fdi.yaml"))
    a = ap.parse_args()

    tmp = tempfile.mkdtemp(prefix="helisim-python-bench-")
    path = os.path.join(tmp, "bench.yaml")
    with open(path, "w") as f:
        f.write(CAMPAIGN.format(scenario=a.scenario, duration=a.duration, runs=a.runs))
    plan = helisim.campaign_runs(path)
    cli_s, py_s, per_run = [], [], []
    for rep in range(a.repeat):
        out = os.path.join(tmp, f"cli{rep}")
        t0 = time.perf_counter()
        subprocess.run([a.helisim, "campaign", path, "--out", out, "--jobs", "1", "--quiet", "--no-plots"],
                       check=True, stdout=subprocess.DEVNULL)
        cli_s.append(time.perf_counter() - t0)

        t0 = time.perf_counter()
        results = []  # (status, s flown, false alarms) of each run; the logs are dropped as a loop would
        for p in plan:
            t1 = time.perf_counter()
            r = helisim.run(p.scenario, seed=p.seed, duration=p.duration, overrides=dict(p.overrides))
            per_run.append(time.perf_counter() - t1)
            results.append((r.status, r.summary["duration_s"], sum(r.summary["false_alarms"].values())))
            del r
        py_s.append(time.perf_counter() - t0)
        # the same runs: status, flown time and false alarms of every run as runs.csv has them
        runs = helisim._read_runs_csv(os.path.join(out, "runs.csv"))
        for i, (status, flown, alarms) in enumerate(results):
            assert status == runs["status"][i], (i, status, runs["status"][i])
            assert flown == runs["duration_flown"][i], i
            assert alarms == runs["false_alarms"][i], i
        print(f"repeat {rep + 1}: campaign --jobs 1 {cli_s[-1]:.2f} s, Python loop {py_s[-1]:.2f} s", flush=True)

    c, p = statistics.median(cli_s), statistics.median(py_s)
    print(f"{a.runs} runs of {a.duration:g} s, {a.repeat} repeat(s): median wall time campaign --jobs 1 {c:.2f} s, "
          f"Python loop {p:.2f} s; Python / campaign = {p / c:.3f}; median per run in Python "
          f"{1e3 * statistics.median(per_run):.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
