#!/bin/bash
# The RflyMAD hardware-in-the-loop study of the issue "Read real logs": on TestCase 1-4 (a real PX4
# autopilot flying a simulated quadrotor; hover at about 10 m, then motor 1 loses effectiveness and the
# vehicle crashes), per case:
#   1. import the ULog (200 Hz grid);
#   2. identify a per-output OKID bank (9 channels gyro/acc/mag, inputs u_motor1..4) on the first part
#      of the hover, validate it on the rest of the hover (one-step VAF), calibrate its thresholds
#      (scenarios/banks/monitor.yaml: R and the frozen-sensor twin <ch>.flat) on the next part;
#   3. inject, one fault per `helisim fdi` run, into each of the 9 channels: stuck at the last value,
#      drift of 50% of the bank's reference maximum, factor 0.5, at 3 onsets through the test part;
#   4. run the bank without injection over the fault-free test part (false-alarm baseline) and over the
#      real motor-1 fault up to the impact (which channels alarm, and when against the label).
# Then tables in the shape of the seed paper's Tables 1-4 (outdir/tables.md, also printed).
#
# Segments, from the data of each case (t = s from the first row of the imported CSV):
#   hover start HS = first t (rounded up to 0.5 s) from which |gps_vz| < 0.25 m/s for 1 s (10.0 s here);
#   identify [HS, HS+4.5]; calibrate [HS+4.5, HS+6.8] (the monitor's 1 s warm-up leaves 1.3 s);
#   test [HS+6.8, T_END], T_END = labelled motor-fault onset - 0.10 s (the autopilot's fault command is
#   logged 30-65 ms before the label, and the gyros react within a tick of it), rounded down to 10 ms;
#   onsets HS+6.9, HS+7.3, HS+7.7 (each at least 1 s, the .flat window, before T_END);
#   validate [HS+4.5, T_END]; every fdi run starts at HS+4.5, as the calibration does (same warm-up);
#   impact = first tick after the onset with |acc| > 50 m/s^2 (the ground strike); the motor run ends there.
#
# Usage, from the top of the repository: bash scripts/rflymad_study.sh [helisim] [outdir]
#   helisim default build/tools/helisim; outdir default out/rflymad_study (must be empty or absent);
#   data from $HELISIM_DATA/rflymad-hil, HELISIM_DATA default ../shared/data (as in
#   scripts/real_logs_check.sh). 332 fdi runs, 2 at a time: about 100 s on 2 cores.
set -euo pipefail
H=${1:-build/tools/helisim}
OUT=${2:-out/rflymad_study}
DATA=${HELISIM_DATA:-../shared/data}/rflymad-hil
SRC=$(pwd)
CONFIG=$SRC/scenarios/banks/monitor.yaml
MAPS=$SRC/scenarios/maps
CASES="1 2 3 4"
CHS="gyro_x gyro_y gyro_z acc_x acc_y acc_z mag_x mag_y mag_z"
KINDS="stuck drift50 mult50"
INPUTS=u_motor1,u_motor2,u_motor3,u_motor4

die() { echo "rflymad_study: $*" >&2; exit 1; }
[ -x "$H" ] || die "no helisim executable at '$H' (build it, or pass its path as the first argument)"
H=$(realpath "$H")
[ -f "$CONFIG" ] || die "no $CONFIG: run this from the top of the helisim repository"
command -v python3 >/dev/null || die "python3 is needed for the segments and the tables"
[ -d "$DATA" ] || die "no RflyMAD data folder '$DATA' (set HELISIM_DATA to the folder holding TestCase_1..4_*.ulg)"
declare -A ULG
for c in $CASES; do
  f=$(ls "$DATA"/TestCase_${c}_*.ulg 2>/dev/null | head -1 || true)
  [ -n "$f" ] && [ -f "$f" ] || die "no TestCase_${c}_*.ulg in '$DATA' (set HELISIM_DATA)"
  ULG[$c]=$(realpath "$f")
done
if [ -e "$OUT" ] && [ -n "$(ls -A "$OUT" 2>/dev/null)" ]; then
  die "output folder '$OUT' is not empty: remove it or give another"
fi
mkdir -p "$OUT"
OUT=$(realpath "$OUT")
START=$SECONDS

