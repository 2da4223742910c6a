#!/usr/bin/env bash
# The README's second Quick start command: set up if needed, then run the test suite with ctest.
# By default the tests labelled "slow" (long budgets, 10,000-state lemma sweeps) are left out;
# `scripts/run_tests.sh -L slow` runs only them, and any other ctest arguments pass through.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/build"
args=("$@")
if ((${#args[@]} == 0)); then args=(-LE slow); fi
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "${args[@]}"
