#!/bin/bash
# "Read real logs": import, list, identify, validate and (ALFA, SITL quad) FDI on the three logs of
# ../shared/data that nobody on the project wrote: the ALFA Carbon-Z flight (engine failure), the real
# PX4 VTOL "hop" (sample_log_small.ulg) and the PX4 SITL quadrotor (sample_px4_events.ulg).
# Runs exactly the commands docs/real-logs.md's findings rest on and prints the key numbers.
#
# Usage, from anywhere: bash scripts/real_logs_check.sh [helisim] [outdir]
#   helisim  default: build/tools/helisim of this repository, else `helisim` on the PATH
#   outdir   default: /tmp/real_logs_check (the script owns it; its subfolders are rewritten)
#   HELISIM_DATA      data folder (default: ../shared/data next to the repository)
#   HELISIM_MAPS_DIR  import maps (default: scenarios/maps of this repository)
# If the data is absent, it says so and exits 0 ("skipped"). Needs python3 for the few numbers that
# helisim does not print (persistence baseline, raw-data checks); without it those are skipped.
# About 20 s on 2 cores.
# Since issue 14 identify refuses a model worse than its data's mean and runs a held channel at its own
# rate: the studies below pass --keep-poor-fit (they report such models), and the SITL quadrotor's
# --decimate 1 keeps its 4 s windows long enough for the slow channels, as the study was made.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=${2:-/tmp/real_logs_check}
DATA=${HELISIM_DATA:-$ROOT/../shared/data}
export HELISIM_MAPS_DIR=${HELISIM_MAPS_DIR:-$ROOT/scenarios/maps}
MON="$ROOT/scenarios/banks/monitor.yaml"
# absolute: the script works in $OUT
if [ -d "$DATA" ]; then DATA=$(cd "$DATA" && pwd); fi
if [ -d "$HELISIM_MAPS_DIR" ]; then HELISIM_MAPS_DIR=$(cd "$HELISIM_MAPS_DIR" && pwd); fi
ALFA="$DATA/alfa"
SMALL="$DATA/px4/sample_log_small.ulg"
EVENTS="$DATA/px4/sample_px4_events.ulg"
if [ ! -d "$ALFA" ] || [ ! -f "$SMALL" ] || [ ! -f "$EVENTS" ]; then
  echo "real_logs_check: skipped: data not found under $DATA (need alfa/, px4/sample_log_small.ulg, px4/sample_px4_events.ulg; set HELISIM_DATA)"
  exit 0
fi
if [ $# -ge 1 ]; then H=$(realpath -m "$1")
elif [ -x "$ROOT/build/tools/helisim" ]; then H="$ROOT/build/tools/helisim"
else H=$(command -v helisim || true); fi
[ -n "${H:-}" ] && [ -x "$H" ] || { echo "real_logs_check: no helisim binary (give its path as the first argument)" >&2; exit 2; }
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
cd "$OUT"
PY=$(command -v python3 || true)
say() { printf '\n=== %s\n' "$*"; }
run() { printf '$ %s\n' "$*" >&2; "$@"; }   # the command line on stderr, so pipes see only its output
# fdi: its summary lines; validate: its table (header and rows)
fdisum() { grep -E '^[0-9]+ samples|^false alarms|^fault ' || true; }
vtable() { sed -n '2,$p' | grep -v '^VAF = \|^wrote '; }

# Persistence baseline: VAF of y^[k] = y[k-h] (h = 1, 10, 50 ticks), the bar a one-step predictor must beat.
cat > persist.py <<'EOF'
import csv, sys
f, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]); chans = sys.argv[4].split(',')
r = [x for x in csv.DictReader(open(f)) if t0 <= float(x['t']) <= t1]
def var(v):
    m = sum(v) / len(v); return sum((a - m) ** 2 for a in v) / len(v)
print(f"  persistence baseline y^[k] = y[k-h], VAF % on t {t0}..{t1} ({len(r)} rows):  h=1      h=10      h=50")
for c in chans:
    y = [float(x[c]) for x in r]
    v = [100 * (1 - var([y[k] - y[k - h] for k in range(h, len(y))]) / var(y[h:])) for h in (1, 10, 50)]
    print(f"  {c:10s}" + "".join(f"{a:10.2f}" for a in v))
