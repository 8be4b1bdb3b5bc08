#!/usr/bin/env bash
# End to end on an 8-hour 1 kHz day (the issue "Fast end to end"): generates the file with the repo's own
# generator (examples/gen_day.rs), then measures what users run:
#   1. `spinedose analyze` on the 1.0 GB CSV: wall time and peak RSS;
#   2. the upload of that CSV over HTTP (examples/loadgen.rs --upload): MB/s;
#   3. the job for the stored recording, POST -> done, and the server's peak RSS during it;
#   4. GET of the done assessment, 64 connections, 10 s: req/s and latency percentiles.
# With BEFORE=path/to/old/spinedose, step 1 also runs the old build and compares every number of the two
# reports (must agree within 1e-9 relative). Run on an otherwise idle machine; one run, read the ratios.
# Usage: scripts/bench-e2e.sh   (env: HOURS=8 RATE=1000 CONNECTIONS=64 DURATION_S=10 BEFORE=)
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib-job.sh
HOURS="${HOURS:-8}"
RATE="${RATE:-1000}"
CONNECTIONS="${CONNECTIONS:-64}"
DURATION_S="${DURATION_S:-10}"
TARGET="${CARGO_TARGET_DIR:-target}"
cargo build --release --bin spinedose --example gen_day --example loadgen
BIN="$TARGET/release/spinedose"
work=$(mktemp -d)
server=""
trap '[ -n "$server" ] && kill "$server" 2>/dev/null; rm -rf "$work"' EXIT

"$TARGET/release/examples/gen_day" "$work/day.csv" --hours "$HOURS" --rate "$RATE"
bytes=$(stat -c %s "$work/day.csv")
echo "file: ${HOURS} h at ${RATE} Hz, $((bytes / 1000000)) MB CSV"

timed() { /usr/bin/time -f "%e %M" -o "$work/time" "$@"; read -r wall kib < "$work/time"; }
timed "$BIN" analyze "$work/day.csv" > "$work/after.json"
echo "analyze: ${wall} s wall, peak RSS $((kib / 1024)) MiB"
if [ -n "${BEFORE:-}" ]; then
  timed "$BEFORE" analyze "$work/day.csv" > "$work/before.json"
  echo "analyze (BEFORE build): ${wall} s wall, peak RSS $((kib / 1024)) MiB"
  python3 - "$work/before.json" "$work/after.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
count, worst, bad = 0, 0.0, []
def walk(path, x, y):
    global count, worst
    if isinstance(x, dict) and isinstance(y, dict):
        for k in x:
            if k in y: walk(f"{path}.{k}", x[k], y[k])
    elif isinstance(x, list) and isinstance(y, list) and len(x) == len(y):
        for i, (u, v) in enumerate(zip(x, y)): walk(f"{path}[{i}]", u, v)
    elif isinstance(x, (int, float)) and isinstance(y, (int, float)) and not isinstance(x, bool):
        count += 1
        r = abs(x - y) / max(abs(x), abs(y), 1e-300)
        worst = max(worst, r)
        if r > 1e-9: bad.append((path, x, y))
walk("", a, b)
print(f"reports: {count} numbers compared, largest relative difference {worst:.3g}, {len(bad)} above 1e-9")
for d in bad[:20]: print("  ", d)
sys.exit(1 if bad else 0)
PY
fi

"$BIN" serve --bind 127.0.0.1:0 --data-dir "$work/data" --max-upload-mb 4096 > "$work/stdout" 2> "$work/stderr" &
server=$!
for _ in $(seq 1 100); do grep -q "listening on" "$work/stdout" 2>/dev/null && break; sleep 0.1; done
url=$(grep -o 'listening on http://[^ ]*' "$work/stdout" | cut -d ' ' -f 3)
key=$(cat "$work/data/initial-api-key")
auth="Authorization: Bearer $key"

echo -n "upload: "
"$TARGET/release/examples/loadgen" "$url/api/v1/recordings" "$key" --upload "$work/day.csv" --content-type text/csv \
  | tee "$work/upload" | head -n 1
rec=$(grep -o '"id":"[^"]*"' "$work/upload" | head -n 1 | cut -d '"' -f 4 || true)
if [ -z "$rec" ]; then
  rec=$(curl -sS -H "$auth" "$url/api/v1/recordings?limit=1" | grep -o '"id":"[^"]*"' | head -n 1 | cut -d '"' -f 4)
fi

measure_job "$url" "$auth" "$rec" "$server"
aid=$JOB_ID

echo "GET /api/v1/assessments/{id} (done), $CONNECTIONS connections, $DURATION_S s:"
"$TARGET/release/examples/loadgen" "$url/api/v1/assessments/$aid" "$key" \
  --connections "$CONNECTIONS" --seconds "$DURATION_S"
