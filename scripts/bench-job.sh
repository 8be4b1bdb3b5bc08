#!/usr/bin/env bash
# The service's 8-hour job: upload an 8-hour 1 kHz recording (raw f32, 346 MB of samples), assess it, and
# report the time from POST to done and the server's peak RSS during the job (VmHWM, reset after the upload
# through /proc/PID/clear_refs, so the upload's own peak does not count). Run on an otherwise idle machine.
# Usage: scripts/bench-job.sh            (env: HOURS=8 RATE=1000; BIN=path/to/spinedose to measure another build)
set -euo pipefail
cd "$(dirname "$0")/.."
HOURS="${HOURS:-8}"
RATE="${RATE:-1000}"
TARGET="${CARGO_TARGET_DIR:-target}"
cargo build --release --bin spinedose --example gen_day
BIN="${BIN:-$TARGET/release/spinedose}"
work=$(mktemp -d)
trap 'kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT

"$TARGET/release/examples/gen_day" "$work/day.bin" --hours "$HOURS" --rate "$RATE" --format raw
"$BIN" serve --bind 127.0.0.1:0 --data-dir "$work/data" --max-upload-mb 4096 --workers 1 \
  > "$work/stdout" 2> "$work/stderr" &
server=$!
for _ in $(seq 1 100); do grep -q "listening on" "$work/stdout" 2>/dev/null && break; sleep 0.1; done
url=$(grep -o 'listening on http://[^ ]*' "$work/stdout" | cut -d ' ' -f 3)
auth="Authorization: Bearer $(cat "$work/data/initial-api-key")"

rss() { awk -v k="$1" '$1 == k":" { printf "%.0f", $2 / 1024 }' "/proc/$server/status"; }
rec=$(curl -sS --fail-with-body -H "$auth" -H "Content-Type: application/octet-stream" --data-binary @"$work/day.bin" \
  "$url/api/v1/recordings?format=raw-f32le&sample_rate_hz=$RATE" | grep -o '"id":"[^"]*"' | head -n 1 | cut -d '"' -f 4)
sleep 1
echo 5 > "/proc/$server/clear_refs"
idle=$(rss VmRSS)
start=$(date +%s.%N)
aid=$(curl -sS --fail-with-body -H "$auth" -H "Content-Type: application/json" -d "{\"recording_id\":\"$rec\"}" \
  "$url/api/v1/assessments" | grep -o '"id":"[^"]*"' | head -n 1 | cut -d '"' -f 4)
status=""
for _ in $(seq 1 6000); do
  status=$(curl -sS -H "$auth" "$url/api/v1/assessments/$aid" | grep -o '"status":"[a-z]*"' | head -n 1)
  case "$status" in *done*|*failed*) break ;; esac
  sleep 0.05
done
end=$(date +%s.%N)
echo "job ${HOURS} h x ${RATE} Hz: $status, POST -> done $(echo "$end - $start" | bc) s; server RSS before the job ${idle} MiB, peak during it $(rss VmHWM) MiB"
