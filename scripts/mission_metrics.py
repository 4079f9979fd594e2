#!/usr/bin/env python3
"""Tracking figures of a run whose reference moves (log.csv with ref_* columns), as quoted in
docs/model.md "Flying the envelope":
  python3 scripts/mission_metrics.py OUT/log.csv [--cruise 10]
cross-track: the true position's horizontal offset from the reference across the reference's
direction of motion while it moves faster than 1 m/s; speed error: |ground speed - reference speed|
where the reference is at its cruise speed (--cruise, default the largest reference speed)."""
import argparse
import csv
import math

ap = argparse.ArgumentParser()
ap.add_argument("log")
ap.add_argument("--cruise", type=float, default=None)
a = ap.parse_args()
rows = list(csv.DictReader(open(a.log)))
col = lambda k: [float(r[k]) for r in rows]
x, y, z = col("pos_x"), col("pos_y"), col("pos_z")
vx, vy = col("vel_x"), col("vel_y")
rx, ry, rz = col("ref_pos_x"), col("ref_pos_y"), col("ref_pos_z")
rvx, rvy = col("ref_vel_x"), col("ref_vel_y")
roll, pitch = col("roll"), col("pitch")
rs = [math.hypot(a_, b_) for a_, b_ in zip(rvx, rvy)]
cruise = a.cruise if a.cruise is not None else max(rs)
cross, speed_err, alt_err = [], [], []
for i in range(len(rows)):
    alt_err.append(abs(z[i] - rz[i]))
    if rs[i] < 1.0:
        continue
    ux, uy = rvx[i] / rs[i], rvy[i] / rs[i]
    cross.append(-(x[i] - rx[i]) * uy + (y[i] - ry[i]) * ux)
    if abs(rs[i] - cruise) < 1e-6:
        speed_err.append(abs(math.hypot(vx[i], vy[i]) - rs[i]))
deg = 180 / math.pi
print(f"rows {len(rows)}, flown {rows[-1]['t']} s")
print(f"max tilt: roll {max(map(abs, roll)) * deg:.1f} deg, pitch {max(map(abs, pitch)) * deg:.1f} deg")
print(f"max ground speed: {max(math.hypot(a_, b_) for a_, b_ in zip(vx, vy)):.2f} m/s (reference {max(rs):.2f})")
if cross:
    rms = math.sqrt(sum(c * c for c in cross) / len(cross))
    print(f"cross-track error: RMS {rms:.3f} m, max {max(map(abs, cross)):.3f} m over {len(cross) / 100:.1f} s moving")
if speed_err:
    print(f"speed error at the cruise speed {cruise:.2f} m/s: max {max(speed_err):.3f} m/s over {len(speed_err) / 100:.1f} s")
print(f"altitude error: max {max(alt_err):.3f} m")
print(f"final distance to the reference: {math.dist((x[-1], y[-1], z[-1]), (rx[-1], ry[-1], rz[-1])):.3f} m")
