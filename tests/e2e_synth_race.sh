#!/bin/sh
# Two pmm synths into one campaign folder at once keep the user's files (a
# README) whichever wins. The races are made to happen every time by a
# preloaded shim (tests/synth_race_shim.c, built beside pmm as
# tests/libpmm_synth_race_shim.so) that holds synth B until synth A has
# swapped its campaign in and deleted the old folder:
#   list  B holds after opening the old folder to list the user's files: its
#         listing comes back empty. Without the second look at the folder B
#         swaps out, B's campaign wins without the README (pmm before
#         2026-12-21 lost it every time).
#   link  B holds after listing, before linking the README: the file is gone
#         (ENOENT). pmm before 2026-12-21 failed there with "cannot carry the
#         file over" (exit 1), about one make test in ten under load.
# Usage: sh e2e_synth_race.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
MODEL=$SRC/testdata/table2/model-4.csv
PLAN=$SRC/testdata/table2/plan.ini
SHIM=$(dirname "$PMM")/tests/libpmm_synth_race_shim.so
check "the shim is built ($SHIM)" '[ -f "$SHIM" ]'

"$PMM" synth -q "$MODEL" "$PLAN" -o "$T/ref1" 2>"$T/err" || fail "synth: $(cat "$T/err")"
"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/ref7" 2>"$T/err" || fail "synth: $(cat "$T/err")"
echo "our notes" >"$T/ref1/README.md"
cp "$T/ref1/README.md" "$T/ref7/README.md"
cp -r "$T/ref1" "$T/camp"

for i in list-1 list-2 link-1 link-2; do
	rm -f "$T/mark"
	# B (seed 7) holds at its listing (list) or at its link of the README
	# (link); A (seed 1) runs free
	PMM_RACE_HOLD=${i%-*} PMM_RACE_DIR=$T/camp PMM_RACE_MARK=$T/mark LD_PRELOAD=$SHIM \
		ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0 \
		"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/camp" 2>"$T/errB" &
	b=$!
	# A starts when B holds (at most 60 s: B may run under valgrind)
	n=0
	while ! grep -q holding "$T/mark" 2>/dev/null && kill -0 "$b" 2>/dev/null && [ $n -lt 600 ]; do
		sleep 0.1
		n=$((n + 1))
	done
	"$PMM" synth -q "$MODEL" "$PLAN" -o "$T/camp" 2>"$T/errA"
	check "round $i: synth A succeeds ($(cat "$T/errA"))" '[ $? -eq 0 ]'
	wait "$b"
	check "round $i: synth B succeeds ($(cat "$T/errB"))" '[ $? -eq 0 ]'
	if ! grep -q called "$T/mark" 2>/dev/null; then
		# a sanitizer that intercepts opendir in the binary itself shadows
		# the shim: the race cannot be forced in this build
		echo "$E2E_NAME: the shim is not in use in this build (a sanitizer's opendir); the race is not forced"
		continue
	fi
	check "round $i: the race happened (A deleted the folder B listed)" 'grep -q deleted "$T/mark"'
	check "round $i: the README is kept" '[ -f "$T/camp/README.md" ]'
	check "round $i: B's campaign, whole, with the README" 'diff -r "$T/camp" "$T/ref7" >/dev/null'
	rm -rf "$T/camp" && cp -r "$T/ref1" "$T/camp"  # the start again
done
# a file system without hard links: the README is carried by a copy
rm -f "$T/mark"
PMM_RACE_HOLD=nolink PMM_RACE_DIR=$T/camp PMM_RACE_MARK=$T/mark LD_PRELOAD=$SHIM \
	ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0 \
	"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/camp" 2>"$T/errB"
check "no hard links: synth succeeds ($(cat "$T/errB"))" '[ $? -eq 0 ]'
if grep -q called "$T/mark" 2>/dev/null; then
	check "no hard links: the README copied" '[ -f "$T/camp/README.md" ] && [ ! "$T/camp/README.md" -ef "$T/ref1/README.md" ]'
	check "no hard links: B's campaign, whole, with the README" 'diff -r "$T/camp" "$T/ref7" >/dev/null'
fi
no_temp "after the races"
e2e_end
