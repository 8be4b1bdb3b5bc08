#!/usr/bin/env bash
# Generates a Python client from openapi.yaml with openapi-python-client (PyPI, pinned, in a virtualenv this
# script creates under target/ when missing; settings in scripts/python-client.yaml) into target/py-client/
# and installs it into that virtualenv. The generator's output is printed; any warning about the document
# fails the script (--fail-on-warning; tests/api/python_client.rs also refuses one in the output).
#   Afterwards: target/py-client-venv/bin/python -c 'import spinedose_client'
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
# Absolute: the generator runs its post hooks inside the output directory, with PATH naming this venv.
case "$target" in /*) ;; *) target="$PWD/$target" ;; esac
venv="$target/py-client-venv"
out="$target/py-client"
if [ ! -x "$venv/bin/openapi-python-client" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --root-user-action=ignore \
    "openapi-python-client==0.29.1"
fi
# The generator's output alone goes to $out.log as well, for tests/api/python_client.rs to read.
# On PATH for the generator's post hooks: ruff (one of its dependencies) lints and formats the output.
status=0
PATH="$venv/bin:$PATH" "$venv/bin/openapi-python-client" generate --path openapi.yaml --output-path "$out" \
  --overwrite --config scripts/python-client.yaml --fail-on-warning >"$out.log" 2>&1 || status=$?
cat "$out.log"
if [ "$status" -ne 0 ] || grep -qiE 'warning|unable to parse' "$out.log"; then
  echo "python-client.sh: the generator did not take openapi.yaml cleanly (status $status)" >&2
  exit 1
fi
# --no-deps: the client's dependencies (httpx, attrs) are the generator's own, already here.
"$venv/bin/pip" install --quiet --disable-pip-version-check --root-user-action=ignore --no-deps \
  --force-reinstall "$out"
