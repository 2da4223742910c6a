#!/usr/bin/env bash
# The README's second Quick start command: set up if needed, then run the whole suite with ctest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/build"
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
