#!/bin/bash
# Regenerates the shipped FDI banks and thresholds in scenarios/banks/ from simulated flights:
#   okid.yaml            the seed paper's bank: one OKID observer per sensor channel (helisim identify --per-output)
#   arx.yaml             the ARX baseline (helisim identify --method arx)
#   kalman.yaml          the correctly tuned Kalman baseline (helisim baseline), when that command exists
#   kalman_error20.yaml  the same with every model and noise parameter 20% off (helisim baseline --error 0.2)
#   gyro_full.yaml       one OKID model on the three gyros: the virtual sensors of reconfiguration
#   okid_envelope.yaml   the OKID bank identified on the forward-backward and up-down flights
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
# The envelope bank (issue 13): the same OKID bank identified on the seed paper's other flights, the
# forward-backward flight at 8 m/s and the up-down flight at 1.5 m/s (scenarios/paper/, seeds 1 and
# 2), thresholds from seeds 11-18 of both (0.37 h; docs/fdi.md "Across the envelope").
ECAL=""
for f in forward_backward up_down; do
  for s in 1 2 11 12 13 14 15 16 17 18; do
    "$H" run scenarios/paper/$f.yaml --out "$W/$f$s" --seed "$s" --no-plots --force >/dev/null
    [ "$s" -ge 11 ] && ECAL="$ECAL $W/$f$s/log.csv"
  done
done
EID="$W/forward_backward1/log.csv $W/forward_backward2/log.csv $W/up_down1/log.csv $W/up_down2/log.csv"
"$H" identify $EID --inputs $IN --outputs $OUTS --per-output --decimate $DEC --out $D/okid_envelope.yaml
"$H" calibrate $D/okid_envelope.yaml $ECAL --config $D/monitor.yaml --false-alarm-rate 1 \
  --out $D/okid_envelope.thresholds.yaml
