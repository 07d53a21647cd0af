#!/bin/sh
# The demo as a test: scripts/demo.sh into a temporary folder; its report must
# hold the expected sections and the numbers of the earlier stages (the Table-2
# case ends at model 4; Tables 3-5; the 20/20 zig-zag trial values; the
# pictures exist and are SVG with axis labels); the time it took is printed.
# Usage: sh e2e_demo.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"

start=$(date +%s)
sh "$SRC/scripts/demo.sh" "$PMM" "$T/demo" 2>"$T/log"
rc=$?
check "demo exit status $rc ($(tail -n 3 "$T/log"))" '[ "$rc" -eq 0 ]'
end=$(date +%s)
R=$T/demo/report.md
check "report written" '[ -s "$R" ]'
# the time is reported, not asserted: performance is measured in bench/,
# and a timed check fails under the sanitizers on a loaded machine
echo "demo took $((end - start)) s"
for s in "## Assumptions" "## Table 2: the significance report" "## Tables 3-5: the fitted coefficients" \
	"### Table 3:" "### Table 4:" "### Table 5:" "## Turning circles" "## 20/20 zig-zags" "## Spirals" \
	"## Stopping" "## Comparison with the trials" "## What was not measured" "## The fits in pictures"; do
	check "section '$s'" 'grep -qF -- "$s" "$R"'
done
check "the cross-coupling reading is stated" 'grep -q "labels exchanged" "$R"'
check "I'z assumption stated" 'grep -q "radius of gyration 0.25 Lpp" "$R"'
check "rudder rate stated" 'grep -q "2.33 deg/s" "$R"'
check "eta definition stated" 'grep -q "eta = (n/n0)(U0/u)" "$R"'
check "zig-zags sailed port entry" 'grep -q "^port,1.5," "$T/demo/sim/h1.5-zigzag.csv" && ! grep -q "^starboard," "$T/demo/sim/h1.5-zigzag.csv"'
check "port entry set beside trials and the paper" 'grep -qF "## 20/20 first overshoots: port entry" "$R" && grep -q "| 1.2 | 7.8 deg | 7.2 deg | 5.[0-9]* deg |" "$R"'
check "the shallow-water difference said plainly" 'grep -q "h/T 1.2: port entry is 1.[0-9] deg short of the paper" "$R"'
check "Table 2 ends at model 4" 'grep -q "chosen: model 4" "$T/demo/table2.md"'
check "Table 2 names model 4's terms" 'grep -qF "removed vnn" "$T/demo/table2.md"'
check "trial overshoots 9.5, 11.2, 7.8 deg" 'grep -q "9.5" "$T/demo/verify.md" && grep -q "11.2" "$T/demo/verify.md" && grep -q "7.8" "$T/demo/verify.md"'
check "fitted model file" '"$PMM" table "$T/demo/model.csv" -e N >/dev/null 2>&1'
for f in fit-drift fit-rudder fit-sway fit-yaw turns turn-history zigzags spirals sensitivity; do
	check "figure $f.svg" 'head -c 400 "$T/demo/fig/$f.svg" | grep -q "<svg"'
	check "figure $f.svg is linked" 'grep -q "fig/$f.svg" "$R"'
done
if command -v xmllint >/dev/null 2>&1; then
	check "figures are well-formed XML" 'xmllint --noout "$T"/demo/fig/*.svg'
fi
check "track axes labelled" 'grep -q "pmm-xlabel" "$T/demo/fig/turns.svg" && grep -q "pmm-ylabel" "$T/demo/fig/turns.svg"'
e2e_end