EOF
persist() { if [ -n "$PY" ]; then "$PY" persist.py "$@"; else echo "  (python3 absent: persistence baseline skipped)"; fi; }
# Columns' ranges on a window: name min max std (python3)
ranges() {
  [ -n "$PY" ] || { echo "  (python3 absent: ranges skipped)"; return; }
  "$PY" - "$@" <<'EOF'
import csv, sys, math
f, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]); cols = sys.argv[4].split(',')
r = [x for x in csv.DictReader(open(f)) if t0 <= float(x['t']) <= t1]
for c in cols:
    v = [float(x[c]) for x in r]; m = sum(v) / len(v)
    print(f"  {c:16s} min {min(v):11.4f}  max {max(v):11.4f}  std {math.sqrt(sum((a-m)**2 for a in v)/len(v)):9.4f}  ({len(r)} rows, t {t0}..{t1})")
EOF
}
# fdi's alarms (events.csv) with the time relative to a reference onset (grid time t)
alarms() {  # dir onset_t
  awk -F, -v t0="$2" 'NR > 1 && $2 == "fdi_alarm" { printf "  %8.3f s  (%+7.3f s from the onset)  %-12s %s\n", $1, $1 - t0, $3, $4 }' "$1/events.csv"
}

echo "real_logs_check: helisim $H, data $DATA, maps $HELISIM_MAPS_DIR, out $OUT"

