#!/bin/bash
# The "What the bank detects" table of docs/fdi.md: for every method (bank), seed, fault kind and channel,
# one 60 s flight (one 3211 per channel, the fault from 41 s for 10 s during the pedal 3211, navigation
# on the truth) through `helisim run`, then one table in the shape of the seed paper's Tables 1-5.
# Usage, from the top of the repository after a build: bash scripts/fdi_tables.sh [helisim] [outdir]
# (576 flights, about 5 minutes on two cores).
set -euo pipefail
H=$(realpath "${1:-build/tools/helisim}")
OUT=${2:-out/fdi_tables}
SRC=$(pwd)
mkdir -p "$OUT"
CHS="gyro_x gyro_y gyro_z acc_x acc_y acc_z mag_x mag_y mag_z gps_x gps_y gps_z"
KINDS="stuck zero drift50 drift25 mult50 mult10"
spec() {
  case $1 in
    stuck) echo "type: stuck";;
    zero) echo "type: stuck, value: 0";;
    drift50) echo "type: drift, offset: 0.5, fraction: true, reference_from: $SRC/scenarios/banks/okid.yaml";;
    drift25) echo "type: drift, offset: 0.25, fraction: true, reference_from: $SRC/scenarios/banks/okid.yaml";;
    mult50) echo "type: multiplicative, factor: 0.5";;
    mult10) echo "type: multiplicative, factor: 0.1";;
  esac
}
jobs=0
for m in okid arx kalman kalman_error20; do for seed in 21 22; do for k in $KINDS; do for ch in $CHS; do
  n=${m}_${seed}_${ch}_$k
  cat > "$OUT/$n.yaml" <<EOT
format_version: 1
duration: 60
seed: $seed
vehicle: $SRC/scenarios/vehicles/xcell60.yaml
wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}
manoeuvres:
  - {type: "3211", channel: col, start: 10, amplitude: 0.010, unit_time: 0.5}
  - {type: "3211", channel: lat, start: 20, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 30, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 40, amplitude: 0.030, unit_time: 0.4}
navigation: {source: truth}
faults:
  - {channel: $ch, start: 41, duration: 10, $(spec $k)}
fdi:
  bank: $SRC/scenarios/banks/$m.yaml
  thresholds: $SRC/scenarios/banks/$m.thresholds.yaml
  collapse_window: 1.0
EOT
  "$H" run "$OUT/$n.yaml" --out "$OUT/$n" --no-plots --no-log --force >/dev/null &
  jobs=$((jobs + 1)); [ $((jobs % 2)) = 0 ] && wait
done; done; done; done
wait
python3 - "$OUT" <<'EOP'
import json, sys
out = sys.argv[1]
order = "gps_x gps_y gps_z acc_x acc_y acc_z mag_x mag_y mag_z gyro_x gyro_y gyro_z".split()
kinds = [("stuck", "stuck at the last value"), ("zero", "stuck at zero"), ("drift50", "drift 50% of the maximum (paper Table 1)"),
         ("drift25", "drift 25% (paper Table 5)"), ("mult50", "output 50% of nominal (Table 3)"), ("mult10", "output 10% of nominal (Table 4)")]
methods = [("okid", "OKID"), ("arx", "ARX"), ("kalman", "Kalman"), ("kalman_error20", "Kalman, 20% error")]
print("| fault | method | " + " | ".join(c.replace("_", " ").upper() for c in order) + " |")
print("|---|---|" + "---|" * 12)
for k, name in kinds:
    for i, (m, label) in enumerate(methods):
        row = []
        for ch in order:
            times, missed = [], 0
            for seed in (21, 22):
                f = json.load(open("%s/%s_%d_%s_%s/summary.json" % (out, m, seed, ch, k)))["faults"][0]
                if f["detected"] and f["detected_by"] == ch: times.append(f["detection_time_s"])
                else: missed += 1
            row.append(("%.2f" % (sum(times) / len(times)) if times else "—") + (" (%d)" % missed if missed else ""))
        print("| %s | %s | " % (name if i == 0 else "", label) + " | ".join(row) + " |")
# false alarms (summary.json false_alarms: alarms on a channel without an active fault), per method
print()
for m, label in methods:
    seen = {}
    for seed in (21, 22):
        for k, _ in kinds:
            for ch in order:
                fa = json.load(open("%s/%s_%d_%s_%s/summary.json" % (out, m, seed, ch, k)))["false_alarms"]
                for c, n in fa.items():
                    if n: seen.setdefault((seed, c), []).append(n)
    total = sum(sum(v) for v in seen.values())
    where = ", ".join("%s seed %d in %d runs" % (c, seed, len(v)) for (seed, c), v in sorted(seen.items()))
    print("false alarms, %s: %d over %d runs%s" % (label, total, 2 * len(kinds) * len(order), (": " + where) if where else ""))
EOP
