# Test hosts inside this machine: Linux network namespaces joined by veth pairs to a bridge that
# lives in its own namespace. The subnet exists only inside those namespaces (the root namespace
# gets no interface, route or address), so no packet can leave them. Source this file, then:
#   hosts_up NAME...      one namespace per name, addresses $HOSTS_NET.1, .2, ... in that order
#   on NAME CMD...        runs CMD inside host NAME
#   addr NAME             its address
#   hosts_down            removes every namespace made: call it from the caller's EXIT trap
# Needs root (CAP_NET_ADMIN); hosts_available says whether this machine can.
HOSTS_NET=${HOSTS_NET:-10.254.17}
HOSTS_PREFIX=${HOSTS_PREFIX:-cairn$$}
declare -A HOSTS_ADDR=()
HOSTS_MADE=()

hosts_available() {
  [ "$(id -u)" = 0 ] || { echo "SKIP: test hosts need root (network namespaces)"; return 1; }
  command -v ip > /dev/null || { echo "SKIP: iproute2 (ip) missing"; return 1; }
  ip netns add "${HOSTS_PREFIX}-probe" 2> /dev/null || { echo "SKIP: cannot create network namespaces here"; return 1; }
  ip netns del "${HOSTS_PREFIX}-probe"
}

hosts_down() {
  local ns
  for ns in "${HOSTS_MADE[@]}"; do ip netns del "$ns" 2> /dev/null || true; done
  HOSTS_MADE=()
}

hosts_up() {
  local br="${HOSTS_PREFIX}-br" i=1 h ns
  ip netns add "$br" && HOSTS_MADE+=("$br")
  ip -n "$br" link add br0 type bridge
  ip -n "$br" link set br0 up
  for h in "$@"; do
    ns="${HOSTS_PREFIX}-$h"
    ip netns add "$ns" && HOSTS_MADE+=("$ns")
    # Made inside the namespaces directly: the root namespace never holds either end.
    ip -n "$br" link add "p$i" type veth peer name eth0 netns "$ns"
    ip -n "$br" link set "p$i" master br0 up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "$HOSTS_NET.$i/24" dev eth0
    ip -n "$ns" link set eth0 up
    ip -n "$ns" route add 224.0.0.0/4 dev eth0  # DDS discovery multicast stays on the bridge
    HOSTS_ADDR[$h]="$HOSTS_NET.$i"
    i=$((i + 1))
  done
}

on() { local h=$1; shift; ip netns exec "${HOSTS_PREFIX}-$h" "$@"; }
addr() { echo "${HOSTS_ADDR[$1]}"; }
# The host whose address is $1 (for launchers that name hosts by address).
host_of() { local h; for h in "${!HOSTS_ADDR[@]}"; do [ "${HOSTS_ADDR[$h]}" = "$1" ] && echo "$h"; done; }
