#!/usr/bin/env bash
# End to end on an 8-hour 1 kHz day (issue 14, "Fast end to end"): generates the CSV with the repo's own
# generator (examples/gen_day.rs), then measures what users run and prints one table (what | figure):
#   1. `spinedose analyze` on the CSV (1.0 GB at 8 h): wall time and peak RSS (/usr/bin/time -v);
#   2. `spinedose serve` on a temporary data dir: the upload of that CSV over HTTP with curl (MB/s);
#   3. the job for the stored recording, POST -> done (polled), and the server's peak RSS (VmHWM of
#      /proc/PID/status) during the upload and during the job;
#   4. GET of the done assessment, CONNECTIONS connections for DURATION_S s: wrk when installed
#      (scripts/install-test-deps.sh installs it), else the repo's own load generator (examples/loadgen.rs).
# With BEFORE=path/to/old/spinedose, step 1 also runs the old build and compares every number of the two
# reports (must agree within 1e-9 relative). Run on an otherwise idle machine; one run, read the ratios.
# HOURS=0.25 runs a small version (a 30 MB file) to check the script itself.
# Usage: scripts/bench-e2e.sh   (env: HOURS=8 RATE=1000 CONNECTIONS=64 DURATION_S=10 BEFORE=)
set -euo pipefail
# A load run is one tenant at tens of thousands of requests a minute: lift the per-tenant rate limit (its
# default, 6000 a minute, would answer most of the load with 429).
export SPINEDOSE_TENANT_REQUESTS_PER_MINUTE="${SPINEDOSE_TENANT_REQUESTS_PER_MINUTE:-1000000000}"
cd "$(dirname "$0")/.."
. scripts/lib-job.sh
HOURS="${HOURS:-8}"
RATE="${RATE:-1000}"
CONNECTIONS="${CONNECTIONS:-64}"
DURATION_S="${DURATION_S:-10}"
TARGET="${CARGO_TARGET_DIR:-target}"
if [ ! -x /usr/bin/time ]; then
  echo "bench-e2e: /usr/bin/time is missing (Debian's package \`time\`; scripts/install-test-deps.sh installs it)" >&2
  exit 1
fi
# The server and the command as deployed (the Dockerfile's `dist` profile: release plus fat LTO, Cargo.toml);
# the generators need no more than release.
cargo build --profile dist --bin spinedose
cargo build --release --example gen_day --example loadgen
BIN="$TARGET/dist/spinedose"
work=$(mktemp -d)
server=""
trap '[ -n "$server" ] && kill "$server" 2>/dev/null; rm -rf "$work"' EXIT
rows=()
row() { rows+=("| $1 | $2 |"); }

"$TARGET/release/examples/gen_day" "$work/day.csv" --hours "$HOURS" --rate "$RATE"
bytes=$(stat -c %s "$work/day.csv")
samples=$(($(wc -l < "$work/day.csv") - 1))
row "input" "${HOURS} h at ${RATE} Hz: $samples rows, $(awk -v b="$bytes" 'BEGIN { printf "%.1f", b / 1e6 }') MB CSV (examples/gen_day.rs)"

# /usr/bin/time -v: "Elapsed (wall clock) time (h:mm:ss or m:ss): 0:04.37" and "Maximum resident set size (kbytes)".
timed() {
  /usr/bin/time -v -o "$work/time" "$@"
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; printf "%.2f", s }' "$work/time")
  rss_mib=$(awk -F': ' '/Maximum resident set size/ { printf "%.0f", $2 / 1024 }' "$work/time")
  cpu=$(awk -F': ' '/Percent of CPU/ { print $2 }' "$work/time")
}
timed "$BIN" analyze "$work/day.csv" > "$work/after.json"
row "\`analyze\`, wall" "$wall s ($cpu CPU)"
row "\`analyze\`, peak RSS" "$rss_mib MiB"
if [ -n "${BEFORE:-}" ]; then
  timed "$BEFORE" analyze "$work/day.csv" > "$work/before.json"
  row "\`analyze\` (BEFORE build), wall" "$wall s ($cpu CPU)"
  row "\`analyze\` (BEFORE build), peak RSS" "$rss_mib MiB"
  compared=$(python3 - "$work/before.json" "$work/after.json" <<'PY'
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
for d in bad[:20]: print("  ", d, file=sys.stderr)
print(f"{count} numbers compared, largest relative difference {worst:.3g}, {len(bad)} above 1e-9")
sys.exit(1 if bad else 0)
PY
  ) || { echo "bench-e2e: the reports differ: $compared" >&2; exit 1; }
  row "reports, BEFORE vs now" "$compared"
