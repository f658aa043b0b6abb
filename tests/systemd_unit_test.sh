#!/usr/bin/env bash
# The service unit passes systemd-analyze verify (with ExecStart pointing at the built amaiusd),
# and its security exposure is printed. Skipped (exit 77) where systemd is absent.
set -euo pipefail
unit=$1 amaiusd=$2 work=$3
if ! command -v systemd-analyze >/dev/null; then
  echo "systemd-analyze not found: skipped"
  exit 77
fi
mkdir -p "$work"
sed "s|^ExecStart=[^ ]*|ExecStart=$amaiusd|" "$unit" >"$work/amaiusd.service"
output=$(systemd-analyze verify "$work/amaiusd.service" 2>&1) || { echo "$output"; exit 1; }
if [[ -n $output ]]; then
  echo "$output"
  echo "systemd-analyze verify warned"
  exit 1
fi
echo "systemd-analyze verify: clean"
systemd-analyze security --offline=true "$work/amaiusd.service" 2>&1 | tail -1
