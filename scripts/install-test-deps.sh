#!/usr/bin/env bash
# Installs what the dashboard's browser test (tests/dashboard.rs) needs, only when it is missing:
# Debian's chromium (/usr/bin/chromium), and playwright-core and axe-core from npm (tests/browser/node_modules,
# exactly as pinned in tests/browser/package-lock.json). Safe to run again and again.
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
