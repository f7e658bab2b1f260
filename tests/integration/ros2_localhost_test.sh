#!/usr/bin/env bash
# ROS 2's localhost-only discovery on the namespace test hosts `robot` and `viewer`: cairnd --ros2
# runs on the robot with Cairn's own topics on the network (--profile deployment). With
# ROS_LOCALHOST_ONLY=1 (Humble) or ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (Iron and later) its
# ROS 2 participant keeps to loopback: a ROS 2 node on the same host still gets /octomap_binary, one
# on the viewer host gets nothing; with neither set the viewer's node gets the map (the control).
# The ROS 2 node is written with Cyclone DDS (tests/ros2/cyclone_ros2_client.c), another vendor.
#   ros2_localhost_test.sh CAIRN CAIRND SOURCE_DIR CYCLONE_ROS2_CLIENT
set -euo pipefail
source "$(dirname "$0")/../hosts/scaffold.sh"
NODE=${CASE:?usage: $0 CAIRN CAIRND SOURCE_DIR CYCLONE_ROS2_CLIENT}
hosts_available || exit 77
hosts_up robot viewer
ROS_DOMAIN=$((DOMAIN + 1))
# Cyclone on the host's own subnet address (multicast discovery on the bridge), or on loopback.
on_net() { echo "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"$(addr "$1")\"/></Interfaces></General></Domain></CycloneDDS>"; }
ON_LOOPBACK="<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>"

start_cairnd() {  # ENV=VALUE...: cairnd --ros2 on the robot, and a map in it
  # ip netns exec and env exec in turn: $! is cairnd itself, for its exit status.
  ip netns exec "${HOSTS_PREFIX}-robot" env "$@" "$CAIRND" --domain "$DOMAIN" --profile deployment --empty --ros2 --ros2-domain "$ROS_DOMAIN" \
    --ros2-map-period 0.2 > "$WORK/cairnd.log" 2>&1 &
  CAIRND_PID=$!
  PIDS+=($CAIRND_PID)
  for _ in $(seq 150); do grep -q "cairnd ready" "$WORK/cairnd.log" && break; sleep 0.1; done
  grep -q "cairnd ready" "$WORK/cairnd.log" || fail "cairnd did not start ($*)"
  # The bundled bag onto Cairn's own sensor topics, from the robot host: the map changes, so every
  # map topic is published (stamped 0: no ROS 2 sample was applied).
  timeout 60 ip netns exec "${HOSTS_PREFIX}-robot" "$CAIRN" play "$SRC/data/bags/room.bag" --rate 0 --domain "$DOMAIN" \
    --profile deployment > "$WORK/play.log" 2>&1 || fail "cairn play ($*)"
  # Every sample is applied when play returns (acknowledged); the map of the last one is published
  # within --ros2-map-period (0.2 s). A node joining before that would take an earlier map.
  sleep 1
}
stop_cairnd() {
  kill -TERM "$CAIRND_PID"
  wait "$CAIRND_PID" || fail "cairnd did not stop cleanly"
}
receive() {  # HOST CYCLONE_CONFIG SECONDS: a late joiner's /octomap_binary; the client's exit status
  local status=0
  timeout 60 ip netns exec "${HOSTS_PREFIX}-$1" env CYCLONEDDS_URI="$2" "$NODE" receive "$ROS_DOMAIN" \
    "$WORK/map-$1.bin" 0 0 "$3" > "$WORK/receive.log" 2>&1 || status=$?
  return $status
}

for setting in ROS_LOCALHOST_ONLY=1 ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST; do
  start_cairnd "$setting"
  grep -q "(localhost only)" "$WORK/cairnd.log" || fail "$setting: cairnd does not say its ROS 2 side is localhost only"
  receive robot "$ON_LOOPBACK" 20 || fail "$setting: a ROS 2 node on the robot got no map (status $?)"
  bytes=$(stat -c %s "$WORK/map-robot.bin")
  [ "$bytes" -gt 1000 ] || fail "$setting: the robot's node got a map of $bytes bytes"
  status=0
  receive viewer "$(on_net viewer)" 8 || status=$?
  [ "$status" = 2 ] || fail "$setting: the viewer host's node was not left without a map (status $status)"
  echo "$setting: the robot's node got the map ($bytes bytes), the viewer's none in 8 s"
  stop_cairnd
done

# The control: without either setting the ROS 2 participant follows --profile deployment, and the
# viewer host's node gets the same map.
start_cairnd ROS_LOCALHOST_ONLY=0
receive viewer "$(on_net viewer)" 20 || fail "unset: the viewer host's node got no map (status $?)"
cmp -s "$WORK/map-viewer.bin" "$WORK/map-robot.bin" || fail "the viewer's map differs from the robot's"
echo "ROS_LOCALHOST_ONLY=0: the viewer's node got the same map"
stop_cairnd
echo "PASS"
