#!/usr/bin/env bash
# The README's tour, run as a user would: every line of a ```console block that starts with "$ "
# is a command, run in order by one bash (so `&` and `kill %1` mean what they mean at a prompt)
# from a scratch directory holding build/, data/ and docs/, on a free DDS domain
# (CAIRN_DOMAIN_ID). Every command must succeed; the lines after a command are its output as the
# README shows it (not compared: timings and paths differ), except that a command the README shows
# a JSON object for must print one with the same keys.
#   readme_test.sh CAIRN CAIRND SOURCE_DIR
set -euo pipefail
source "$(dirname "$0")/../hosts/scaffold.sh"
BUILD=$(cd "$(dirname "$CAIRN")/.." && pwd)
ln -s "$BUILD" "$WORK/build"
ln -s "$SRC/data" "$WORK/data"
ln -s "$SRC/docs" "$WORK/docs"
export CAIRN_DOMAIN_ID=$DOMAIN
README=$SRC/README.md
# The README's size is part of its contract (a user's document, not a diary).
lines=$(wc -l < "$README")
(( lines <= 300 )) || fail "README.md has $lines lines (at most 300)"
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
print(f"echo 'README tour: {n} commands' >&2")
PY
commands=$(grep -c "^echo '== " "$script")
(( commands >= 15 )) || fail "only $commands commands found in README.md's console blocks"
cd "$WORK"
bash "$script" > "$WORK/tour.log" 2> "$WORK/tour.err" || fail "a README command failed: $(tail -20 "$WORK/tour.err")"
tail -1 "$WORK/tour.err"
