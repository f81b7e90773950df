#!/usr/bin/env bash
# Start PoroDEM on a fresh Debian 12 machine: installs what is missing, builds, serves.
# Extra arguments go to `porodem serve` (e.g. --port 9000 --workers 2).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/cmake/setup.sh"
cd "$root"
exec "$root/build/porodem" serve "$@"
