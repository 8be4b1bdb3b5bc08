#!/usr/bin/env bash
# CSV ingest benchmark on the 8-hour, 1 kHz triaxial file (issue 2 item 7):
#   1. generates it (t,x,y,z; relative seconds, 6 decimals; ~28.8 M rows, ~1.1 GB) if missing,
#   2. runs the criterion parse bench (MB/s on a 20-minute table, against a csv-crate baseline),
#   3. decodes the full file with core/examples/parse_file under /usr/bin/time -v for the peak RSS.
# Targets: ≥ 400 MB/s on one core; peak RSS < 3 × the decoded f32 samples (28.8 M × 3 × 4 B = 346 MB).
# Usage: scripts/bench-parse.sh [FILE]   (default: $TMPDIR/spinedose-8h-1khz.csv); SKIP_CRITERION=1 skips 2.
set -euo pipefail
cd "$(dirname "$0")/.."
file="${1:-${TMPDIR:-/tmp}/spinedose-8h-1khz.csv}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
cargo build --release -p spinedose-core --example gen_csv --example parse_file
bin="$CARGO_TARGET_DIR/release/examples"
if [[ ! -s "$file" ]]; then
  echo "generating $file"
  "$bin/gen_csv" "$file" 8 1000
fi
ls -l "$file"
if [[ -z "${SKIP_CRITERION:-}" ]]; then
  cargo bench -p spinedose-core --bench parse
fi
# Read the file once so the timed decode measures parsing, not the disk.
cat "$file" > /dev/null
log="$(mktemp)"
/usr/bin/time -v "$bin/parse_file" "$file" 2> "$log"
grep -E "Maximum resident set size|Elapsed \(wall clock\)|User time|System time" "$log"
rss_kb=$(awk -F: '/Maximum resident set size/ {gsub(/ /, "", $2); print $2}' "$log")
rm -f "$log"
echo "peak RSS: $((rss_kb / 1024)) MiB (limit: 3 x 346 MB f32 = 1038 MB)"
