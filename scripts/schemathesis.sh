#!/usr/bin/env bash
# Holds the server to its own OpenAPI document: starts a real `spinedose serve` (debug build, port 0, a
# temporary data directory, its initial API key) and runs schemathesis (PyPI, pinned, in a virtualenv this
# script creates under target/ when missing) over every operation of openapi.yaml with every check, a fixed
# number of examples per operation, a fixed seed and a time cap. Any failure fails the script.
# Settings that are not flags (per-check expectations) are in scripts/schemathesis.toml, each with its reason.
#   SCHEMATHESIS_MAX_EXAMPLES (default 30)  SCHEMATHESIS_MAX_TIME_S (default 150: the run spends it all)
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
venv="$target/py-schemathesis"
if [ ! -x "$venv/bin/schemathesis" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "schemathesis==4.32.5"
fi
cargo build --locked --quiet --bin spinedose
bin="$target/debug/spinedose"

work=$(mktemp -d)
server=""
cleanup() {
  if [ -n "$server" ]; then kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$bin" serve --bind 127.0.0.1:0 --data-dir "$work/data" >"$work/stdout" 2>"$work/stderr" &
server=$!
url=""
for _ in $(seq 1 200); do
  url=$(sed -n 's/^listening on //p' "$work/stdout" | head -n 1)
  [ -n "$url" ] && break
  if ! kill -0 "$server" 2>/dev/null; then cat "$work/stderr" >&2; exit 1; fi
  sleep 0.1
done
[ -n "$url" ] || { echo "schemathesis.sh: the server did not start" >&2; cat "$work/stderr" >&2; exit 1; }
key=$(cat "$work/data/initial-api-key")

started=$(date +%s)
status=0
# One worker: with two, schemathesis 4.32.5 itself crashed now and then (a KeyError in its coverage
# phase's shared cache), which is its race, not a finding about this API.
"$venv/bin/schemathesis" --no-color --config-file scripts/schemathesis.toml run openapi.yaml \
  --url "$url" \
  --header "Authorization: Bearer $key" \
  --checks all \
  --max-examples "${SCHEMATHESIS_MAX_EXAMPLES:-30}" \
  --max-time "${SCHEMATHESIS_MAX_TIME_S:-150}" \
  --seed 18 \
  --workers 1 \
  --request-timeout 20 \
  --generation-database none \
  --report junit --report-dir "$work/report" || status=$?
echo "schemathesis.sh: $(( $(date +%s) - started )) s against $url"
exit "$status"