############################################################################ ALFA
say "ALFA (Carbon-Z, ArduPilot, MAVROS CSV folder): list and import with the default map"
run "$H" import --list "$ALFA/" > alfa_list.txt
grep -E '^log:|^map:|^airborne|imu-data_raw \[|imu-mag \[|rc-out \[|raw-fix \[|failure_status' alfa_list.txt
run "$H" import "$ALFA/" --out alfa_default.csv | tee alfa_import.txt
ONSET_TLOG=$(sed -n "s/.*label 'fault_engine': onset at t_log \([0-9.]*\) s.*/\1/p" alfa_import.txt)
# t (the grid time every other command uses) = t_log - t_log of the first grid row
T0=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "t_log") c = i } NR == 2 { print $c; exit }' alfa_default.csv)
ONSET_T=$(awk -v a="$ONSET_TLOG" -v b="$T0" 'BEGIN { printf "%.3f", a - b }')
# Cross-check from the raw files: first %time of failure_status-engines minus the folder's earliest %time
# (awk's doubles lose < 1 us at 1.5e18 ns)
ONSET_RAW=$(awk -F, 'FNR > 1 && (min == "" || $1 + 0 < min + 0) { min = $1 }
  FILENAME ~ /failure_status-engines/ && FNR == 2 { first = $1 } END { printf "%.3f", (first - min) / 1e9 }' "$ALFA"/*.csv)
echo "engine failure: t_log $ONSET_TLOG s (import), $ONSET_RAW s (raw %time); grid t = t_log - $T0 -> onset at t = $ONSET_T s"
echo "channels on the grid (default map; u_aileron is rc/out output 5, output 1 stays at 1500 us):"
ranges alfa_default.csv 0 132 u_aileron,u_elevator,u_throttle,u_rudder
if [ -n "$PY" ]; then
  "$PY" - "$ALFA" <<'EOF'
import csv, glob, sys
r = list(csv.DictReader(open(glob.glob(sys.argv[1] + '/*rc-out.csv')[0])))
print("  rc/out PWM ranges (us):", ", ".join(f"ch{i+1} {min(int(x[f'field.channels{i}']) for x in r)}-{max(int(x[f'field.channels{i}']) for x in r)}" for i in range(8)))
g = list(csv.DictReader(open("alfa_default.csv")))
a, w = [float(x["u_aileron"]) for x in g], [float(x["gyro_x"]) for x in g]
ma, mw = sum(a) / len(a), sum(w) / len(w)
sab = sum((p - ma) * (q - mw) for p, q in zip(a, w))
saa, sww = sum((p - ma) ** 2 for p in a), sum((q - mw) ** 2 for q in w)
print(f"  correlation of u_aileron (rc/out output 5) with gyro_x on the grid: {sab / (saa * sww) ** 0.5:.2f}")
EOF
fi
cp alfa_default.csv alfa.csv
run "$H" import "$ALFA/" --rate 5 --out alfa_5hz.csv | sed -n 3p
AIN=u_aileron,u_elevator,u_throttle,u_rudder
AOUT=gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z

say "ALFA: bank (one model per output), identify t 5-65 s, validate 65-100 s, 10 Hz, p = 20, order auto"
run "$H" identify alfa.csv --inputs $AIN --outputs $AOUT --per-output --keep-poor-fit --order auto --from 5 --to 65 --out alfa_bank.yaml > alfa_identify.txt
grep -E '^model|Hankel' alfa_identify.txt | sed -n '1,4p'; echo "  ..."; grep '^model' alfa_identify.txt | awk '{printf "  %s order %s\n", $4, $6}'
run "$H" validate alfa_bank.yaml alfa.csv --from 65 --to 100 --json alfa_validate.json | vtable
persist alfa.csv 65 100 $AOUT
say "ALFA alternatives (validation 65-100 s unless said)"
echo "-- fixed order 8:"
"$H" identify alfa.csv --inputs $AIN --outputs $AOUT --per-output --keep-poor-fit --order 8 --from 5 --to 65 --out alfa_bank_o8.yaml > /dev/null
run "$H" validate alfa_bank_o8.yaml alfa.csv --from 65 --to 100 | vtable
echo "-- segments swapped: identify 45-105 s, validate 5-45 s:"
"$H" identify alfa.csv --inputs $AIN --outputs $AOUT --per-output --keep-poor-fit --order auto --from 45 --to 105 --out alfa_bank_sw.yaml > /dev/null
run "$H" validate alfa_bank_sw.yaml alfa.csv --from 5 --to 45 | vtable
echo "-- 5 Hz grid, p = 10 (10 steps = 2 s, 50 steps = 10 s):"
"$H" identify alfa_5hz.csv --inputs $AIN --outputs $AOUT --per-output --keep-poor-fit --order auto --markov 10 --from 5 --to 65 --out alfa_bank_5hz.yaml > /dev/null
run "$H" validate alfa_bank_5hz.yaml alfa_5hz.csv --from 65 --to 100 | vtable
echo "-- without the throttle input:"
"$H" identify alfa.csv --inputs u_aileron,u_elevator,u_rudder --outputs $AOUT --per-output --keep-poor-fit --order auto --from 5 --to 65 --out alfa_bank_nothr.yaml > /dev/null
run "$H" validate alfa_bank_nothr.yaml alfa.csv --from 65 --to 100 | vtable

say "ALFA FDI over the engine failure (onset t = $ONSET_T s): calibrate 65-105 s, run 65-132 s"
run "$H" calibrate alfa_bank.yaml alfa.csv --config "$MON" --from 65 --to 105 --false-alarm-rate 1 --out alfa_thr.yaml | sed -n '1,3p;/acc_y \|mag_y \|note/p'
rm -rf alfa_fdi; run "$H" fdi alfa_bank.yaml alfa.csv --thresholds alfa_thr.yaml --config "$MON" --from 65 --to 132 --out alfa_fdi --no-plots | fdisum
echo "alarms (t; pre-onset ones are false alarms; 65-105 s is the calibration data itself):"; alarms alfa_fdi "$ONSET_T"
echo "the throttle in rc/out around the onset (the failure is a throttle cut to 1100 us):"
awk -F, -v t0="$ONSET_T" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["t"] >= t0 - 0.5 && $c["t"] <= t0 + 1.0 { printf "  t %7.2f  u_throttle %.3f  acc_x %7.3f  res_acc_x %7.2f  alarm_acc_x %s\n", $c["t"], $c["u_throttle"], $c["acc_x"], $c["res_acc_x"], $c["alarm_acc_x"] }' alfa_fdi/log.csv
echo "-- fdi from 100 s instead (a cold start 16 s before the onset):"
run "$H" calibrate alfa_bank.yaml alfa.csv --config "$MON" --from 65 --to 110 --false-alarm-rate 1 --out alfa_thr110.yaml > /dev/null
rm -rf alfa_fdi_100; run "$H" fdi alfa_bank.yaml alfa.csv --thresholds alfa_thr110.yaml --config "$MON" --from 100 --to 132 --out alfa_fdi_100 --no-plots | fdisum
alarms alfa_fdi_100 "$ONSET_T" | sed -n 1,3p
echo "-- the bank without the throttle input:"
"$H" calibrate alfa_bank_nothr.yaml alfa.csv --config "$MON" --from 65 --to 105 --false-alarm-rate 1 --out alfa_thr_nothr.yaml > /dev/null
rm -rf alfa_fdi_nothr; run "$H" fdi alfa_bank_nothr.yaml alfa.csv --thresholds alfa_thr_nothr.yaml --config "$MON" --from 65 --to 132 --out alfa_fdi_nothr --no-plots | fdisum
alarms alfa_fdi_nothr "$ONSET_T" | sed -n 1,4p

############################################################################ PX4 VTOL "hop"
say "PX4 sample_log_small.ulg (real CubeOrange VTOL, v1.11): list and import with the default map"
run "$H" import --list "$SMALL" > small_list.txt
grep -E '^log:|^map:|^airborne|^dropouts|^  \[|sensor_combined \[|actuator_controls_0 \[|actuator_outputs \[|vehicle_magnetometer \[|vehicle_gps_position \[' small_list.txt
run "$H" import "$SMALL" --out small.csv | sed -n 2,3p
SAIR0=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $c["airborne"] == 1 { print $c["t"]; exit }' small.csv)
SAIR1=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $c["airborne"] == 1 { t = $c["t"] } END { print t }' small.csv)
echo "airborne column: t $SAIR0 .. $SAIR1 s (grid t = t_log - $(awk -F, 'NR == 2 { print $2 - $1; exit }' small.csv))"
echo "what the sensors show over the whole log and the 'airborne' part:"
ranges small.csv 0 7 acc_z,baro_alt,u_thrust
ranges small.csv "$SAIR0" "$SAIR1" gyro_x,gyro_y,gyro_z,acc_z,u_roll,u_pitch,u_yaw,u_thrust,u_motor1,u_motor2,u_motor3,u_motor4
# The shipped map's u_motor1-4 are actuator_outputs[0] output[0..3]; all 8 outputs and the EKF height:
sed -n '/^airborne:/q;p' "$HELISIM_MAPS_DIR/px4_v1_11_controls.yaml" | sed '/^  - group: motors/,$d' > small_inspect.yaml
cat >> small_inspect.yaml <<'EOF'
  - group: outputs
    topic: actuator_outputs
    flag: true
    channels:
      - {name: pwm1, field: "output[0]"}
      - {name: pwm2, field: "output[1]"}
      - {name: pwm3, field: "output[2]"}
      - {name: pwm4, field: "output[3]"}
      - {name: pwm5, field: "output[4]"}
      - {name: pwm6, field: "output[5]"}
      - {name: pwm7, field: "output[6]"}
      - {name: pwm8, field: "output[7]"}
  - group: lpos
    topic: vehicle_local_position
    flag: true
    channels:
      - {name: lpos_z, field: z}
EOF
sed -n '/^airborne:/,$p' "$HELISIM_MAPS_DIR/px4_v1_11_controls.yaml" >> small_inspect.yaml
sed -i 's/^name: px4_v1_11_controls$/name: px4_v1_11_inspect/' small_inspect.yaml
run "$H" import "$SMALL" --map small_inspect.yaml --out small_inspect.csv | sed -n 2p
ranges small_inspect.csv 0 7 lpos_z
ranges small_inspect.csv "$SAIR0" "$SAIR1" pwm1,pwm2,pwm3,pwm4,pwm5,pwm6,pwm7,pwm8
say "PX4 small: identification on the 'airborne' 1.15 s (200 Hz; inputs actuator_controls_0)"
SIN=u_roll,u_pitch,u_yaw,u_thrust; SOUT=gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z
echo "-- p = 20, identify 2.2-3.0 s, validate 3.0-3.35 s:"
run "$H" identify small.csv --inputs $SIN --outputs $SOUT --per-output --order 2 --keep-poor-fit --from 2.2 --to 3.0 --out small_bank.yaml | sed -n '1p;/fit on/,/wrote/p'
printf '$ %s\n' "$H validate small_bank.yaml small.csv --from 3.0 --to 3.35"
"$H" validate small_bank.yaml small.csv --from 3.0 --to 3.35 2>&1 || echo "  (exit $?)"
echo "-- p = 5, identify 2.2-2.84 s, validate 2.85-3.35 s:"
run "$H" identify small.csv --inputs $SIN --outputs $SOUT --per-output --order auto --keep-poor-fit --markov 5 --from 2.2 --to 2.84 --out small_bank_p5.yaml | sed -n '/fit on/,/wrote/p'
run "$H" validate small_bank_p5.yaml small.csv --from 2.85 --to 3.35 | vtable
persist small.csv 2.85 3.35 $SOUT

############################################################################ PX4 SITL quadrotor
say "PX4 sample_px4_events.ulg (SITL quadrotor, v1.14+): list and import with the default map"
run "$H" import --list "$EVENTS" > events_list.txt
grep -E '^log:|^map:|^airborne|^logged text|^  \[|sensor_combined \[|vehicle_torque_setpoint \[|vehicle_thrust_setpoint \[|actuator_motors \[|vehicle_magnetometer \[|vehicle_gps_position \[' events_list.txt
run "$H" import "$EVENTS" --out events.csv | sed -n 2,3p
run "$H" import "$EVENTS" --rate 50 --out events_50hz.csv | sed -n 3p
echo "grid t = t_log - $(awk -F, 'NR == 2 { print $2 - $1; exit }' events.csv); airborne column t $(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $c["airborne"] == 1 { if (a == "") a = $c["t"]; b = $c["t"] } END { print a " .. " b }' events.csv) s"
echo "flight phases (every 0.5 s): the land detector's 'airborne' starts with the motors spinning up and ends 2 s after touch-down"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["t"] >= 7 && $c["t"] <= 19.5 && (NR - 2) % 25 == 0 { printf "  t %5.1f  u_thrust %.3f  acc_z %7.3f  gps_z %6.2f  baro_alt %7.2f  airborne %d\n", $c["t"], $c["u_thrust"], $c["acc_z"], $c["gps_z"], $c["baro_alt"], $c["airborne"] }' events_50hz.csv
EIN=u_roll,u_pitch,u_yaw,u_thrust; EOUT=gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z
say "PX4 SITL: identify in flight 10.3-14.5 s, validate 14.5-16.6 s (inputs torque and thrust setpoints, 50 Hz)"
echo "-- 250 Hz grid (the IMU's rate):"
run "$H" identify events.csv --inputs $EIN --outputs $EOUT --per-output --keep-poor-fit --order auto --decimate 1 --from 10.3 --to 14.5 --out events_bank.yaml | grep '^model' | awk '{printf "  %s order %s\n", $4, $6}'
run "$H" validate events_bank.yaml events.csv --from 14.5 --to 16.6 | vtable
persist events.csv 14.5 16.6 $EOUT
echo "-- 50 Hz grid (the setpoints' rate):"
run "$H" identify events_50hz.csv --inputs $EIN --outputs $EOUT --per-output --keep-poor-fit --order auto --decimate 1 --from 10.3 --to 14.5 --out events_bank_50hz.yaml | sed -n '/fit on/,/wrote/p'
run "$H" validate events_bank_50hz.yaml events_50hz.csv --from 14.5 --to 16.6 | vtable
persist events_50hz.csv 14.5 16.6 $EOUT
echo "-- the first attempt, on the land detector's segment (identify 8-14 s, validate 14-18.9 s, ground phases included), 250 Hz:"
"$H" identify events.csv --inputs $EIN --outputs $EOUT --per-output --keep-poor-fit --order auto --decimate 1 --from 8 --to 14 --out events_bank_ld.yaml > /dev/null
run "$H" validate events_bank_ld.yaml events.csv --from 14 --to 18.9 | vtable

say "PX4 SITL FDI: bank 10.3-13.5 s (250 Hz), calibrate 13.5-15.3 s, run 13.5-16.6 s, faults from 15.6 s"
run "$H" identify events.csv --inputs $EIN --outputs $EOUT --per-output --keep-poor-fit --order auto --decimate 1 --from 10.3 --to 13.5 --out events_fdi_bank.yaml > /dev/null
run "$H" validate events_fdi_bank.yaml events.csv --from 13.5 --to 16.6 | vtable
run "$H" calibrate events_fdi_bank.yaml events.csv --config "$MON" --from 13.5 --to 15.3 --false-alarm-rate 1 --out events_thr.yaml | sed -n 1p
rm -rf events_fdi_none; run "$H" fdi events_fdi_bank.yaml events.csv --thresholds events_thr.yaml --config "$MON" --from 13.5 --to 16.6 --out events_fdi_none --no-plots | fdisum
alarms events_fdi_none 15.6
cat > events_f_gyro_y_stuck.yaml <<'EOF'
faults:
  - {channel: gyro_y, type: stuck, start: 15.6}
EOF
cat > events_f_acc_x_factor.yaml <<'EOF'
faults:
  - {channel: acc_x, type: multiplicative, start: 15.6, factor: 0.5}
EOF
cat > events_f_gyro_x_drift50.yaml <<EOF
faults:
  - {channel: gyro_x, type: drift, start: 15.6, offset: 0.5, fraction: true, reference_from: "$OUT/events_fdi_bank.yaml"}
EOF
for f in gyro_y_stuck acc_x_factor gyro_x_drift50; do
  echo "-- injected: $f"
  rm -rf "events_fdi_$f"
  run "$H" fdi events_fdi_bank.yaml events.csv --thresholds events_thr.yaml --config "$MON" --from 13.5 --to 16.6 \
    --inject "events_f_$f.yaml" --out "events_fdi_$f" --no-plots | fdisum
  alarms "events_fdi_$f" 15.6
  grep -o '"detected_by": "[^"]*", "detection_time_s": [0-9.e-]*' "events_fdi_$f/summary.json" | sed 's/^/  summary.json: /'
done
say "done: outputs in $OUT"