# At most 2 jobs at a time; a failing job leaves FAILED (its exit code) next to its stdout/stderr.
job() {  # job DIR helisim-args...
  local d=$1; shift
  mkdir -p "$d"
  "$H" "$@" --out "$d" >"$d.stdout" 2>"$d.stderr" || echo $? >"$d.FAILED"
}
throttle() { while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done; }

spec() {  # fault spec of a kind for case directory $1
  case $2 in
    stuck) echo "type: stuck";;
    drift50) echo "type: drift, offset: 0.5, fraction: true, reference_from: \"$1/bank.yaml\"";;
    mult50) echo "type: multiplicative, factor: 0.5";;
  esac
}

for c in $CASES; do
  D=$OUT/case$c
  mkdir -p "$D/faults"
  echo "== case $c: ${ULG[$c]}"
  "$H" import "${ULG[$c]}" --out "$D/log.csv" --maps-dir "$MAPS" >"$D/import.txt"
  # Segments from the data (see the header).
  python3 - "$D/log.csv" "$D/segments" <<'EOP'
import csv, math, sys, json
rows = list(csv.DictReader(open(sys.argv[1])))
t = [float(r["t"]) for r in rows]
dt = t[1] - t[0]
vz = [float(r["gps_vz"]) for r in rows]
lab = [float(r["fault_motor1"]) for r in rows]
k_on = next((k for k, v in enumerate(lab) if v != 0), None)
if k_on is None: sys.exit("no fault_motor1 onset in the log")
onset = t[k_on]
hs = None
for k in range(len(t)):
    if t[k] < 5: continue
    j = [i for i in range(k, len(t)) if t[i] <= t[k] + 1.0]
    if all(abs(vz[i]) < 0.25 for i in j): hs = math.ceil(t[k] * 2 - 1e-9) / 2; break
if hs is None or hs >= onset: sys.exit("no hover found before the onset")
acc = [math.sqrt(sum(float(r[c]) ** 2 for c in ("acc_x", "acc_y", "acc_z"))) for r in rows]
k_imp = next((k for k in range(k_on, len(t)) if acc[k] > 50), len(t) - 1)
s = {"hover_start": hs, "id_from": hs, "id_to": hs + 4.5, "cal_from": hs + 4.5, "cal_to": hs + 6.8,
     "test_from": hs + 6.8, "test_to": math.floor((onset - 0.10) * 100 + 1e-9) / 100,
     "onsets": [round(hs + 6.9, 3), round(hs + 7.3, 3), round(hs + 7.7, 3)],
     "motor_onset_t": onset, "motor_onset_t_log": float(rows[k_on]["t_log"]), "t_log_minus_t": float(rows[0]["t_log"]),
     "impact_t": t[k_imp], "impact_t_log": float(rows[k_imp]["t_log"]), "dt": dt}
if s["test_to"] - s["onsets"][-1] < 1.0:
    sys.exit(f"the test part ends {s['test_to']} s, less than 1 s after the last onset {s['onsets'][-1]}")
json.dump(s, open(sys.argv[2] + ".json", "w"), indent=1)
with open(sys.argv[2] + ".env", "w") as f:
    for k in ("id_from", "id_to", "cal_from", "cal_to", "test_to", "impact_t"):
        f.write(f"{k.upper()}={s[k]:.3f}\n")
    f.write("ONSETS='" + " ".join(f"{x:.3f}" for x in s["onsets"]) + "'\n")
EOP
  # shellcheck disable=SC1091
  . "$D/segments.env"
  echo "   identify $ID_FROM..$ID_TO, validate $CAL_FROM..$TEST_TO, calibrate $CAL_FROM..$CAL_TO," \
       "onsets $ONSETS, test to $TEST_TO, motor run to the impact $IMPACT_T"
  "$H" identify "$D/log.csv" --inputs $INPUTS --outputs "${CHS// /,}" --per-output \
      --from "$ID_FROM" --to "$ID_TO" --out "$D/bank.yaml" >"$D/identify.txt"
  "$H" validate "$D/bank.yaml" "$D/log.csv" --from "$CAL_FROM" --to "$TEST_TO" --json "$D/validate.json" \
      >"$D/validate.txt"
  sed 's/^/   /' "$D/validate.txt"
  "$H" calibrate "$D/bank.yaml" "$D/log.csv" --config "$CONFIG" --from "$CAL_FROM" --to "$CAL_TO" \
      --false-alarm-rate 1 --out "$D/thresholds.yaml" >"$D/calibrate.txt"
  COMMON=(fdi "$D/bank.yaml" "$D/log.csv" --thresholds "$D/thresholds.yaml" --config "$CONFIG" --from "$CAL_FROM")
  throttle; job "$D/fault_free" "${COMMON[@]}" --to "$TEST_TO" --no-plots &
  throttle; job "$D/motor" "${COMMON[@]}" --to "$IMPACT_T" &
  for k in $KINDS; do for ch in $CHS; do i=0; for on in $ONSETS; do
    i=$((i + 1)); n=${k}_${ch}_$i
    printf 'faults:\n  - {channel: %s, start: %s, %s}\n' "$ch" "$on" "$(spec "$D" "$k")" >"$D/faults/$n.yaml"
    throttle; job "$D/runs/$n" "${COMMON[@]}" --to "$TEST_TO" --inject "$D/faults/$n.yaml" --no-plots &
  done; done; done
