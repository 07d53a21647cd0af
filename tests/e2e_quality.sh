#!/bin/sh
# Broken channels (issue 14): on testdata/check/broken-channels (two clean
# runs of the shipped campaign and four copies with one fault each: a 2000 N
# spike in X of a yaw run, a 28.6 deg spike in its rudder channel, a static
# drift run with every force 0, a force of 1e308) `pmm harmonics` flags each
# faulty run, names the channel, the time and the value on stderr, and leaves
# the clean runs ok; `pmm check` shows the same flags and warns.
# Usage: sh e2e_quality.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
flag() { grep -v '^#' "$T/h.csv" | awk -F, -v id="$1" '$1 == id {print $NF}'; }

C=$SRC/testdata/check/broken-channels/campaign.ini
exits 0 "harmonics" "$PMM" harmonics "$C" >"$T/h.csv" 2>"$T/h.err"
check "clean static run ok" '[ "$(flag STATIC-OK)" = ok ]'
check "clean yaw run ok" '[ "$(flag YAW-OK)" = ok ]'
check "spike in X flagged" '[ "$(flag SPIKE-X)" = spike ]'
check "spike in X named" 'grep -q "run .SPIKE-X. flagged spike: spike in X at t = 30 s: 2004.12 N, 1972 N from the harmonic fit" "$T/h.err"'
check "spike in the rudder flagged" '[ "$(flag SPIKE-RUDDER)" = spike ]'
check "spike in the rudder named" 'grep -q "run .SPIKE-RUDDER. flagged spike: spike in the rudder angle at t = 30 s: 28.6479 deg" "$T/h.err"'
check "dead dynamometer flagged" '[ "$(flag DEAD)" = dead ]'
check "dead dynamometer named" 'grep -q "run .DEAD. flagged dead: Y is 0 in all 180 samples of the window where the mode predicts a force" "$T/h.err"'
check "overflow flagged" '[ "$(flag OVERFLOW)" = "spike|nonfinite" ]'
check "overflow named" 'grep -q "spike in Y at t = 10 s: 1e+308 N, so large that its residuals overflow; Y. se of the mean is inf" "$T/h.err"'
check "no message for the clean runs" '! grep -q "STATIC-OK\|YAW-OK" "$T/h.err"'

exits 0 "check (warnings only)" "$PMM" check "$C" >"$T/c.txt" 2>"$T/c.err"
check "check: 4 warnings" 'grep -q "^0 problem(s), 4 warning(s)" "$T/c.txt"'
check "check: the flags shown" '[ "$(grep -c "^  analysis: " "$T/c.txt")" -eq 6 ]'
check "check: spike warned" 'grep -A20 "^run SPIKE-X: warning" "$T/c.txt" | grep -q "warning: flagged .spike. by the analysis: spike in X at t = 30 s"'
"$PMM" check -f csv "$C" >"$T/c.csv" 2>/dev/null
check "check csv: flags rows" '[ "$(grep -c ",flags,,,,,[0-9]*,dead$" "$T/c.csv")" -eq 1 ]'

# the faults that contradict a mode are refused by pmm check as by pmm harmonics
exits 2 "check refuses a rudder in a static drift run" "$PMM" check "$SRC/testdata/bad/contradiction_rudder_in_static_drift/campaign.ini" >"$T/r.txt" 2>"$T/r.err"
check "check names mode G" 'grep -q "problem: .*its logged rudder angle is 10 deg on average.*mode G" "$T/r.txt"'

e2e_end