fi

"$BIN" serve --bind 127.0.0.1:0 --data-dir "$work/data" --max-upload-mb 4096 > "$work/stdout" 2> "$work/stderr" &
server=$!
for _ in $(seq 1 100); do grep -q "listening on" "$work/stdout" 2>/dev/null && break; sleep 0.1; done
url=$(grep -o 'listening on http://[^ ]*' "$work/stdout" | cut -d ' ' -f 3)
if [ -z "$url" ]; then
  echo "bench-e2e: the server did not start:" >&2
  cat "$work/stderr" >&2
  exit 1
fi
key=$(cat "$work/data/initial-api-key")
auth="Authorization: Bearer $key"

# -T streams the file (no 1 GB buffer in curl); -X POST keeps the route's method; no 100-continue round trip.
read -r code up_bytes up_s < <(curl -sS -o "$work/upload" -w '%{http_code} %{size_upload} %{time_total}\n' \
  -X POST -T "$work/day.csv" -H "$auth" -H "Content-Type: text/csv" -H "Expect:" "$url/api/v1/recordings")
if [ "${code:0:1}" != 2 ]; then
  echo "bench-e2e: upload answered HTTP $code:" >&2
  cat "$work/upload" >&2
  exit 1
fi
rec=$(grep -o '"id":"[^"]*"' "$work/upload" | head -n 1 | cut -d '"' -f 4)
row "upload over HTTP (curl)" "$(awk -v b="$up_bytes" -v s="$up_s" 'BEGIN { printf "%.0f MB/s (%.2f s, HTTP '"$code"')", b / 1e6 / s, s }')"
row "server peak RSS, start and upload" "$(awk '$1 == "VmHWM:" { printf "%.0f MiB", $2 / 1024 }' "/proc/$server/status")"

measure_job "$url" "$auth" "$rec" "$server"
aid=$JOB_ID
case "$JOB_STATUS" in *done*) ;; *) echo "bench-e2e: the job ended $JOB_STATUS" >&2; exit 1 ;; esac
row "job, POST -> done" "$JOB_S s"
row "server peak RSS during the job" "$JOB_PEAK_MIB MiB (VmHWM reset after the upload; $JOB_IDLE_MIB MiB before it)"

get_url="$url/api/v1/assessments/$aid"
if command -v wrk > /dev/null; then
  wrk -t 2 -c "$CONNECTIONS" -d "${DURATION_S}s" --latency -H "$auth" "$get_url" > "$work/wrk"
  rps=$(awk '/^Requests\/sec:/ { printf "%.0f", $2 }' "$work/wrk")
  p50=$(awk '$1 == "50%" { print $2 }' "$work/wrk")
  p99=$(awk '$1 == "99%" { print $2 }' "$work/wrk")
  non2xx=$(awk '/Non-2xx or 3xx responses:/ { print $NF }' "$work/wrk")
  row "GET done assessment, $CONNECTIONS conn., ${DURATION_S} s (wrk)" "$rps req/s, p50 $p50, p99 $p99, non-2xx ${non2xx:-0}"
else
  echo "bench-e2e: wrk is not installed (scripts/install-test-deps.sh installs it); the GET load uses examples/loadgen.rs" >&2
  "$TARGET/release/examples/loadgen" "$get_url" "$key" --connections "$CONNECTIONS" --seconds "$DURATION_S" > "$work/load"
  rps=$(grep -o '[0-9]* req/s' "$work/load" | cut -d ' ' -f 1)
  errors=$(grep -o 'errors [0-9]*' "$work/load" | cut -d ' ' -f 2)
  lat=$(grep '^latency' "$work/load" | sed 's/^latency //')
  row "GET done assessment, $CONNECTIONS conn., ${DURATION_S} s (loadgen; wrk not installed)" "$rps req/s, $lat, errors $errors"
fi

echo
echo "| what | figure |"
echo "|---|---|"
printf '%s\n' "${rows[@]}"
