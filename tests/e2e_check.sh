#!/bin/sh
# pmm check: on the shipped campaign every run resolves (exit 0, no problem);
# on testdata/check/five-faults all five faults are reported in one run (exit
# 2), each naming its cause, the warning-only run warns and the clean run is
# ok; the csv and markdown forms carry the same items.
# Usage: sh e2e_check.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"

exits 0 "shipped campaign" "$PMM" check "$SRC/testdata/esso-osaka/campaign/campaign.ini" >"$T/ship" 2>"$T/ship.err"
check "shipped campaign: 246 runs" 'grep -q ", 246 runs" "$T/ship"'
check "shipped campaign: no problem" 'grep -q "^0 problem(s)" "$T/ship"'
check "shipped campaign: surge run resolves its speed" \
	'grep -A8 "^run h11.9-F01: ok" "$T/ship" | grep -q "speed  *U  *2  m/s"'
check "shipped campaign: cycles counted" 'grep -A14 "^run h11.9-C01" "$T/ship" | grep -q "cycles at the nominal frequency"'

C=$SRC/testdata/check/five-faults/campaign.ini
exits 2 "five faults" "$PMM" check "$C" >"$T/five" 2>"$T/five.err"
check "five faults: 5 problems, 1 warning" 'grep -q "^5 problem(s), 1 warning(s)" "$T/five"'
check "no time column named with the fix" 'grep -q "needs .time.*closest: .Zeit.; add to \[channels\]: time = Zeit s" "$T/five"'
check "missing log" 'grep -q "missing.csv: cannot open" "$T/five"'
check "unit contradiction" 'grep -q "mapped in N .* says kN (header): the two contradict" "$T/five"'
check "latin-1 header" 'grep -q "not UTF-8: byte .xB0 at column 15.*encoding = latin1" "$T/five"'
check "time backwards" 'grep -q "backwards.csv:52:1: time goes backwards" "$T/five"'
check "upper-case header warns" 'grep -q "warning: channel .time. taken from column .TIME." "$T/five"'
check "clean run ok" 'grep -q "^run OK: ok" "$T/five"'
check "problems on stderr too" '[ "$(grep -c "^pmm check: " "$T/five.err")" -eq 5 ]'

"$PMM" check -f csv "$C" >"$T/five.csv" 2>/dev/null
check "csv: 5 problem rows" '[ "$(cut -d, -f5 "$T/five.csv" | grep -c "^problem$")" -eq 5 ]'
check "csv: header" 'head -n 1 "$T/five.csv" | grep -qx "run,file,mode,h_T,item,column,unit,unit_from,factor,value,text"'
check "csv: a channel row" 'grep -q "^OK,.*,C,11.9,channel time,time,s,SI (default),1,1," "$T/five.csv"'
"$PMM" check -f markdown "$C" >"$T/five.md" 2>/dev/null
check "markdown: run headings" '[ "$(grep -c "^## run " "$T/five.md")" -eq 7 ]'
check "markdown: channel table" 'grep -q "^| channel | column | field |" "$T/five.md"'
exits 2 "bad format" "$PMM" check -f nonsense "$C" >/dev/null 2>&1

e2e_end
