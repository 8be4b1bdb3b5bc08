#!/usr/bin/env bash
# Validates openapi.yaml (which a test holds equal to the code's document) as OpenAPI 3.1 with
# openapi-spec-validator from PyPI, in a virtualenv this script creates under target/ when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${CARGO_TARGET_DIR:-target}/py-openapi"
if [ ! -x "$venv/bin/openapi-spec-validator" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "openapi-spec-validator==0.9.0"
fi
"$venv/bin/openapi-spec-validator" openapi.yaml
