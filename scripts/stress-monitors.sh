#!/usr/bin/env bash
# Issue 13's stress figure: a co-simulation of 10^6 steps at full speed while monitors join
# and leave its live services all along, then the recording's counts. Every channel must
# hold all 1,000,001 steps (the recorder refuses a step out of order, so a count that is
# whole is a sequence that is whole). Prints the figures; exits non-zero if a sample is lost.
# Usage: scripts/stress-monitors.sh [STEPS]   (default 1000000)
set -euo pipefail
cd "$(dirname "$0")/.."
steps="${1:-1000000}"
bin=target/release/lashsim
[ -x "$bin" ] || cargo build --release
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
run="stress-$$"
duration=$(python3 -c "print($steps * 0.01)")
start=$(date +%s.%N)
"$bin" launch --run "$run" --set "solver.duration_s=$duration" --out "$dir/stress.mcap" >/dev/null 2>"$dir/launch.err" &
launch=$!
cycles=0
received=0
while kill -0 "$launch" 2>/dev/null; do
    # A monitor that joins, reads 100 messages (or what it gets in 2 s), and leaves.
    n=$("$bin" echo trailer/lashings --run "$run" -n 100 --wait 2 2>/dev/null | wc -l || true)
    received=$((received + n))
    "$bin" monitor --run "$run" --duration 0.1 --wait 2 >/dev/null 2>&1 || true
    cycles=$((cycles + 1))
done
wait "$launch" || { cat "$dir/launch.err"; exit 1; }
wall=$(python3 -c "import time; print(f'{time.time() - $start:.1f}')")
echo "steps: $steps (+1 for step 0), wall $wall s, monitor join/leave cycles: $cycles (echo + monitor each), live messages echoed: $received"
"$bin" info "$dir/stress.mcap" | tee "$dir/info.txt" | sed -n '1,12p'
lost=0
for topic in ship/motion trailer/state trailer/lashings trailer/supports; do
    n=$(grep "lashsim/$run/$topic " "$dir/info.txt" | awk '{print $NF}')
    want=$((steps + 1))
    [ "$n" = "$want" ] || { echo "$topic: $n of $want"; lost=$((lost + want - n)); }
done
echo "samples lost: $lost"
[ "$lost" = 0 ]
