#!/usr/bin/env bash
# The README's first Quick start command: set up if needed, then run the main job on ENDI.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
exec "$here/build/bin/bounds-check" --method obc --problem endi "$@"
