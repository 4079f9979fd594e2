#!/usr/bin/env bash
# A fuzz target's smoke run (ctest fuzz_smoke_<name>): SECONDS of fuzzing from its seed corpus into a
# scratch corpus; fails on any finding (crash, sanitizer report, leak, escaped exception, timeout).
#   smoke.sh TARGET SEED_DIR SECONDS
set -euo pipefail
target=$(realpath "$1"); seeds=$(realpath "$2"); seconds=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
cd "$work"   # crash-* files land here, and are printed below
if "$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
     "$work/corpus" "$seeds" > "$work/log" 2>&1; then
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|#[0-9]+.*DONE)" "$work/log" || true
  exit 0
fi
cat "$work/log"
for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
  [ -e "$f" ] && { echo "finding: $f"; base64 -w0 "$f"; echo; }
done
exit 1
