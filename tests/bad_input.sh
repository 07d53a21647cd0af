#!/bin/sh
# One bad-input case: runs `pmm harmonics` on CASE/campaign.ini (or on the
# file named in CASE/args) and checks that the exit code is the first line of
# CASE/expect, that stderr holds every further line of it, and that nothing
# was written to stdout (no partial output that looks complete).
# Usage: bad_input.sh PMM CASE_DIR
set -u
pmm=$1
dir=$2
target="$dir/campaign.ini"
[ -f "$dir/args" ] && target="$dir/$(head -n 1 "$dir/args")"
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$pmm" harmonics "$target" >"$out" 2>"$err"
code=$?
want=$(head -n 1 "$dir/expect")
fail=0
if [ "$code" != "$want" ]; then
	echo "FAIL: exit code $code, expected $want"
	fail=1
fi
tail -n +2 "$dir/expect" | while IFS= read -r text; do
	[ -z "$text" ] && continue
	if ! grep -qF -- "$text" "$err"; then
		echo "FAIL: stderr lacks: $text"
		exit 1
	fi
done || fail=1
if [ -s "$out" ]; then
	echo "FAIL: stdout is not empty:"
	head -n 5 "$out"
	fail=1
fi
echo "stderr was:"
cat "$err"
if [ $fail -ne 0 ]; then
	echo "0 passed, 1 failed"
	exit 1
fi
echo "1 passed, 0 failed"
