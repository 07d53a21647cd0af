#!/bin/sh
# `pmm sensitivity` then `pmm plot sensitivity`: the figure is well-formed SVG
# with one series per depth in each of the six panels (3 depths x 3
# parameters x 2 measures = 18) and labelled axes in every panel; a table that
# is not a sensitivity table is refused with exit 2.
# Usage: sh e2e_plot_sensitivity.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
"$PMM" sensitivity "$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv" -f csv >"$T/s.csv" 2>"$T/err"
check "sensitivity table ($(cat "$T/err"))" '[ -s "$T/s.csv" ]'
"$PMM" plot sensitivity "$T/s.csv" -o "$T/s.svg" 2>"$T/err"
check "plot exit 0 ($(cat "$T/err"))" '[ -s "$T/s.svg" ]'
if command -v xmllint >/dev/null 2>&1; then check "well-formed XML" 'xmllint --noout "$T/s.svg"'; fi
check "18 series" '[ "$(grep -c "class=\"pmm-series\"" "$T/s.svg")" -eq 18 ]'
check "6 x labels" '[ "$(grep -c "class=\"pmm-xlabel\"" "$T/s.svg")" -eq 6 ]'
check "6 y labels" '[ "$(grep -c "class=\"pmm-ylabel\"" "$T/s.svg")" -eq 6 ]'
printf 'h/T,x\n1.5,2\n' >"$T/bad.csv"
"$PMM" plot sensitivity "$T/bad.csv" -o "$T/bad.svg" 2>"$T/err"
rc=$?
check "not a sensitivity table: exit 2 ($rc)" '[ "$rc" -eq 2 ] && grep -q "not a .pmm sensitivity" "$T/err"'
check "no figure left for bad input" '[ ! -e "$T/bad.svg" ]'
e2e_end
