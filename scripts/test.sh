#!/usr/bin/env bash
# Runs every test of lashsim. Installs what the tests need first, so it works on a fresh clone.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

# Third-party MCAP readers for the interoperability tests, and the zenoh client of
# tests/e2e/link.rs, in a virtual environment.
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import mcap, mcap_ros2, mcap_protobuf, iceoryx2, zenoh" 2>/dev/null; then
    python3 -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check "mcap>=1.2,<2" "mcap-ros2-support>=0.5,<1" "mcap-protobuf-support>=0.5,<1" "iceoryx2==0.10.*" "eclipse-zenoh==1.10.*"
fi
export LASHSIM_PYTHON="$PWD/.venv/bin/python"

# The independent Foxglove WebSocket client of tests/e2e/foxglove.rs (Node.js, the published
# @foxglove/ws-protocol package), at the versions package-lock.json pins.
if [ ! -d tests/node/node_modules/@foxglove/ws-protocol ]; then
    npm ci --prefix tests/node --no-audit --no-fund --loglevel=error
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT

# Release profile: the physics tests integrate many steps. The end-to-end tests run the
# binaries `cargo build --release` makes: `lashsim` and the three node binaries that `launch`
# finds beside it (cargo test builds only test harnesses of other packages' binaries).
cargo build --release
set +e
cargo test --release --workspace --lib --bins --tests --no-fail-fast 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e

# One closing line for the whole run, summed over every test binary.
passed=$(grep -Eo '^test result: .* ([0-9]+) passed' "$log" | grep -Eo '[0-9]+ passed' | awk '{s+=$1} END {print s+0}')
failed=$(grep -Eo '[0-9]+ failed;' "$log" | awk '{s+=$1} END {print s+0}')
echo
echo "lashsim: ${passed} passed, ${failed} failed"
exit "$status"
