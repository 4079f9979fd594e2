#!/usr/bin/env bash
# Golden outputs: flies the default scenario, the FDI example and the quick campaign from the source
# tree and compares the SHA-256 of every output (summary.json less its wall-time fields) with the
# values in tests/golden/expected.txt.
#   golden.sh HELISIM SOURCE_DIR            check (exit 1 listing every file that differs)
#   golden.sh HELISIM SOURCE_DIR --record   print the hashes (to update expected.txt after a change
#                                           of results that is meant and explained)
# The hashes hold for the reference build (GCC 12, x86_64, Release): another compiler or libm may
# change the last bits of a float, and then this test says which files moved.
set -uo pipefail
helisim=$(realpath "$1"); src=$(realpath "$2"); mode="${3:-check}"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$src"   # relative paths, so that the paths written into the outputs do not depend on the clone
run() { "$helisim" "$@" > "$tmp/stdout" 2>&1 || { echo "helisim $*: exit $?"; cat "$tmp/stdout"; exit 1; }; }
run run scenarios/default.yaml --out "$tmp/default" --no-plots
run run scenarios/examples/fdi.yaml --out "$tmp/fdi" --no-plots
run campaign scenarios/campaigns/quick.yaml --out "$tmp/quick" --jobs 2 --no-plots
hashes() {
  for f in default/log.csv default/events.csv default/summary.json default/scenario.resolved.yaml \
           fdi/log.csv fdi/events.csv fdi/summary.json fdi/scenario.resolved.yaml \
           quick/runs.csv quick/tables.md quick/tables.csv quick/roc.csv quick/detection_probability.csv \
           quick/detection_times.csv quick/false_alarm_rate.csv quick/summary.json quick/campaign.resolved.yaml; do
    case "$f" in
      *summary.json) h=$(sed -E 's/"(wall_s|real_time_factor|monitor_wall_s)": [0-9.e+-]+/W/g' "$tmp/$f" | sha256sum);;
      *) h=$(sha256sum < "$tmp/$f");;
    esac
    echo "${h%% *}  $f"
  done
}
if [ "$mode" = "--record" ]; then hashes; exit 0; fi
diff <(hashes) "$src/tests/golden/expected.txt" > "$tmp/diff" && { echo "golden: all outputs identical"; exit 0; }
echo "golden: outputs differ from tests/golden/expected.txt (< this build, > expected):"
cat "$tmp/diff"
exit 1
