#!/usr/bin/env bash
# The smallest real piece of a sharded live world (docs/scale.md): two cairnd shards, "west" and
# "east", on two namespace test hosts, each keeping only its region's tiles and serving DDS
# partition region/NAME; a third, unsharded cairnd on its own host as the reference. From an
# operator host, `cairn play --regions` routes the bundled sensor log across the shards (each
# sample to the shards its rays touch) and plays it once more into the reference; a map_query box
# spanning both regions, fanned out by `cairn query --server --regions` and merged, must equal
# the reference's answer voxel for voxel, each shard must answer only for its own side, and a
# shard killed with -9 and restarted on its data dir must give the same answer again.
#   shards_test.sh CAIRN CAIRND SOURCE_DIR
set -euo pipefail
source "$(dirname "$0")/../hosts/scaffold.sh"
hosts_available || exit 77
hosts_up west east whole operator
LOG=$SRC/data/world/sensors.cairnlog
# The documented table: west owns the tiles west of x = 15 m (tile edges at 12.8 m), east the
# rest; the split runs through the bundled log's scene.
REGIONS=$SRC/docs/examples/regions.json
dep() { echo --profile deployment --interface "$(addr "$1")" --domain "$DOMAIN"; }

ready_count() {  # HOST: how many times its cairnd said it was ready (0 before its log exists)
  local n
  n=$(grep -c "cairnd ready" "$WORK/$1.log" 2> /dev/null) || true
  echo "${n:-0}"
}
start() {  # HOST [cairnd flags...]
  local h=$1
  shift
  # The log is appended to across a restart: wait for one more "cairnd ready" than it has now
  # (grepping for the first one let a restarted shard be asked while it was still replaying).
  local before
  before=$(ready_count "$h")
  # ip netns exec execs cairnd: $! is cairnd itself, so kill -9 stops it (through the `on`
  # function, $! was a subshell and kill -9 left cairnd running, with the old east shard alive).
  ip netns exec "${HOSTS_PREFIX}-$h" "$CAIRND" $(dep "$h") --empty --data-dir "$WORK/$h.data" "$@" >> "$WORK/$h.log" 2>&1 &
  PIDS+=($!)
  eval "PID_$h=$!"
  for _ in $(seq 600); do
    (( $(ready_count "$h") > before )) && return 0
    sleep 0.1
  done
  fail "cairnd on $h did not start"
}
start west --regions "$REGIONS" --shard west
start east --regions "$REGIONS" --shard east
start whole
grep -q "shard west" "$WORK/west.log" || fail "the west cairnd does not say it is a shard"

# The sensor stream: routed across the shards, and the same log into the reference.
on operator timeout 120 "$CAIRN" play "$LOG" --rate 0 --regions "$REGIONS" $(dep operator) > "$WORK/play.json" \
  2> "$WORK/play.err" || fail "sharded play: $(cat "$WORK/play.err")"
on operator timeout 120 "$CAIRN" play "$LOG" --rate 0 $(dep operator) > "$WORK/play_whole.json" \
  2> "$WORK/play_whole.err" || fail "play into the reference: $(cat "$WORK/play_whole.err")"
read -r samples acked west_n east_n <<< "$(json "$WORK/play.json" \
  "d['samples'], d['acknowledged'], d['sent_to']['west'], d['sent_to']['east']")"
[ "$acked" = "$samples" ] || fail "sharded play: $acked of $samples samples acknowledged by every shard they went to"
[ "$west_n" -gt 0 ] && [ "$east_n" -gt 0 ] || fail "the stream did not reach both shards (west $west_n, east $east_n)"
[ $((west_n + east_n)) -lt $((2 * samples)) ] || fail "every sample went to both shards: routing did nothing"
echo "routed $samples samples: $west_n to west, $east_n to east"

# One box spanning both regions.
cat > "$WORK/box.json" <<JSON
{"type": "map_query", "id": "span", "kind": "box", "min": [-1, -20, -0.1], "max": [70, 24, 3]}
JSON
ask() {  # OUT [cairn query flags...]
  local out=$1
  shift
  on operator timeout 60 "$CAIRN" query --server $(dep operator) --timeout-ms 20000 "$@" "$WORK/box.json" > "$WORK/$out.json" \
    2> "$WORK/$out.err" || fail "query $out: $(cat "$WORK/$out.err") $(cat "$WORK/$out.json")"
}
ask merged --regions "$REGIONS"
ask reference
ask west_only --partition region/west
ask east_only --partition region/east
python3 - "$WORK" <<'PY' || fail "the merged answer differs from one cairnd's"
import json, sys
w = sys.argv[1]
load = lambda n: json.load(open(f"{w}/{n}.json"))
vox = lambda r: {tuple(round(c, 4) for c in v) for v in r.get("voxels", [])}
m, ref, west, east = (load(n) for n in ("merged", "reference", "west_only", "east_only"))
for n, r in (("merged", m), ("reference", ref), ("west", west), ("east", east)):
    assert r["status"] == "OK", (n, r.get("message"))
assert m["id"] == "span"
assert 100 < len(ref["voxels"]) < 100000, len(ref["voxels"])  # more than some, and not truncated
assert len(m["voxels"]) == len(vox(m)), f"a voxel came back twice: {len(m['voxels'])} voxels, {len(vox(m))} distinct (reference {len(ref['voxels'])}, {len(vox(ref))} distinct)"
assert vox(m) == vox(ref), f"merged {len(vox(m))} voxels, reference {len(vox(ref))}, {len(vox(m) ^ vox(ref))} differ"
assert vox(west) and vox(east), "one shard holds nothing of the box"
assert not (vox(west) & vox(east)), "the shards overlap"
assert vox(west) | vox(east) == vox(m)
# Tiles are 6.4 m cubes (0.1 m x 2^6): the west shard's voxels lie in tiles whose centre is west of 15.
import math
tile = 6.4
centre = lambda x: (math.floor(x / tile) + 0.5) * tile
assert all(centre(v[0]) < 15 for v in vox(west)), "a west voxel outside the west region"
assert all(centre(v[0]) >= 15 for v in vox(east)), "an east voxel outside the east region"
print(f"merged box: {len(vox(m))} voxels = reference; west {len(vox(west))}, east {len(vox(east))}")
PY

# A shard's restart: kill -9, started again on its data dir, it replays its log and the merged
# answer is the same.
kill -9 "$PID_east"
wait "$PID_east" 2> /dev/null || true
start east --regions "$REGIONS" --shard east
ask merged_again --regions "$REGIONS"
python3 -c "
import json
a = json.load(open('$WORK/merged.json'))['voxels']; b = json.load(open('$WORK/merged_again.json'))['voxels']
assert sorted(map(tuple, a)) == sorted(map(tuple, b)), (len(a), len(b))
" || fail "the merged answer changed after the east shard's restart"
! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
echo "ok: two shards answer as one"
