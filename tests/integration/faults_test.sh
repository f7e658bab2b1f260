#!/usr/bin/env bash
# A sensor stream across test hosts (network namespaces, private bridge) under faults, real
# processes, bounded in count and time:
#   faults_test.sh CAIRN CAIRND SOURCE_DIR CASE [ROUNDS]
# loss:  the bundled world log played ROUNDS times (default 21: 10,164 samples; the sanitizer
#        build plays 5) from `vehicle` with 5 % of the
#        packets dropped each way (nftables: numgen random mod 100 < 5) — every acknowledged
#        sample is in cairnd's log, the vehicle's count of acks equals the log's count, and
#        cairnd's map equals an offline build of its log
# cut:   the vehicle's link down for 10 s in mid-stream, then up: the stream resumes by itself,
#        nothing acknowledged is lost
# tbf:   the vehicle's link limited to 2 Mbit/s each way (tc tbf, 400 ms of queue): the log played
#        3 times, every sample acknowledged, nothing lost, the map = the offline build
# tbf_short: the same with 50 ms of queue and datagrams of at most 8 KB on both sides
set -euo pipefail
source "$(dirname "$0")/../hosts/scaffold.sh"
ROUNDS=${5:-21}
LOG=$SRC/data/world/sensors.cairnlog
hosts_available || exit 77
if [ "$CASE" = loss ]; then command -v nft > /dev/null || { echo "SKIP: nft (Debian nftables) missing"; exit 77; }; fi
command -v tc > /dev/null || { echo "SKIP: tc (Debian iproute2) missing"; exit 77; }
hosts_up server vehicle
UDP_MAX=""
[ "$CASE" = tbf_short ] && UDP_MAX=8192
dep() { echo --profile deployment --interface "$(addr "$1")" ${UDP_MAX:+--udp-max-message $UDP_MAX}; }

ip netns exec "${HOSTS_PREFIX}-server" "$CAIRND" --domain "$DOMAIN" $(dep server) --empty --data-dir "$WORK/data" \
  > "$WORK/cairnd.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do grep -q "cairnd ready" "$WORK/cairnd.log" 2> /dev/null && break; sleep 0.1; done
grep -q "cairnd ready" "$WORK/cairnd.log" || fail "cairnd did not start"

play() {  # ROUNDS: the log from the vehicle host, as fast as acknowledged
  timeout 600 ip netns exec "${HOSTS_PREFIX}-vehicle" "$CAIRN" play "$LOG" --rate 0 --rounds "$1" --ack-timeout 60 \
    --domain "$DOMAIN" $(dep vehicle) > "$WORK/play.json" 2> "$WORK/play.log" ||
    fail "play exited $?: $(tail -3 "$WORK/play.log") $(cat "$WORK/play.json")"
}

case $CASE in
  loss)
    ip netns exec "${HOSTS_PREFIX}-vehicle" nft -f - <<'EOF'
