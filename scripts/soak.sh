#!/usr/bin/env bash
# The crash soak: JOBS uploads and as many assessments from CLIENTS concurrent clients while the server
# (release build) is SIGKILLed at random moments (every KILL_MIN_MS..KILL_MAX_MS) and restarted on the same
# data directory; then it proves 0 lost, 0 duplicated (one recording, one assessment and one result row per
# submission, every job done) and every report equal to a clean run's, and prints the recovery times
# (restart -> every job running at the kill done). The logic is tests/support/soak.rs; the cargo test
# `soak_under_random_sigkills_loses_and_doubles_nothing` runs a small one. Each job holds its lease
# JOB_DELAY_MS before computing (a hidden test hook), so kills land while jobs run.
# Usage: scripts/soak.sh     (env: JOBS=1000 CLIENTS=6 KILL_MIN_MS=500 KILL_MAX_MS=3000 SEED=18 LEASE_S=10
#                             JOB_DELAY_MS=150 RELEASE=1 for a release build; default: the test profile)
set -euo pipefail
cd "$(dirname "$0")/.."
SPINEDOSE_SOAK_JOBS="${JOBS:-1000}" \
SPINEDOSE_SOAK_CLIENTS="${CLIENTS:-6}" \
SPINEDOSE_SOAK_KILL_MIN_MS="${KILL_MIN_MS:-500}" \
SPINEDOSE_SOAK_KILL_MAX_MS="${KILL_MAX_MS:-3000}" \
SPINEDOSE_SOAK_SEED="${SEED:-18}" \
SPINEDOSE_SOAK_LEASE_S="${LEASE_S:-10}" \
SPINEDOSE_SOAK_JOB_DELAY_MS="${JOB_DELAY_MS:-150}" \
  cargo test ${RELEASE:+--release} --locked --test crash_recovery soak_under_random_sigkills -- --nocapture 2>&1 \
  | grep -E '^soak:|test result|panicked|FAILED|assert'
