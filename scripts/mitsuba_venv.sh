#!/usr/bin/env bash
# Creates the virtual environment that `furnace external --renderer mitsuba3` and
# tests/mitsuba.rs use, `target/mitsuba-venv`, with the pinned Mitsuba 3 in it, when it
# is missing. Idempotent: a venv whose python imports the pinned version is left alone.
# Usage: scripts/mitsuba_venv.sh [VENV_DIR]   (prints the venv's python on stdout)
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${1:-target/mitsuba-venv}"
pin="3.9.1"
py="$venv/bin/python"
if [ -x "$py" ] && "$py" -c "import mitsuba, numpy, sys; sys.exit(mitsuba.__version__ != '$pin')" 2>/dev/null; then
  echo "$py"
  exit 0
fi
# One installer at a time (cargo test runs test binaries in parallel; CI and a test may race).
mkdir -p "$(dirname "$venv")"
exec 9>"$venv.lock"
flock 9
if ! { [ -x "$py" ] && "$py" -c "import mitsuba, numpy, sys; sys.exit(mitsuba.__version__ != '$pin')" 2>/dev/null; }; then
  python3 -m venv "$venv" >&2
  "$py" -m pip install --quiet --disable-pip-version-check "mitsuba==$pin" numpy >&2
fi
echo "$py"
