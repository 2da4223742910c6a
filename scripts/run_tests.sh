#!/usr/bin/env bash
# The README's second Quick start command: set up if needed, then run the whole test suite with
# ctest on every core. Arguments pass through to ctest (e.g. `-R lemma` or `-LE slow`, which leaves
# out the tests labelled "slow").
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/build"
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