table inet cairn_loss {
  chain out { type filter hook output priority 0; numgen random mod 100 < 5 drop; }
  chain in { type filter hook input priority 0; numgen random mod 100 < 5 drop; }
}
EOF
    t0=$(date +%s.%N)
    play "$ROUNDS"
    seconds=$(echo "$(date +%s.%N) - $t0" | bc)
    dropped=$(ip netns exec "${HOSTS_PREFIX}-vehicle" nft list ruleset | grep -c drop)
    [ "$dropped" = 2 ] || fail "the loss rules are not in place"
    ;;
  cut)
    play_bg() {
      timeout 600 ip netns exec "${HOSTS_PREFIX}-vehicle" "$CAIRN" play "$LOG" --rate 0 --rounds 6 --ack-timeout 60 \
        --domain "$DOMAIN" $(dep vehicle) > "$WORK/play.json" 2> "$WORK/play.log"
    }
    t0=$(date +%s.%N)
    play_bg &
    PLAY=$!
    # Mid-stream: after some samples are in cairnd's log.
    for _ in $(seq 200); do
      [ -s "$WORK/data/sensors.cairnlog" ] && [ "$(stat -c %s "$WORK/data/sensors.cairnlog")" -gt 200000 ] && break
      sleep 0.05
    done
    ip -n "${HOSTS_PREFIX}-vehicle" link set eth0 down
    sleep 10
    before=$(stat -c %s "$WORK/data/sensors.cairnlog")
    ip -n "${HOSTS_PREFIX}-vehicle" link set eth0 up
    ip -n "${HOSTS_PREFIX}-vehicle" route add 224.0.0.0/4 dev eth0 2> /dev/null || true  # dropped with the link
    up=$(date +%s.%N)
    until [ "$(stat -c %s "$WORK/data/sensors.cairnlog")" -gt "$before" ]; do
      [ "$(echo "$(date +%s.%N) - $up > 60" | bc)" = 1 ] && fail "the stream did not resume within 60 s of the link coming back"
      sleep 0.02
    done
    echo "stream resumed $(echo "$(date +%s.%N) - $up" | bc) s after the link came back"
    wait "$PLAY" || fail "play did not survive the 10 s cut: $(tail -3 "$WORK/play.log")"
    seconds=$(echo "$(date +%s.%N) - $t0" | bc)
    ;;
  tbf)
    # Both directions of the vehicle's link: its own eth0 (egress) and the bridge port facing it.
    on vehicle tc qdisc add dev eth0 root tbf rate 2mbit burst 16kb latency 400ms
    ip -n "${HOSTS_PREFIX}-br" link show p2 > /dev/null 2>&1 || fail "no bridge port p2 for the vehicle"
    ip -n "${HOSTS_PREFIX}-br" link set p2 up
    ip netns exec "${HOSTS_PREFIX}-br" tc qdisc add dev p2 root tbf rate 2mbit burst 16kb latency 400ms
    t0=$(date +%s.%N)
    play 3
    seconds=$(echo "$(date +%s.%N) - $t0" | bc)
    on vehicle tc qdisc show dev eth0 | grep -q tbf || fail "the rate limit is not in place"
    rate=$(echo "3 * $(stat -c %s "$LOG") * 8 / $seconds / 1000000" | bc -l)
    printf 'limited to 2 Mbit/s: %.2f Mbit/s of log payload acknowledged\n' "$rate"
    ;;
  tbf_short)
    # 50 ms of queue (12.5 KB): a 64 KB datagram never passes whole, so both sides send datagrams
    # of at most 8 KB (--udp-max-message) and RTPS fragments the samples itself.
    on vehicle tc qdisc add dev eth0 root tbf rate 2mbit burst 16kb latency 50ms
    ip netns exec "${HOSTS_PREFIX}-br" tc qdisc add dev p2 root tbf rate 2mbit burst 16kb latency 50ms
    t0=$(date +%s.%N)
    play 3
    seconds=$(echo "$(date +%s.%N) - $t0" | bc)
    rate=$(echo "3 * $(stat -c %s "$LOG") * 8 / $seconds / 1000000" | bc -l)
    printf 'limited to 2 Mbit/s with 50 ms of queue: %.2f Mbit/s of log payload acknowledged\n' "$rate"
    ;;
  *) fail "unknown case $CASE" ;;
esac

acked=$(json "$WORK/play.json" "d['acknowledged']")
sent=$(json "$WORK/play.json" "d['sent']")
[ "$(json "$WORK/play.json" "d['unanswered']")" = 0 ] || fail "unanswered samples: $(cat "$WORK/play.json")"
[ "$acked" = "$sent" ] || fail "$sent sent, $acked acknowledged"
# cairnd's log holds exactly the acknowledged samples; its map is the offline build of that log.
"$CAIRN" build-map "$WORK/data/sensors.cairnlog" --out "$WORK/offline.bt" --quiet > "$WORK/offline.json"
logged=$(json "$WORK/offline.json" "d['samples']")
[ "$logged" = "$acked" ] || fail "the vehicle counted $acked acknowledgements, cairnd's log holds $logged samples"
echo '{"type": "map_query", "id": "s", "kind": "stats"}' > "$WORK/stats.json"
timeout 60 ip netns exec "${HOSTS_PREFIX}-vehicle" "$CAIRN" query --server --domain "$DOMAIN" $(dep vehicle) \
  --timeout-ms 30000 "$WORK/stats.json" > "$WORK/served.json" || fail "stats query"
for k in occupied_leaves free_leaves nodes; do
  a=$(json "$WORK/served.json" "d['stats']['$k']")
  b=$(json "$WORK/offline.json" "d['stats']['$k']")
  [ "$a" = "$b" ] || fail "served $k $a, offline build of the log $b"
done
[ "$(json "$WORK/served.json" "d['seq']")" = "$logged" ] || fail "served seq differs from the log's count"
echo "ok: $CASE: $acked samples acknowledged = logged, map = offline build, $seconds s, $(json "$WORK/play.json" "d.get('resent', 0)") resent"
