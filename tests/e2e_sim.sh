#!/bin/sh
# End-to-end checks of `pmm sim` and `pmm verify`: help, exit codes (0 ok, 1 diverged, 2 bad input),
# headers with units and assumptions, a located 90-degree crossing in the events, the trials table.
# Run as: sh e2e_sim.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
EX=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv
LA=$SRC/testdata/esso-osaka/models/esso-osaka-labelled.csv
exits 0 "sim --help" "$PMM" sim --help > "$T/out"
grep -q "Usage: pmm sim" "$T/out" && ok || fail "help text"
exits 0 "verify --help" "$PMM" verify --help > /dev/null
exits 2 "unknown manoeuvre" "$PMM" sim "$EX" loop 2> /dev/null
exits 2 "rudder beyond the limit" "$PMM" sim "$EX" turn -r 40 > /dev/null 2> "$T/err"
grep -q "beyond the limit" "$T/err" && ok || fail "limit message"
exits 0 "rudder limit raised" "$PMM" sim "$EX" turn -d 1.5 -r 40 --rudder-max 40 > /dev/null
exits 0 "turn csv" "$PMM" sim "$EX" turn -d 1.5 > "$T/out"
grep -q "^turn,starboard,35,.*,advance,.*,m," "$T/out" && ok || fail "advance row"
head -n 1 "$T/out" | grep -q "^manoeuvre,side," && ok || fail "the CSV does not open with its header"
exits 0 "turn csv --comments" "$PMM" sim "$EX" turn -d 1.5 --comments > "$T/out"
grep -q "^# I'z = .*assumed" "$T/out" && ok || fail "I'z assumption in the comments"
grep -q "^# .*eta = (n/n0)(U0/u)" "$T/out" && ok || fail "eta definition in the comments"
exits 0 "turn text" "$PMM" sim "$EX" turn -d 1.5 -f text > "$T/out"
grep -q "I'z = .*assumed" "$T/out" && ok || fail "I'z assumption in the text header"
exits 1 "labelled reading diverges" "$PMM" sim "$LA" turn > "$T/out" 2> "$T/err"
grep -q "yaw rate ran away" "$T/err" && ok || fail "divergence message"
grep -qi "nan" "$T/out" && fail "NaN in the output of a diverged run" || ok
exits 0 "events" "$PMM" sim "$EX" turn -o events --heading 180 > "$T/out"
awk -F, '$4 == "heading" && $10 + 0 > 89.999999 && $10 + 0 < 90.000001 { found = 1 } END { exit !found }' "$T/out" \
	&& ok || fail "no located 90 deg crossing"
exits 0 "history" "$PMM" sim "$EX" zigzag -o history --dt 5 > "$T/out"
head -n 1 "$T/out" | grep -q "^side,h_T,L \[m\],t \[s\],x0 \[m\]" && ok || fail "history header"
exits 0 "imo" "$PMM" sim "$EX" imo -f markdown > "$T/out"
grep -q "| full astern stopping, track reach" "$T/out" && ok || fail "imo table"
exits 0 "verify" "$PMM" verify -f csv "$EX" "$SRC/testdata/esso-osaka/trials.csv" > "$T/out"
# the shipped trials are port entry (the paper's text): the first overshoot sailed port first, 10.07 deg
grep -q "^[0-9]*,zigzag,11.9,7.3,port,20,20,overshoot 1,deg,10.0[6-8]" "$T/out" && ok || fail "verify row"
grep -q ",starboard,20,20," "$T/out" && fail "a stated port zig-zag sailed starboard" || ok
# a trial that does not state its side is sailed on both sides, each in its own row
printf 'manoeuvre,h/T,speed_kn,side,rudder_deg,psi_deg,measure,trial,paper,unit,source,note\nzigzag,11.9,7.3,,20,20,overshoot 1,9.5,9.7,deg,s,n\n' > "$T/trials"
exits 0 "verify, side not stated" "$PMM" verify -f csv "$EX" "$T/trials" > "$T/out"
grep -q "^2,zigzag,11.9,.*,starboard,20,20,overshoot 1,deg,9.2[0-9]*,.*side not stated" "$T/out" && ok || fail "starboard row of an unstated side"
grep -q "^2,zigzag,11.9,.*,port,20,20,overshoot 1,deg,10.0[0-9]*,.*side not stated" "$T/out" && ok || fail "port row of an unstated side"
printf 'manoeuvre,h/T,speed_kn,side,rudder_deg,psi_deg,measure,trial,paper,unit,source,note\nzigzag,11.9,7.3,left,20,20,overshoot 1,9.5,9.7,deg,s,n\n' > "$T/trials"
exits 2 "verify, bad side" "$PMM" verify "$EX" "$T/trials" > /dev/null 2> "$T/err"
grep -q "side 'left'" "$T/err" && ok || fail "bad side message"
exits 2 "verify bad trials file" "$PMM" verify "$EX" "$SRC/testdata/esso-osaka/models/README.md" > /dev/null 2>&1
e2e_end
