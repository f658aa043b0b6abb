# Sourced by the peer tests: makes a network namespace that holds an emulated drone at its real
# address (a veth pair, amaius at .2 outside), or exits 77 (skipped) where that is not possible.
# make_drone_host NAME SUBNET (e.g. tello 192.168.10) sets $ns; the namespace, the veth pair and
# the background $emulator go away on exit.
make_drone_host() {
  local name=$1 subnet=$2
  ns=amaius_${name}_$$
  outside=${name:0:2}o$$
  inside=${name:0:2}i$$
  if [[ $EUID -ne 0 ]] || ! ip netns add "$ns" 2>/dev/null; then
    echo "$name peers: cannot make a network namespace here (needs root and iproute2): skipped"
    exit 77
  fi
  trap cleanup_drone_host EXIT
  ip link add "$outside" type veth peer name "$inside"
  ip link set "$inside" netns "$ns"
  ip addr add "$subnet.2/24" dev "$outside"
  ip link set "$outside" up
  ip netns exec "$ns" ip addr add "$subnet.1/24" dev "$inside"
  ip netns exec "$ns" ip link set "$inside" up
  ip netns exec "$ns" ip link set lo up
}

cleanup_drone_host() {
  [[ -n ${emulator:-} ]] && kill "$emulator" 2>/dev/null || true
  ip netns del "$ns" 2>/dev/null || true
  ip link del "$outside" 2>/dev/null || true
}
