#!/bin/bash
# Regenerates the shipped FDI banks and thresholds in scenarios/banks/ from simulated flights:
#   okid.yaml            the seed paper's bank: one OKID observer per sensor channel (helisim identify --per-output)
#   arx.yaml             the ARX baseline (helisim identify --method arx)
#   kalman.yaml          the correctly tuned Kalman baseline (helisim baseline), when that command exists
#   kalman_error20.yaml  the same with every model and noise parameter 20% off (helisim baseline --error 0.2)
#   gyro_full.yaml       one OKID model on the three gyros: the virtual sensors of reconfiguration
#   <bank>.thresholds.yaml  thresholds at 1 false alarm per hour (helisim calibrate, monitor.yaml)
# Identification: the default scenario (eight 3211s in moderate turbulence), seeds 1 and 2, with
# identify's defaults (combined realization, --order auto by held-out prediction error).
# Calibration: the default scenario, seeds 11-30 (1.1 h; never the identification seeds).
# Usage, from the top of the repository after a build:  bash scripts/make_banks.sh [path/to/helisim]
# It needs about 1 GB in the temporary directory for the calibration logs and a few minutes.
set -euo pipefail
H=${1:-build/tools/helisim}
D=scenarios/banks
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
OUTS=gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,gps_x,gps_y,gps_z
# the magnetometer samples at 50 Hz and the GPS at 10 Hz: identify finds that from the logs' mag_new
# and gps_new flags (--decimate auto, the default) and runs their models at their own rates
IN=u_col,u_lat,u_lon,u_ped
CAL=""
for s in 1 2 $(seq 11 30); do
  "$H" run scenarios/default.yaml --out "$W/s$s" --seed "$s" --no-plots --force >/dev/null
  [ "$s" -ge 11 ] && CAL="$CAL $W/s$s/log.csv"
done
ID="$W/s1/log.csv $W/s2/log.csv"
"$H" identify $ID --inputs $IN --outputs $OUTS --per-output --out $D/okid.yaml
"$H" identify $ID --inputs $IN --outputs $OUTS --per-output --method arx --out $D/arx.yaml
"$H" identify $ID --inputs $IN --outputs gyro_x,gyro_y,gyro_z --out $D/gyro_full.yaml
banks="okid arx"
if "$H" baseline --help >/dev/null 2>&1; then
  "$H" baseline scenarios/default.yaml --outputs $OUTS --out $D/kalman.yaml
  "$H" baseline scenarios/default.yaml --outputs $OUTS --error 0.2 --out $D/kalman_error20.yaml
  banks="$banks kalman kalman_error20"
fi
for b in $banks; do
  "$H" calibrate $D/$b.yaml $CAL --config $D/monitor.yaml --false-alarm-rate 1 --out $D/$b.thresholds.yaml
done
