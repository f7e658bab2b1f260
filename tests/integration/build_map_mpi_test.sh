#!/usr/bin/env bash
# cairn build-map --mpi under mpirun (1-4 ranks, oversubscribed on this 2-core machine) against
# the one-process build of the same inputs: the maps must be equal byte for byte.
#   build_map_mpi_test.sh CAIRN SOURCE_DIR CASE
# Loopback only: shared memory between ranks (btl self,vader), the runtime's TCP on lo.
set -euo pipefail
CAIRN=$1
SRC=$2
CASE=$3
DATA=$SRC/data
GRAPH=$DATA/external/octomap/spherical_scan.graph
SCAN=$DATA/external/octomap/scan.dat.bz2
LOG=$DATA/world/sensors.cairnlog
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
export OMPI_MCA_btl=self,vader OMPI_MCA_oob_tcp_if_include=lo OMPI_MCA_btl_tcp_if_include=lo
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_hwloc_base_binding_policy=none
# No topology shared-memory segment: Open MPI 4.1's daemon maps it at a "hole" it finds in its
# address space and hwloc writes it there; once in a cold CI run the write hit unmapped memory
# and orted died with SIGSEGV in hwloc_shmem_topology_write. Without it each rank reads the
# topology itself (a few ms).
export OMPI_MCA_rtc_hwloc_vmhole=none

fail() { echo "FAIL: $*" >&2; exit 1; }
one() { "$CAIRN" build-map "$@" --quiet > "$WORK/one.json" || fail "one-process build-map $*"; }
ranks() {  # N ARGS...: the MPI build, bounded in time
  local n=$1; shift
  timeout 180 mpirun -n "$n" "$CAIRN" build-map --mpi "$@" --quiet > "$WORK/mpi.json" 2> "$WORK/mpi.err" ||
    { cat "$WORK/mpi.err" >&2; fail "mpirun -n $n build-map --mpi $*"; }
}
same() { cmp -s "$1" "$2" || fail "$1 and $2 differ ($(stat -c %s "$1") vs $(stat -c %s "$2") bytes)"; }
json() { python3 -c "import json,sys; d=json.load(open('$1')); print($2)"; }

