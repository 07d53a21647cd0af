#!/bin/sh
# The note of a header name matched ignoring case (issue 13) reaches the user
# from every command that analyses logs, the same way: on stderr, once per
# distinct note, "pmm CMD: note: run 'ID' (and K more runs): NOTE". The
# shipped campaign is copied with its logs' headers in other cases: every
# log but one has 'TIME' and 'PSI', h11.9-C01 has 'TIME' and 'psi'; so two
# distinct notes, one for 81 runs, one for h11.9-C01 alone. Only the deep-water
# runs are kept (82 of 246): the test runs six commands over the campaign, and
# CI runs it under valgrind too. The original campaign gives no note.
# Usage: sh e2e_lognotes.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"

shipped_campaign "$T/c" deep
n=0
for f in "$T"/c/runs/*.csv; do
	sed '2s/^time,U,y,psi,/TIME,U,y,PSI,/' "$f" >"$T/x" && mv "$T/x" "$f"
	n=$((n + 1))
done
sed '2s/^TIME,U,y,PSI,/TIME,U,y,psi,/' "$T/c/runs/h11.9-C01.csv" >"$T/x" && mv "$T/x" "$T/c/runs/h11.9-C01.csv"
check "82 logs" '[ "$n" -eq 82 ]'
CA=$T/c/campaign.ini
BOTH="channel 'time' taken from column 'TIME' (the name 'time' matched ignoring case); channel 'yaw' taken from column 'PSI' (the name 'psi' matched ignoring case)"
ONE="channel 'time' taken from column 'TIME' (the name 'time' matched ignoring case)"

# notes CMD FILE: both notes, each once; the 81 counted
notes() {
	[ "$(grep -c "^pmm $1: note: " "$2")" -eq 2 ] &&
		grep -qxF "pmm $1: note: run 'h11.9-A01' (and 80 more runs): $BOTH" "$2" &&
		grep -qxF "pmm $1: note: run 'h11.9-C01': $ONE" "$2"
}
"$PMM" harmonics "$CA" >"$T/out" 2>"$T/harmonics.err"
check "harmonics: exit $?" '[ -s "$T/out" ]'
check "harmonics notes: $(cat "$T/harmonics.err")" 'notes harmonics "$T/harmonics.err"'
"$PMM" fit "$CA" -e Y -m C --h-t 11.9 >"$T/out" 2>"$T/fit.err"
check "fit -m C: exit $?" '[ -s "$T/out" ]'
# the selected runs only: the C runs at h/T 11.9, h11.9-C01 among them
check "fit -m C notes: $(cat "$T/fit.err")" '[ "$(grep -c "^pmm fit: note: " "$T/fit.err")" -eq 2 ] &&
	grep -q "^pmm fit: note: run .h11.9-C02. (and [0-9]* more runs): channel .time." "$T/fit.err" &&
	grep -qxF "pmm fit: note: run '"'h11.9-C01'"': $ONE" "$T/fit.err"'
"$PMM" fit --all "$CA" >"$T/out" 2>"$T/fitall.err"
check "fit --all: exit $?" '[ -s "$T/out" ]'
check "fit --all notes: $(cat "$T/fitall.err")" 'notes fit "$T/fitall.err"'
"$PMM" mc -n 2 -d 11.9 -q "$CA" >"$T/out" 2>"$T/mc.err"
check "mc: exit $?" '[ -s "$T/out" ]'
check "mc notes: $(cat "$T/mc.err")" 'notes mc "$T/mc.err"'
"$PMM" uncertainty -n 0 -j 1 "$CA" >"$T/out" 2>"$T/unc.err"
check "uncertainty: exit $?" '[ -s "$T/out" ]'
check "uncertainty notes: $(cat "$T/unc.err")" 'notes uncertainty "$T/unc.err"'
"$PMM" check "$CA" >"$T/check.out" 2>&1
check "check names the match" 'grep -q "matched ignoring case" "$T/check.out"'
"$PMM" harmonics "$SRC/testdata/esso-osaka/campaign/campaign.ini" >"$T/out" 2>"$T/plain.err"
check "no note on the original campaign" '! grep -q "note: " "$T/plain.err"'

e2e_end
