#!/usr/bin/env bash
# The Tello emulator as a real host: a network namespace holds it at 192.168.10.1 (a veth pair,
# amaius at 192.168.10.2 outside). Then independent npm clients (tello-drone, tellojs) and
# amaius record with its default drone address talk to it. Without root or namespaces the test
# says so and is skipped (exit 77): the npm clients only talk to 192.168.10.1.
set -euo pipefail
amaius=$1 build=$2 source=$3
source "$(dirname "$0")/drone_host.sh"
make_drone_host tello 192.168.10

recording="$build/peers/recording"
if [[ ! -f $recording/meta.yaml ]]; then
  "$amaius" sim render "$source/sim/scenes/narrow_passage.yaml" --duration 2 --out "$recording" --log-level warn >/dev/null
fi
ip netns exec "$ns" "$amaius" sim tello --address 192.168.10.1 --recording "$recording" --duration 60 \
  --log-level warn >"$build/peers/emulator.log" 2>&1 &
emulator=$!
sleep 0.5

npm_dir="$build/peers/npm"
if [[ ! -d $npm_dir/node_modules/tello-drone || ! -d $npm_dir/node_modules/tellojs ]]; then
  npm install --prefix "$npm_dir" --no-audit --no-fund --loglevel=error tello-drone@3.0.4 tellojs@0.1.113 >/dev/null
fi
NODE_PATH="$npm_dir/node_modules" node "$source/tests/peers/tello_peers.js" tello-drone
NODE_PATH="$npm_dir/node_modules" node "$source/tests/peers/tello_peers.js" tellojs

# amaius itself with its default Tello address and ports.
"$amaius" record --drone tello --duration 3 --out "$build/peers/recorded" --log-level warn >/dev/null 2>&1
frames=$(($(wc -l <"$build/peers/recorded/video_index.csv") - 1))
samples=$(($(wc -l <"$build/peers/recorded/telemetry.csv") - 1))
echo "amaius record at 192.168.10.1: $frames frames, $samples telemetry samples"
((frames > 30 && samples > 15))