done
while [ -n "$(jobs -rp)" ]; do wait -n || true; done
WALL=$((SECONDS - START))

python3 - "$OUT" "$CASES" "$CHS" "$KINDS" "$WALL" <<'EOP' | tee "$OUT/tables.md"
import csv, glob, json, os, re, sys
out, cases, chs, kinds, wall = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4].split(), sys.argv[5]
names = {"stuck": "stuck at the last value", "drift50": "drift of 50% of the reference maximum (paper Table 1)",
         "mult50": "output 50% of nominal, factor 0.5 (paper Table 3)"}
head = "| | " + " | ".join(c.replace("_", " ").upper() for c in chs) + " |"
rule = "|---|" + "---|" * len(chs)
failed = sorted(glob.glob(f"{out}/case*/**/*.FAILED", recursive=True))

def alarms(events):
    """fdi_alarm events of a run: list of (t, residual)."""
    with open(events) as f:
        return [(float(r["t"]), r["channel"]) for r in csv.DictReader(f) if r["kind"] == "fdi_alarm"]

seg = {c: json.load(open(f"{out}/case{c}/segments.json")) for c in cases}
print(f"# RflyMAD HIL study, TestCase {', '.join(cases)}: sensor faults injected in the hover, and the motor-1 fault\n")
print("Per case: identify on [hover start, +4.5 s], calibrate on the next 2.3 s, faults from 3 onsets in the test part "
      "(ending 0.1 s before the labelled motor fault), one fault per run, every run from the calibration start.\n")
base = {}  # per case: (tick, residual) at which the fault-free run was in warning or alarm
for c in cases:
    base[c] = set()
    f = f"{out}/case{c}/fault_free/log.csv"
    if not os.path.exists(f): continue
    with open(f) as fh:
        for r in csv.DictReader(fh):
            for key, v in r.items():
                if key.startswith("alarm_") and v not in ("0", ""): base[c].add((round(float(r["t"]), 3), key[6:]))
for k in kinds:
    n_cell = len(cases) * len(seg[cases[0]]["onsets"])
    print(f"## {names[k]}\n\nN = {n_cell} per channel ({len(cases)} cases x {len(seg[cases[0]]['onsets'])} onsets). "
          "Detected = summary.json `detected` with `detected_by` the faulty channel (its R or its .flat twin), "
          "unless the fault-free run of the case was in alarm on that residual at that tick (then it is not the fault's). "
          "False alarms = summary.json `false_alarms` summed over the other channels.\n")
    rows = {"mean detection time (s)": [], f"undetected of {n_cell}": [], "false alarms": [],
            "detected by R / .flat": [], "undetected: own alarm, another channel first": [],
            "undetected: own alarm is the fault-free run's": []}
    for ch in chs:
        dts, miss, fa, by_r, by_flat, other, same = [], 0, 0, 0, 0, 0, 0
        for c in cases:
            for i, on in enumerate(seg[c]["onsets"], 1):
                d = f"{out}/case{c}/runs/{k}_{ch}_{i}"
                if not os.path.exists(f"{d}/summary.json"):
                    miss += 1; continue
                s = json.load(open(f"{d}/summary.json"))
                f0 = s["faults"][0]
                fa += sum(v for o, v in s["false_alarms"].items() if o != ch)
                own = [(t, r) for t, r in alarms(f"{d}/events.csv") if t >= on - 1e-9 and r in (ch, ch + ".flat")]
                if f0["detected"] and f0["detected_by"] == ch:
                    if own and (round(own[0][0], 3), own[0][1]) in base[c]:
                        miss += 1; same += 1; continue
                    dts.append(max(0.0, f0["detection_time_s"]))
                    if own and own[0][1].endswith(".flat"): by_flat += 1
                    else: by_r += 1
                else:
                    miss += 1
                    if f0["detected"]: other += 1
        vals = [f"{sum(dts) / len(dts):.3f}" if dts else "-", str(miss), str(fa), f"{by_r} / {by_flat}", str(other), str(same)]
        for key, v in zip(rows, vals): rows[key].append(v)
    print(head); print(rule)
    for key, v in rows.items(): print(f"| {key} | " + " | ".join(v) + " |")
    print()

