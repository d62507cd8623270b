#!/usr/bin/env bash
# Times the test suite as CI meets it: a fresh clone of this checkout's HEAD in a temporary
# directory (no target/, no .venv, no node_modules), then `CI=true bash .ci/run` there, from
# clone to closing line. Prints each phase's time (scripts/test.sh's `lashsim phase:` lines:
# the fast tier's build and run, the end-to-end tier's build and run) and the total.
# docs/performance.md's test-suite table comes from this command. It takes about ten minutes
# and both cores.
#
#   ./scripts/time-tests.sh [KEEP_DIR]    (the clone is removed afterwards unless KEEP_DIR is given)
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
dir="${1:-$(mktemp -d)}"
start=$SECONDS
git clone --quiet "$src" "$dir/lashsim"
cd "$dir/lashsim"
log="$dir/ci.log"
set +e
CI=true bash .ci/run > "$log" 2>&1
status=$?
set -e
total=$((SECONDS - start))
echo "fresh clone of $(git rev-parse --short HEAD), $(nproc) cores:"
grep '^lashsim phase: ' "$log" | sed 's/^lashsim phase: /  /'
grep -E '^lashsim: [0-9]+ passed' "$log" | sed 's/^/  /'
echo "  clone to closing line: $total s (exit status $status)"
if [ -z "${1:-}" ]; then rm -rf "$dir"; else echo "  log: $log"; fi
exit "$status"
