#!/usr/bin/env bash
# Installs what the dashboard's browser test (tests/dashboard.rs) needs, only when it is missing:
# Debian's chromium (/usr/bin/chromium), and playwright-core and axe-core from npm (tests/browser/node_modules,
# exactly as pinned in tests/browser/package-lock.json), and moto's S3-compatible server (PyPI) for the s3:// test,
# and Debian's poppler-utils for the PDF tests, and Debian's wrk and time for scripts/bench-e2e.sh.
# Safe to run again and again.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x /usr/bin/chromium ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "install-test-deps: installing Debian's chromium" >&2
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y chromium
fi

# Either module missing (a node_modules from before axe-core was added, say): install the lockfile's set.
if [ ! -d tests/browser/node_modules/playwright-core ] || [ ! -d tests/browser/node_modules/axe-core ]; then
  echo "install-test-deps: npm ci --prefix tests/browser (playwright-core, axe-core)" >&2
  npm ci --prefix tests/browser --no-audit --no-fund
fi

# An S3-compatible server for the s3:// blob-store test (tests/s3_blobs.rs): moto's, from PyPI, pinned.
moto="${CARGO_TARGET_DIR:-target}/moto-venv"
if [ ! -x "$moto/bin/moto_server" ]; then
  echo "install-test-deps: moto[server] into $moto" >&2
  python3 -m venv "$moto"
  "$moto/bin/pip" install --quiet --disable-pip-version-check "moto[server]==5.1.22"
fi

# pdftotext, pdftoppm and pdfinfo for the PDF report tests (tests/pdf_report.rs, tests/api/reports.rs).
if ! command -v pdftotext >/dev/null || ! command -v pdftoppm >/dev/null || ! command -v pdfinfo >/dev/null; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "install-test-deps: installing Debian's poppler-utils" >&2
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y poppler-utils
fi

# wrk (the GET load) and GNU time (/usr/bin/time -v: wall and peak RSS) for scripts/bench-e2e.sh.
if ! command -v wrk >/dev/null || [ ! -x /usr/bin/time ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "install-test-deps: installing Debian's wrk and time" >&2
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y wrk time
fi