print("## Identification (orders) and validation (one-step VAF %, on the rest of the hover)\n")
print("| case | hover start | identify | validate | onset t (t_log) | " + " | ".join(chs) + " |")
print("|---|---|---|---|---|" + "---|" * len(chs))
for c in cases:
    s = seg[c]
    txt = open(f"{out}/case{c}/bank.yaml").read()
    order = dict(zip(re.findall(r'^    outputs: \["(\w+)"\]', txt, re.M), re.findall(r"^    order: (\d+)", txt, re.M)))
    vaf = {o["name"]: o["one_step_vaf"] for o in json.load(open(f"{out}/case{c}/validate.json"))["outputs"]}
    pre = f"| {c} | {s['hover_start']:.1f} | {s['id_from']:.1f}-{s['id_to']:.1f} | {s['cal_from']:.1f}-{s['test_to']:.2f} | {s['motor_onset_t']:.3f} ({s['motor_onset_t_log']:.3f})"
    print(pre + " | " + " | ".join(f"{order.get(ch, '?')} / {vaf.get(ch, float('nan')):.1f}" for ch in chs) + " |")
print("\nEach cell: order / one-step VAF.\n")

print("## Fault-free test part (no injection, calibration start to the end of the test part)\n")
print("| case | span (t) | false alarms | alarms |\n|---|---|---|---|")
for c in cases:
    d = f"{out}/case{c}/fault_free"
    if not os.path.exists(f"{d}/summary.json"): print(f"| {c} | | failed | |"); continue
    s = json.load(open(f"{d}/summary.json"))
    al = ", ".join(f"{r} at {t:.3f}" for t, r in alarms(f"{d}/events.csv")) or "none"
    print(f"| {c} | {s['t_first_s']:.2f}-{s['t_last_s']:.2f} | {sum(s['false_alarms'].values())} | {al} |")

print("\n## The motor-1 fault (no injection), up to the impact\n")
print("First alarm of each channel (R or .flat, whichever first) in s from the labelled onset (`fault_motor1`); "
      "a `*` marks the .flat twin.\n")
print("| case | onset t | impact t | " + " | ".join(chs) + " | alarms before the onset |")
print("|---|---|---|" + "---|" * len(chs) + "---|")
for c in cases:
    s, d = seg[c], f"{out}/case{c}/motor"
    if not os.path.exists(f"{d}/summary.json"): print(f"| {c} | failed |"); continue
    on = s["motor_onset_t"]
    al = alarms(f"{d}/events.csv")
    first = {}
    for t, r in al:
        if t < on - 0.1: continue
        base = r.replace(".flat", "")
        if base not in first: first[base] = (t, r.endswith(".flat"))
    pre_al = ", ".join(f"{r} at {t:.3f}" for t, r in al if t < on - 0.1) or "none"
    cells = [f"{first[ch][0] - on:+.3f}{'*' if first[ch][1] else ''}" if ch in first else "none" for ch in chs]
    print(f"| {c} | {on:.3f} | {s['impact_t']:.3f} | " + " | ".join(cells) + f" | {pre_al} |")
print("\n(Alarms from 0.1 s before the label count as the motor fault's: the autopilot's command is logged 30-65 ms earlier.)\n")
runs = len(glob.glob(f"{out}/case*/runs/*.stdout")) + 2 * len(cases)
print(f"{runs} fdi runs, {len(failed)} failed; wall time {wall} s.")
for f in failed: print(f"FAILED: {f} (exit {open(f).read().strip()}); see the .stderr next to it")
EOP
shopt -s nullglob
failed=("$OUT"/case*/*.FAILED "$OUT"/case*/runs/*.FAILED)
if ((${#failed[@]})); then exit 1; fi
