#!/usr/bin/env bash
# Runs lashsim's tests, both tiers by default. Installs what the end-to-end tier needs first, so
# it works on a fresh clone.
#
#   ./scripts/test.sh          both tiers: the fast one, then the end-to-end one
#   ./scripts/test.sh fast     the fast tier only: unit, library, in-process and golden tests,
#                              and each study of the paper on a reduced grid (about a minute)
#   ./scripts/test.sh e2e      the end-to-end tier only: the processes over iceoryx2, the
#                              third-party readers (Python, Node.js, a C compiler), strace,
#                              zenoh, and the paper's whole studies
#
# Both build in the `ci` profile (Cargo.toml says why), in target/ci/.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"
tier="${1:-all}"
case "$tier" in
    all | fast | e2e) ;;
    *) echo "usage: scripts/test.sh [all|fast|e2e]" >&2; exit 2 ;;
esac

if [ "$tier" != fast ]; then
    # Third-party MCAP readers for the interoperability tests, and the zenoh client of
    # tests/e2e/link.rs, in a virtual environment.
    if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import mcap, mcap_ros2, mcap_protobuf, iceoryx2, zenoh" 2>/dev/null; then
        python3 -m venv .venv
        .venv/bin/pip install --quiet --disable-pip-version-check "mcap>=1.2,<2" "mcap-ros2-support>=0.5,<1" "mcap-protobuf-support>=0.5,<1" "iceoryx2==0.10.*" "eclipse-zenoh==1.10.*"
    fi
    export LASHSIM_PYTHON="$PWD/.venv/bin/python"
    # The independent Foxglove WebSocket client of tests/e2e/foxglove.rs (Node.js, the
    # published @foxglove/ws-protocol package), at the versions package-lock.json pins.
    if [ ! -d tests/node/node_modules/@foxglove/ws-protocol ]; then
        npm ci --prefix tests/node --no-audit --no-fund --loglevel=error
    fi
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
set +e
# How long each phase took, printed at the end (scripts/time-tests.sh reads these lines).
phases=()
phase() { # NAME COMMAND...: run it, its output teed to the log; its time and status kept
    local name="$1" start=$SECONDS
    shift
    "$@" 2>&1 | tee -a "$log"
    local s=${PIPESTATUS[0]}
    phases+=("$name $((SECONDS - start)) s")
    status=$((status | s))
    return "$s"
}
# One build for both tiers: the binaries and every test target in one cargo invocation, so
# that one feature set serves them all (a dev-dependency that enables a feature of a shared
# crate, as proptest does of regex-syntax and rustfft of num-complex, would otherwise make
# `cargo build` and `cargo test` compile zenoh and nalgebra twice).
if phase "build" cargo build --profile ci --bins --tests; then
    if [ "$tier" != e2e ]; then
        # Every crate's unit, library and doc tests, and the root library's in-process ones.
        phase "fast-run" cargo test --profile ci
    fi
    if [ "$tier" != fast ]; then
        # The end-to-end tests run the binaries `lashsim launch` starts: `lashsim` and the
        # three node binaries beside it, which the build above made.
        phase "e2e-build" cargo test --profile ci --test e2e --no-run && phase "e2e-run" cargo test --profile ci --test e2e
    fi
fi
set -e
for p in "${phases[@]}"; do echo "lashsim phase: $p"; done

# One closing line for the whole run, summed over every test binary.
passed=$(grep -Eo '^test result: .* ([0-9]+) passed' "$log" | grep -Eo '[0-9]+ passed' | awk '{s+=$1} END {print s+0}')
failed=$(grep -Eo '[0-9]+ failed;' "$log" | awk '{s+=$1} END {print s+0}')
echo
echo "lashsim: ${passed} passed, ${failed} failed"
exit "$status"
