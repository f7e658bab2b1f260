#!/usr/bin/env bash
# Discovery through Fast DDS's Discovery Server (`fastdds discovery`, Debian fastdds-tools) on the
# namespace test hosts: ds, server (cairnd), operator. Clients have no multicast discovery, so
# they find cairnd only through the server; the server's and cairnd's restarts are survived.
#   discovery_server_test.sh CAIRN CAIRND SOURCE_DIR
set -euo pipefail
source "$(dirname "$0")/../hosts/scaffold.sh"
REQUEST=$SRC/docs/examples/path.json
# `fastdds discovery` is a Python wrapper that spawns this binary: run it directly, so that
# kill -9 stops the server itself.
command -v fast-discovery-server > /dev/null || { echo "SKIP: fast-discovery-server (Debian fastdds-tools) missing"; exit 77; }
hosts_available || exit 77
hosts_up ds server operator
DS="$(addr ds):11811"
dep() { echo --profile deployment --interface "$(addr "$1")" --discovery-server "$DS"; }

start_ds() {
  ip netns exec "${HOSTS_PREFIX}-ds" fast-discovery-server -i 0 -l "$(addr ds)" -p 11811 > "$WORK/ds.log" 2>&1 &
  DS_PID=$!
  PIDS+=($DS_PID)
  sleep 1
}
start_cairnd() {
  ip netns exec "${HOSTS_PREFIX}-server" "$CAIRND" --domain "$DOMAIN" $(dep server) --no-shm > "$WORK/cairnd.log" 2>&1 &
  CAIRND_PID=$!
  PIDS+=($CAIRND_PID)
  for _ in $(seq 100); do grep -q "cairnd ready" "$WORK/cairnd.log" && return 0; sleep 0.1; done
  fail "cairnd did not start"
}
ask() {  # TIMEOUT_MS: one path query from the operator host
  timeout 30 ip netns exec "${HOSTS_PREFIX}-operator" "$CAIRN" query --server --domain "$DOMAIN" $(dep operator) \
    --timeout-ms "$1" "$REQUEST" > "$WORK/q.json" 2> "$WORK/q.err" && grep -q '"status": "OK"' "$WORK/q.json"
}

start_ds
start_cairnd
ask 10000 || fail "query through the discovery server: $(cat "$WORK/q.err")"
# Without the discovery server a new client finds nobody: discovery really goes through it.
kill -9 "$DS_PID"
if ask 3000; then fail "a client found cairnd with the discovery server down (multicast?)"; fi
# The discovery server back: cairnd re-registers by itself, new clients match again.
t0=$(date +%s.%N)
start_ds
until ask 3000; do
  [ "$(echo "$(date +%s.%N) - $t0 > 30" | bc)" = 1 ] && fail "no match 30 s after the discovery server came back"
done
echo "matched again $(echo "$(date +%s.%N) - $t0" | bc) s after the discovery server restarted"
# cairnd killed -9 and restarted on its host: found again through the discovery server.
kill -9 "$CAIRND_PID"
start_cairnd
ask 10000 || fail "query after cairnd's restart: $(cat "$WORK/q.err")"
! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
echo "ok: discovery server"
