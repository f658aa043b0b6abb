#!/usr/bin/env bash
# The Bebop emulator as a real host: a network namespace holds it at 192.168.42.1 (a veth pair,
# amaius at 192.168.42.2 outside). Then the independent npm client node-bebop and amaius record
# with its default drone address talk to it. Without root or namespaces the test says so and is
# skipped (exit 77): node-bebop only talks to 192.168.42.1.
set -euo pipefail
amaius=$1 build=$2 source=$3
source "$(dirname "$0")/drone_host.sh"
make_drone_host bebop 192.168.42

mkdir -p "$build/peers"
recording="$build/peers/bebop_recording"
if [[ ! -f $recording/meta.yaml ]]; then
  "$amaius" sim render "$source/sim/scenes/narrow_passage.yaml" --drone bebop --duration 2 --out "$recording" \
    --log-level warn >/dev/null
fi
log="$build/peers/bebop_emulator.log"
ip netns exec "$ns" "$amaius" sim bebop --address 192.168.42.1 --recording "$recording" --duration 60 \
  --log-level warn >"$log" 2>&1 &
emulator=$!
sleep 0.5

npm_dir="$build/peers/npm"
if [[ ! -d $npm_dir/node_modules/node-bebop ]]; then
  npm install --prefix "$npm_dir" --no-audit --no-fund --loglevel=error node-bebop@0.6.0 >/dev/null
fi
NODE_PATH="$npm_dir/node_modules" node "$source/tests/peers/bebop_peers.js"

# amaius itself with its default Bebop address and ports.
"$amaius" record --drone bebop --duration 3 --out "$build/peers/bebop_recorded" --log-level warn >/dev/null 2>&1
frames=$(($(wc -l <"$build/peers/bebop_recorded/video_index.csv") - 1))
samples=$(($(wc -l <"$build/peers/bebop_recorded/telemetry.csv") - 1))
echo "amaius record at 192.168.42.1: $frames frames, $samples telemetry samples"

# The emulator says which flight commands reached it.
kill -INT "$emulator"
wait "$emulator" || true
emulator=
grep -q "flight command: Piloting.TakeOff" "$log" || { cat "$log"; echo "takeoff did not reach the emulator"; exit 1; }
grep -q "flight command: Piloting.Landing" "$log" || { cat "$log"; echo "landing did not reach the emulator"; exit 1; }
echo "node-bebop's takeoff and landing reached the emulator"
((frames > 30 && samples > 8))