case $CASE in
  graph)  # a ScanGraph, .bt and .ot; and graph2tree's own .bt
    graph2tree -i "$GRAPH" -o "$WORK/g2t.bt" > /dev/null || fail "graph2tree (octomap-tools)"
    for ext in bt ot; do
      one "$GRAPH" --out "$WORK/one.$ext"
      for n in 1 2 3 4; do
        ranks "$n" "$GRAPH" --out "$WORK/mpi$n.$ext"
        same "$WORK/one.$ext" "$WORK/mpi$n.$ext"
        [ "$(json "$WORK/mpi.json" "d['mpi']['ranks']")" = "$n" ] || fail "report names the wrong rank count"
      done
    done
    same "$WORK/g2t.bt" "$WORK/mpi4.bt"
    ;;
  cloud)  # one point cloud: every rank casts a share of its rays; 10 and 5 cm (10 cm only under
          # the sanitizers, where each build is about ten times slower: the same code runs)
    resolutions="0.1 0.05"
    [ -n "${CAIRN_UNDER_SANITIZERS:-}" ] && resolutions=0.1
    for res in $resolutions; do
      one "$SCAN" --res $res --out "$WORK/one.ot"
      for n in 1 2 3 4; do
        ranks "$n" "$SCAN" --res $res --out "$WORK/mpi$n.ot"
        same "$WORK/one.ot" "$WORK/mpi$n.ot"
        [ "$n" = 2 ] || continue
        # Work was shared: with 2 ranks each computed updates and sent some to the other.
        [ "$(json "$WORK/mpi.json" "min(r['codes_computed'] for r in d['mpi']['per_rank']) > 0")" = True ] || fail "a rank idle"
        [ "$(json "$WORK/mpi.json" "d['mpi']['bytes_routed'] > 0")" = True ] || fail "nothing routed"
      done
    done
    ;;
  log)  # a Cairn sensor log (clouds, sonar rings, skins, crater sets), .ot with the crater layer
    one "$LOG" --out "$WORK/one.ot"
    one_samples=$(json "$WORK/one.json" "d['samples']")
    for n in 1 2 3 4; do
      ranks "$n" "$LOG" --out "$WORK/mpi$n.ot"
      same "$WORK/one.ot" "$WORK/mpi$n.ot"
      [ "$(json "$WORK/mpi.json" "d['samples']")" = "$one_samples" ] || fail "sample count differs"
      # Read in disjoint parts: every rank read about its share of the file, not all of it.
      if [ "$n" -gt 1 ]; then
        [ "$(json "$WORK/mpi.json" "d['read']")" = split ] || fail "$n ranks did not split the log"
        size=$(stat -c %s "$LOG")
        [ "$(json "$WORK/mpi.json" "sum(r['log_bytes_read'] for r in d['mpi']['per_rank']) < 1.1 * $size + 1000 * $n")" = True ] ||
          fail "the ranks read more than the log once: $(json "$WORK/mpi.json" "[r['log_bytes_read'] for r in d['mpi']['per_rank']]")"
      fi
    done
    # A damaged log (one record's bytes flipped in the middle) does not split: every rank reads it
    # whole, past the corrupt record, and the map is still the one-process map.
    cp "$LOG" "$WORK/damaged.cairnlog"
    printf '\xff\xff\xff\xff' | dd of="$WORK/damaged.cairnlog" bs=1 seek=$(( $(stat -c %s "$LOG") / 2 )) conv=notrunc status=none
    "$CAIRN" build-map "$WORK/damaged.cairnlog" --out "$WORK/one_damaged.ot" --quiet > /dev/null 2>&1 || true  # 3: partial
    for n in 2 3; do
      timeout 180 mpirun -n "$n" "$CAIRN" build-map --mpi "$WORK/damaged.cairnlog" --out "$WORK/mpi_damaged.ot" --quiet \
        > "$WORK/mpi.json" 2> "$WORK/mpi.err" || true
      same "$WORK/one_damaged.ot" "$WORK/mpi_damaged.ot"
      [ "$(json "$WORK/mpi.json" "d['read']")" = whole ] || fail "a damaged log was split"
    done
    ;;
  several)  # several inputs in one order; a different order is a different map
    one "$LOG" "$GRAPH" "$SCAN" --max-range 20 --out "$WORK/one.ot"
    for n in 2 3; do
      ranks "$n" "$LOG" "$GRAPH" "$SCAN" --max-range 20 --out "$WORK/mpi$n.ot"
      same "$WORK/one.ot" "$WORK/mpi$n.ot"
    done
    ;;
  tiles)  # one .ot per tile + index.json; merged back, the gathered map
    one "$LOG" "$GRAPH" --out "$WORK/one.ot"
    ranks 3 "$LOG" "$GRAPH" --tiles "$WORK/tiles" --tile-depth 11
    [ ! -e "$WORK/map.bt" ] || fail "--tiles alone wrote a gathered map"
    count=$(json "$WORK/tiles/index.json" "len(d['tiles'])")
    [ "$count" -gt 3 ] || fail "only $count tiles"
    [ "$(ls "$WORK/tiles/tiles" | wc -l)" = "$count" ] || fail "index and tile files disagree"
    [ "$(json "$WORK/tiles/index.json" "len(set(t['owner'] for t in d['tiles']))")" = 3 ] || fail "a rank owns no tile"
    "$CAIRN" map-merge "$WORK/tiles/index.json" --out "$WORK/merged.ot" > /dev/null || fail "map-merge"
    same "$WORK/one.ot" "$WORK/merged.ot"
    # Tiles and the gathered map in one run.
    ranks 2 "$LOG" "$GRAPH" --tiles "$WORK/tiles2" --out "$WORK/both.ot"
    same "$WORK/one.ot" "$WORK/both.ot"
    ;;
  errors)  # refusals reach the user from every rank, and no rank hangs
    if timeout 120 mpirun -n 3 "$CAIRN" build-map --mpi "$WORK/missing.graph" --quiet > "$WORK/out.json" 2> "$WORK/err"; then
      fail "a missing input was accepted"
    fi
    grep -q "missing.graph" "$WORK/err" || { cat "$WORK/err"; fail "the error does not name the file"; }
    printf '1 2 3\nnan 0 0\n' > "$WORK/nan.xyz"
    if timeout 120 mpirun -n 2 "$CAIRN" build-map --mpi "$WORK/nan.xyz" --quiet > /dev/null 2> "$WORK/err"; then
      fail "a NaN point was accepted"
    fi
    grep -q "finite" "$WORK/err" || { cat "$WORK/err"; fail "no reason given for the NaN point"; }
    # A ray the map cannot hold: refused by the ranks' shared check, with the one-process message.
    printf '1 2 3\n4000 0 0\n' > "$WORK/far.xyz"
    "$CAIRN" build-map "$WORK/far.xyz" --quiet > /dev/null 2> "$WORK/one.err" && fail "a point beyond the extent was accepted"
    if timeout 120 mpirun -n 2 "$CAIRN" build-map --mpi "$WORK/far.xyz" --quiet > /dev/null 2> "$WORK/err"; then
      fail "a point beyond the extent was accepted under MPI"
    fi
    grep -qF "$(cat "$WORK/one.err")" "$WORK/err" || { cat "$WORK/one.err" "$WORK/err"; fail "messages differ"; }
    if "$CAIRN" build-map "$GRAPH" --tiles "$WORK/t" --quiet 2> "$WORK/err"; then fail "--tiles without --mpi"; fi
    if timeout 60 mpirun -n 1 "$CAIRN" build-map --mpi --plain "$GRAPH" --quiet 2> "$WORK/err"; then fail "--plain --mpi"; fi
    ;;
  hosts)  # across test hosts: three network namespaces on a private bridge, MPI over TCP there
    source "$SRC/tests/hosts/netns_hosts.sh"
    hosts_available || exit 77  # ctest: skipped, with the reason printed
    trap 'hosts_down; rm -rf "$WORK"' EXIT
    hosts_up h1 h2 h3
    export HOSTS_NS_OF="$(addr h1)=${HOSTS_PREFIX}-h1 $(addr h2)=${HOSTS_PREFIX}-h2 $(addr h3)=${HOSTS_PREFIX}-h3"
    export HOSTS_AGENT_LOG=$WORK/launched
    unset OMPI_MCA_btl OMPI_MCA_oob_tcp_if_include OMPI_MCA_btl_tcp_if_include
    across() {  # N HOSTLIST ARGS...
      local n=$1 hosts=$2; shift 2
      # Every daemon launched by mpirun itself and reached directly: with OpenMPI's default tree
      # (h2's daemon launching h3's, messages routed through it) a sanitizer run failed once with
      # "ORTE does not know how to route a message to the specified daemon" for h3 (2026-12-24).
      on h1 timeout 180 mpirun -n "$n" --host "$hosts" --mca plm_rsh_agent "$SRC/tests/hosts/netns_rsh" \
        --mca plm_rsh_no_tree_spawn 1 --mca routed direct --mca rtc_hwloc_vmhole none \
        --mca btl self,tcp --mca btl_tcp_if_include "$HOSTS_NET.0/24" --mca oob_tcp_if_include "$HOSTS_NET.0/24" \
        "$CAIRN" build-map --mpi "$@" --quiet > "$WORK/mpi.json" 2> "$WORK/mpi.err" ||
        { cat "$WORK/mpi.err" >&2; fail "mpirun across hosts ($hosts) build-map --mpi $*"; }
    }
    one "$LOG" "$GRAPH" "$SCAN" --max-range 20 --out "$WORK/one.ot"
    across 3 "$(addr h1),$(addr h2),$(addr h3)" "$LOG" "$GRAPH" "$SCAN" --max-range 20 --out "$WORK/h3.ot"
    same "$WORK/one.ot" "$WORK/h3.ot"
    across 4 "$(addr h1):2,$(addr h2),$(addr h3)" "$LOG" "$GRAPH" "$SCAN" --max-range 20 --out "$WORK/h4.ot"
    same "$WORK/one.ot" "$WORK/h4.ot"
    # The ranks really ran in the other namespaces, and traffic crossed the bridge.
    grep -q -- "-h2$" "$WORK/launched" && grep -q -- "-h3$" "$WORK/launched" || fail "no rank was launched on h2/h3"
    [ "$(json "$WORK/mpi.json" "d['mpi']['bytes_routed'] > 0")" = True ] || fail "nothing routed"
    rx=$(on h2 cat /sys/class/net/eth0/statistics/rx_bytes)
    [ "$rx" -gt 1000000 ] || fail "h2 received only $rx bytes"
    ! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
    ;;
  *) fail "unknown case $CASE" ;;
esac
echo "ok: $CASE"
