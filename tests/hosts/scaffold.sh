# What every script test of real processes on the namespace hosts shares. Source it with the
# test's own arguments, CAIRN CAIRND SOURCE_DIR [CASE]:
#   source "$(dirname "$0")/../hosts/scaffold.sh"
#   CAIRN, CAIRND, SRC, CASE   those arguments
#   netns_hosts.sh's functions (hosts_available, hosts_up, on, addr, hosts_down)
#   WORK      a temporary directory, removed on exit
#   PIDS      background processes to kill -9 on exit (append with PIDS+=($!))
#   fail MSG  prints MSG and the tail of every $WORK/*.log, exits 1; with CAIRN_KEEP_FAILED set
#             (scripts/soak sets it), the whole of $WORK is copied there first, traces and all
#   json FILE EXPR   evaluates a Python expression over the JSON in FILE (as d)
#   bridge_capture FILE   every frame on the hosts' bridge into FILE (length-prefixed)
#   DOMAIN    a free DDS domain for this run, and DOMAIN + 1 (namespace hosts cannot collide anyway)
# On exit the namespace hosts are removed too, if netns_hosts.sh was sourced and hosts_up ran.
CAIRN=${1:?usage: $0 CAIRN CAIRND SOURCE_DIR [CASE]}
CAIRND=${2:?usage: $0 CAIRN CAIRND SOURCE_DIR [CASE]}
SRC=${3:?usage: $0 CAIRN CAIRND SOURCE_DIR [CASE]}
CASE=${4:-}
source "$SRC/tests/hosts/netns_hosts.sh"
WORK=$(mktemp -d)
PIDS=()
# A DDS domain and the next one, reserved for this script as the C++ tests reserve theirs
# (testing/server.h's ReserveDomain; reserve_domain.py holds them until this shell exits): a free
# port alone was not enough, since a test that stops its cairnd for a moment frees its port.
DOMAIN=$(python3 "$SRC/tests/hosts/reserve_domain.py" $$)
scaffold_cleanup() {
  local p
  for p in "${PIDS[@]}"; do kill -9 "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  if [ "$(type -t hosts_down)" = function ]; then hosts_down; fi
  rm -rf "$WORK"
}
trap scaffold_cleanup EXIT
fail() {
  local f
  echo "FAIL: $*" >&2
  for f in "$WORK"/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 8 "$f" >&2; }; done
  if [ -n "${CAIRN_KEEP_FAILED:-}" ]; then
    local kept
    kept="$CAIRN_KEEP_FAILED/$(basename "$0" .sh)${CASE:+-$CASE}-$(date +%H%M%S)-$$"
    mkdir -p "$kept" && cp -r "$WORK/." "$kept/" 2> /dev/null
    echo "kept: $kept" >&2
  fi
  exit 1
}
json() { python3 -c "import json,sys; d=json.load(open('$1')); print($2)"; }
# Every frame on the namespace hosts' bridge into FILE, each after its length (4 bytes, little
# endian), until the test ends; returns once the capture runs. Call after hosts_up.
bridge_capture() {  # FILE
  ip netns exec "${HOSTS_PREFIX}-br" python3 -c "
import socket, sys
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(3))
with open(sys.argv[1], 'wb') as f:
    while True:
        frame = s.recv(65535)
        f.write(len(frame).to_bytes(4, 'little') + frame); f.flush()" "$1" &
  PIDS+=($!)
  local _
  for _ in $(seq 100); do [ -e "$1" ] && return 0; sleep 0.1; done
  fail "the capture on the bridge did not start"
}
