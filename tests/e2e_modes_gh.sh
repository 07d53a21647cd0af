#!/bin/sh
# End-to-end test of the static drift and rudder (G) and rotating-arm (H)
# modes through the command line: pmm synth sails the Esso Osaka model
# (exchanged reading, deep water) through testdata/modes-gh/plan.ini with
# noise, pmm harmonics analyses the runs (every one ok), pmm fit --all fits
# them, and the coefficients that only G and H identify here (no dynamic
# runs: Y'r, N'r, r|r|, vvr, X'rr, X'vr) come back within stated tolerances
# of the model file's; pmm plot fit draws the arm, drift and rudder figures.
# Usage: sh e2e_modes_gh.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
MODEL=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv

"$PMM" synth -q "$MODEL" "$SRC/testdata/modes-gh/plan.ini" -o "$T/c" 2>"$T/err" && ok ||
	fail "synth: $(cat "$T/err")"
grep -q '^id,.*,yaw_rate \[deg/s\],note$' "$T/c/runs.csv" && ok || fail "runs list without a yaw_rate column"
head -2 "$T/c/runs/h11.9-H01.csv" | grep -q '^time,U,y,psi,r,delta,eta,X,Y,N$' && ok ||
	fail "arm log without its yaw-rate column r"
"$PMM" harmonics "$T/c/campaign.ini" >"$T/h.csv" 2>"$T/err" && ok || fail "harmonics: $(cat "$T/err")"
n=$(grep -c ',ok$' "$T/h.csv")
[ "$n" -eq 110 ] && ok || fail "harmonics: $n runs ok, expected 110"
grep -q '^h11.9-G01,G,' "$T/h.csv" && grep -q '^h11.9-H01,H,' "$T/h.csv" && ok || fail "no G or H rows"

"$PMM" fit --all "$T/c/campaign.ini" -o "$T/model.csv" >"$T/fit.txt" 2>"$T/err" && ok ||
	fail "fit --all: $(cat "$T/err")"
# EQ TERM TOLERANCE(relative): fitted against the model file's value
fitted() {
	want=$(awk -F, -v e="$1" -v t="$2" '$1 == e && $2 == "11.9" && $5 == t { print $6 }' "$MODEL")
	got=$(awk -F, -v e="$1" -v t="$2" '$1 == e && $5 == t { print $6 }' "$T/model.csv")
	[ -n "$got" ] || { fail "$1'$2 not fitted"; return; }
	awk -v g="$got" -v w="$want" -v tol="$3" 'BEGIN { w += 0; d = g - w; if (d < 0) d = -d;
		a = w < 0 ? -w : w; exit !(d <= tol * a) }' && ok ||
		fail "$1'$2 = $got, model $want (tolerance $3 relative)"
}
fitted Y r 0.01
fitted N r 0.01
fitted Y vvr 0.02
fitted N vvr 0.02
fitted Y 'r|r|' 0.05
fitted N 'r|r|' 0.05
fitted X rr 0.02
fitted X vr 0.01
fitted Y v 0.01
fitted N v 0.01

M=$MODEL
for kind in arm drift rudder; do
	"$PMM" plot fit "$kind" -m "$M" "$T/h.csv" -o "$T/$kind.svg" 2>"$T/err" && ok || fail "plot $kind: $(cat "$T/err")"
	[ -s "$T/$kind.svg" ] && ok || fail "plot $kind: no figure"
done
# one family per (beta, delta) in the arm figure; G at beta = 0 apart from B
[ "$(grep -o 'h/T 11.9, H β [-0-9]*° δ [-0-9]*°' "$T/arm.svg" | sort -u | wc -l)" -eq 9 ] && ok ||
	fail "arm figure: not 9 families"
grep -q 'h/T 11.9, G β 0°' "$T/rudder.svg" && grep -q 'h/T 11.9, B β 0°' "$T/rudder.svg" && ok ||
	fail "rudder figure: G runs at beta = 0 not a family of their own"

# bad input: an arm grid without its turn, a turn in a static drift grid,
# a rotating-arm run without a yaw rate in the campaign: exit 2 with the reason
sed '/^radius = /d' "$SRC/testdata/modes-gh/plan.ini" >"$T/noturn.ini"
"$PMM" synth "$MODEL" "$T/noturn.ini" -o "$T/x" 2>"$T/err"
[ $? -eq 2 ] && grep -q 'rotating arm and needs yaw_rate (deg/s) or radius (m)' "$T/err" && ok ||
	fail "arm grid without a turn: $(cat "$T/err")"
sed 's/^drift = -20:4:20 deg$/drift = -20:4:20 deg\nyaw_rate = 1 deg\/s/' "$SRC/testdata/modes-gh/plan.ini" >"$T/aturn.ini"
"$PMM" synth "$MODEL" "$T/aturn.ini" -o "$T/x" 2>"$T/err"
[ $? -eq 2 ] && grep -q "unknown key 'yaw_rate' in \[mode A\]" "$T/err" && ok ||
	fail "yaw_rate in a static drift grid: $(cat "$T/err")"
sed 's/^\(h11.9-H01,.*\),-0.824777153458,/\1,,/' "$T/c/runs.csv" >"$T/runs2.csv" && mv "$T/runs2.csv" "$T/c/runs.csv"
"$PMM" harmonics "$T/c/campaign.ini" >/dev/null 2>"$T/err"
[ $? -eq 2 ] && grep -q "run 'h11.9-H01' (mode H, rotating arm) needs a nonzero yaw_rate" "$T/err" && ok ||
	fail "arm run without a yaw rate: $(cat "$T/err")"

e2e_end
