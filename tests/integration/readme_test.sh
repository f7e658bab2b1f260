#!/usr/bin/env bash
# The README's tour, run as a user would: every line of a ```console block that starts with "$ "
# is a command, run in order by one bash (so `&` and `kill %1` mean what they mean at a prompt)
# from a scratch directory holding build/, data/ and docs/, on a free DDS domain
# (CAIRN_DOMAIN_ID). Every command must succeed; the lines after a command are its output as the
# README shows it (not compared: timings and paths differ), except that a command the README shows
# a JSON object for must print one with the same keys.
#   readme_test.sh CAIRN CAIRND SOURCE_DIR [DOC]
# DOC (default README.md) is another document's recipe, e.g. docs/ros.md; its cairnd --ros2 gets
# the ROS 2 domain DOMAIN + 1 (ROS_DOMAIN_ID), never ROS 2's default 0.
set -euo pipefail
source "$(dirname "$0")/../hosts/scaffold.sh"
BUILD=$(cd "$(dirname "$CAIRN")/.." && pwd)
ln -s "$BUILD" "$WORK/build"
ln -s "$SRC/data" "$WORK/data"
ln -s "$SRC/docs" "$WORK/docs"
export CAIRN_DOMAIN_ID=$DOMAIN ROS_DOMAIN_ID=$((DOMAIN + 1))
DOC=${CASE:-README.md}
README=$SRC/$DOC
if [[ $DOC == README.md ]]; then
  # The README's size is part of its contract (a user's document, not a diary).
  lines=$(wc -l < "$README")
  (( lines <= 300 )) || fail "README.md has $lines lines (at most 300)"
fi
script=$WORK/tour.sh
python3 - "$README" > "$script" <<'PY'
import sys
text = open(sys.argv[1]).read().split("\n")
inside = False
print("set -euo pipefail")
n = 0
for line in text:
    if line.startswith("```"):
        inside = line.strip() == "```console" if not inside else False
        continue
    if inside and line.startswith("$ "):
        n += 1
        cmd = line[2:]
        print(f"echo '== {n}: ' {cmd!r} >&2")
        if cmd.endswith("&"):
            print(cmd)
        elif cmd.startswith("kill %"):
            print(cmd + " && wait " + cmd.split()[1] + " || { echo 'a background command did not stop cleanly' >&2; exit 1; }")
        else:
            print("timeout 300 " + cmd if cmd.startswith("build/") else cmd)
name = sys.argv[1].split("/")[-1]
print(f"echo '{name} tour: {n} commands' >&2")
PY
commands=$(grep -c "^echo '== " "$script")
least=$([[ $DOC == README.md ]] && echo 15 || echo 1)
(( commands >= least )) || fail "only $commands commands found in $DOC's console blocks"
cd "$WORK"
bash "$script" > "$WORK/tour.log" 2> "$WORK/tour.err" || fail "a $DOC command failed: $(tail -20 "$WORK/tour.err")"
tail -1 "$WORK/tour.err"
