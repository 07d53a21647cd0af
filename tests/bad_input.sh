#!/bin/sh
# One bad-input case: runs `pmm harmonics` on CASE/campaign.ini (or on the
# file named in CASE/args) and checks that the exit code is the first line of
# CASE/expect, that stderr holds every further line of it, and that nothing
# was written to stdout (no partial output that looks complete): one check.
# Usage: bad_input.sh PMM CASE_DIR
. "$(dirname "$0")/e2e-lib.sh"
if [ $# -ne 2 ]; then
	echo "usage: sh $0 PMM CASE_DIR" >&2
	exit 2
fi
PMM=$1
dir=$2
e2e_tmp
target="$dir/campaign.ini"
[ -f "$dir/args" ] && target="$dir/$(head -n 1 "$dir/args")"
"$PMM" harmonics "$target" >"$T/out" 2>"$T/err"
code=$?
want=$(head -n 1 "$dir/expect")
why=
[ "$code" = "$want" ] || why="exit code $code, expected $want"
lacks=$(tail -n +2 "$dir/expect" | while IFS= read -r text; do
	[ -z "$text" ] && continue
	grep -qF -- "$text" "$T/err" || printf '; stderr lacks: %s' "$text"
done)
why=$why$lacks
[ -s "$T/out" ] && why="$why; stdout is not empty: $(head -n 5 "$T/out")"
echo "stderr was:"
cat "$T/err"
[ -z "$why" ] && ok || fail "${why#; }"
e2e_end
