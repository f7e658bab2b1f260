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

# The server announces a 2 s lease (every 0.5 s): after it dies, cairnd and the clients drop it
# within 2 s, so the server that comes back is a new participant to them. With Fast DDS's default
# 20 s lease a server restarted sooner kept its old GUID prefix to peers that still held its old
# state: they ignored its acknowledgements until their counts passed the old ones, and never sent
# again what the old server had acknowledged (a capture of a failing run, 2026-12-25: cairnd
# resent seq 23 of its 23 endpoint announcements and never 1-22; docs/security.md, "Discovery
# server").
cat > "$WORK/ds.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="discovery_server" is_default_profile="true"><rtps><builtin><discovery_config>
    <discoveryProtocol>SERVER</discoveryProtocol>
    <leaseDuration><sec>2</sec></leaseDuration>
    <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
  </discovery_config></builtin></rtps></participant>
</profiles></dds>
XML
start_ds() {
  ip netns exec "${HOSTS_PREFIX}-ds" fast-discovery-server -i 0 -l "$(addr ds)" -p 11811 -x "$WORK/ds.xml" > "$WORK/ds.log" 2>&1 &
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

# A long-lived client: one `cairn query --lines -` process (one participant) for the whole test,
# one request line in, one reply line out.
LINE=$(python3 -c "import json; print(json.dumps(json.load(open('$REQUEST'))))")
start_client() {
  coproc CLIENT { exec ip netns exec "${HOSTS_PREFIX}-operator" "$CAIRN" query --server --domain "$DOMAIN" \
    $(dep operator) --timeout-ms 30000 --lines - 2> "$WORK/client.log"; }
  PIDS+=($CLIENT_PID)
}
long_lived() {  # ID: a path query from the long-lived client, answered OK with its id
  local reply
  echo "${LINE/\"id\": \"*([^\"])\"/\"id\": \"$1\"}" >&"${CLIENT[1]}"
  IFS= read -r -t 40 reply <&"${CLIENT[0]}" || fail "the long-lived client got no reply to $1"
  echo "$reply" | python3 -c "import json,sys; d=json.load(sys.stdin); assert d['status'] == 'OK' and d['id'] == '$1', d" ||
    fail "long-lived client, $1: $reply"
}
shopt -s extglob

# Every frame on the bridge, into the test's folder (kept with it when the test fails,
# CAIRN_KEEP_FAILED): RTPS between cairnd, the clients and the server, to read why a match did or
# did not come after the server's restart.
bridge_capture "$WORK/bridge.cap"
start_ds
start_cairnd
ask 10000 || fail "query through the discovery server: $(cat "$WORK/q.err")"
start_client
long_lived first
# cairnd killed -9 and restarted on its host: found again through the discovery server, by new
# clients and by the long-lived one, which was not restarted.
kill -9 "$CAIRND_PID"
start_cairnd
t0=$(date +%s.%N)
long_lived after-restart
echo "the long-lived client was answered $(echo "$(date +%s.%N) - $t0" | bc) s after cairnd restarted"
ask 10000 || fail "query after cairnd's restart: $(cat "$WORK/q.err")"
# Without the discovery server a new client finds nobody: discovery really goes through it...
kill -9 "$DS_PID"
if ask 3000; then fail "a client found cairnd with the discovery server down (multicast?)"; fi
# ...while endpoints matched before it went down keep working.
long_lived ds-down
# The discovery server back: cairnd re-registers by itself, new clients match again, and the
# long-lived client is still answered. (Not tested, because Fast DDS 2.9 does not do it: a cairnd
# restart *after* a discovery-server restart. The restarted server has lost the endpoints of the
# participants that outlived it, and they do not send them again; docs/security.md.)
# With Fast DDS's default 20 s lease, new clients sometimes never matched again after this
# restart (3 of 6 whole-suite runs on 2026-12-24, 2 of 5 on 2026-12-25); the cause and the short
# lease that removes it are at ds.xml above.
t0=$(date +%s.%N)
start_ds
until ask 3000; do
  [ "$(echo "$(date +%s.%N) - $t0 > 30" | bc)" = 1 ] && fail "no match 30 s after the discovery server came back"
done
echo "matched again $(echo "$(date +%s.%N) - $t0" | bc) s after the discovery server restarted"
long_lived after-ds-restart
! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
echo "ok: discovery server"
