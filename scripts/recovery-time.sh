#!/usr/bin/env bash
# Crash recovery time of one interrupted job: a server (default lease settings) holds a job running
# (the hidden --debug-job-delay-ms hook), is SIGKILLed, restarted on the same data directory, and the time
# from the restart to the job being done is printed. BIN=path/to/spinedose measures another build (e.g.
# one from before restarted nodes requeued their own jobs). Usage: scripts/recovery-time.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS="${1:-3}"
if [ -z "${BIN:-}" ]; then
  cargo build -q --release --bin spinedose
  BIN="${CARGO_TARGET_DIR:-target}/release/spinedose"
fi
work=$(mktemp -d)
server=""
trap '[ -n "$server" ] && kill -9 "$server" 2>/dev/null; rm -rf "$work"' EXIT

start() { # start DATA_DIR EXTRA... ; sets $server and $url
  local dir=$1; shift
  rm -f "$work/stdout"
  "$BIN" serve --bind 127.0.0.1:0 --data-dir "$dir" --workers 1 "$@" > "$work/stdout" 2> /dev/null &
  server=$!
  for _ in $(seq 1 200); do grep -q "listening on" "$work/stdout" 2>/dev/null && break; sleep 0.05; done
  url=$(grep -o 'listening on http://[^ ]*' "$work/stdout" | cut -d ' ' -f 3)
}

python3 - "$work/rec.bin" <<'PY'
import math, struct, sys
rate, n = 400, 400 * 60
with open(sys.argv[1], "wb") as f:
    for k in range(n):
        t = k / rate
        f.write(struct.pack("<fff", 0.3 * math.sin(2 * math.pi * 2 * t), 0.0, 9.81 + 1.5 * math.sin(2 * math.pi * 4 * t)))
PY

for run in $(seq 1 "$RUNS"); do
  dir="$work/data$run"
  start "$dir" --debug-job-delay-ms 600000
  auth="Authorization: Bearer $(cat "$dir/initial-api-key")"
  rec=$(curl -sS --fail-with-body -H "$auth" -H "Content-Type: application/octet-stream" \
    --data-binary @"$work/rec.bin" "$url/api/v1/recordings?sample_rate_hz=400" | grep -o '"id":"[^"]*"' | head -n 1 | cut -d '"' -f 4)
  aid=$(curl -sS --fail-with-body -H "$auth" -H "Content-Type: application/json" -d "{\"recording_id\":\"$rec\"}" \
    "$url/api/v1/assessments" | grep -o '"id":"[^"]*"' | head -n 1 | cut -d '"' -f 4)
  for _ in $(seq 1 400); do
    curl -sS -H "$auth" "$url/api/v1/assessments/$aid" | grep -q '"status":"running"' && break
    sleep 0.05
  done
  sleep 1 # a heartbeat or two: the lease runs from the last one
  kill -9 "$server"; wait "$server" 2>/dev/null || true
  t0=$(date +%s.%N)
  start "$dir"
  status=""
  for _ in $(seq 1 3000); do
    status=$(curl -sS -H "$auth" "$url/api/v1/assessments/$aid" | grep -o '"status":"[a-z]*"' | head -n 1)
    case "$status" in *done*|*failed*) break ;; esac
    sleep 0.02
  done
  t1=$(date +%s.%N)
  echo "run $run: restart -> interrupted job $status after $(echo "$t1 - $t0" | bc) s"
  kill -9 "$server"; wait "$server" 2>/dev/null || true; server=""
done
